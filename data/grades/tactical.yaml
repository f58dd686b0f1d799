# IMU error model of the 'tactical' grade in user units (docs/simulator.md table 1).
# A partial scenario file: 'dgpos simulate data/grades/tactical.yaml' uses it (other keys keep the
# defaults); or copy its imu: section into a scenario. Generated from sim::GradeModel("tactical")
# (the imu: section of the resolved scenario of 'dgpos simulate --grade tactical');
# tests/regression/test_ins_grades.sh checks that both give bit-identical IMU files.
imu:
  grade: tactical
  rate_hz: 100
  delay_s: 0
  vibration_hz: 16
  vibration_ground_scale: 0.5
  gyro:
    bias_deg_h: [1, -0.8, 1.2]
    gm_sigma_deg_h: 0.5
    gm_tau_s: 600
    scale_ppm: [150, -100, 120]
    nonorth_arcsec: [20, -20, -20, 20, 20, -20]  # xy xz yx yz zx zy
    arw_deg_sqrt_h: 0.3
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_arcsec: [0, 0, 0]
    quantum_arcsec: 0
    vibration_deg_s: [0.01, 0.1, 0.01]
    dither_hz: []
    dither_amplitude_deg_s: 0
  accel:
    bias_ug: [300, -250, 400]
    gm_sigma_ug: 100
    gm_tau_s: 600
    scale_ppm: [300, -200, 250]
    nonorth_arcsec: [20, -20, -20, 20, 20, -20]  # xy xz yx yz zx zy
    vrw_ug_sqrt_hz: 100
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_mm_s: [0, 0, 0]
    quantum_mm_s: 0
    vibration_m_s2: [0.05, 0.02, 0.1]
