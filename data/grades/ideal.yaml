# IMU error model of the 'ideal' grade in user units (docs/simulator.md table 1).
# A partial scenario file: 'dgpos simulate data/grades/ideal.yaml' uses it (other keys keep the
# defaults); or copy its imu: section into a scenario. Generated from sim::GradeModel("ideal")
# (the imu: section of the resolved scenario of 'dgpos simulate --grade ideal');
# tests/regression/test_ins_grades.sh checks that both give bit-identical IMU files.
imu:
  grade: ideal
  rate_hz: 100
  delay_s: 0
  vibration_hz: 16
  vibration_ground_scale: 0.5
  gyro:
    bias_deg_h: [0, 0, 0]
    gm_sigma_deg_h: 0
    gm_tau_s: 3600
    scale_ppm: [0, 0, 0]
    nonorth_arcsec: [0, 0, 0, 0, 0, 0]  # xy xz yx yz zx zy
    arw_deg_sqrt_h: 0
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_arcsec: [0, 0, 0]
    quantum_arcsec: 0
    vibration_deg_s: [0, 0, 0]
    dither_hz: []
    dither_amplitude_deg_s: 0
  accel:
    bias_ug: [0, 0, 0]
    gm_sigma_ug: 0
    gm_tau_s: 3600
    scale_ppm: [0, 0, 0]
    nonorth_arcsec: [0, 0, 0, 0, 0, 0]  # xy xz yx yz zx zy
    vrw_ug_sqrt_hz: 0
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_mm_s: [0, 0, 0]
    quantum_mm_s: 0
    vibration_m_s2: [0, 0, 0]
