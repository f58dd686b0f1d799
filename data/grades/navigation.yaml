# IMU error model of the 'navigation' grade in user units (docs/simulator.md table 1).
# A partial scenario file: 'dgpos simulate data/grades/navigation.yaml' uses it (other keys keep the
# defaults); or copy its imu: section into a scenario. Generated from sim::GradeModel("navigation")
# (the imu: section of the resolved scenario of 'dgpos simulate --grade navigation');
# tests/regression/test_ins_grades.sh checks that both give bit-identical IMU files.
imu:
  grade: navigation
  rate_hz: 64
  delay_s: 0.055
  vibration_hz: 16
  vibration_ground_scale: 0.5
  gyro:
    bias_deg_h: [0.003, -0.002, 0.004]
    gm_sigma_deg_h: 0.002
    gm_tau_s: 3600
    scale_ppm: [5, -4, 3]
    nonorth_arcsec: [2, -2, -2, 2, 2, -2]  # xy xz yx yz zx zy
    arw_deg_sqrt_h: 0.002
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_arcsec: [1.5, 1.5, 1.5]
    quantum_arcsec: 0.5
    vibration_deg_s: [0.56, 6, 0.56]
    dither_hz: [9, 20, 30]
    dither_amplitude_deg_s: 0.02
  accel:
    bias_ug: [25, -20, 30]
    gm_sigma_ug: 10
    gm_tau_s: 3600
    scale_ppm: [50, -40, 60]
    nonorth_arcsec: [5, -5, -5, 5, 5, -5]  # xy xz yx yz zx zy
    vrw_ug_sqrt_hz: 10
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_mm_s: [0, 0, 0]
    quantum_mm_s: 0.1
    vibration_m_s2: [0.05, 0.02, 0.1]
