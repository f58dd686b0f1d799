# IMU error model of the 'consumer' grade in user units (docs/simulator.md table 1).
# A partial scenario file: 'dgpos simulate data/grades/consumer.yaml' uses it (other keys keep the
# defaults); or copy its imu: section into a scenario. Generated from sim::GradeModel("consumer")
# (the imu: section of the resolved scenario of 'dgpos simulate --grade consumer');
# tests/regression/test_ins_grades.sh checks that both give bit-identical IMU files.
imu:
  grade: consumer
  rate_hz: 100
  delay_s: 0
  vibration_hz: 16
  vibration_ground_scale: 0.5
  gyro:
    bias_deg_h: [30, -20, 25]
    gm_sigma_deg_h: 10
    gm_tau_s: 300
    scale_ppm: [1000, -800, 1200]
    nonorth_arcsec: [100, -100, -100, 100, 100, -100]  # xy xz yx yz zx zy
    arw_deg_sqrt_h: 0.5
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_arcsec: [0, 0, 0]
    quantum_arcsec: 0
    vibration_deg_s: [0.02, 0.2, 0.02]
    dither_hz: []
    dither_amplitude_deg_s: 0
  accel:
    bias_ug: [2000, -1500, 3000]
    gm_sigma_ug: 500
    gm_tau_s: 300
    scale_ppm: [2000, -1500, 2500]
    nonorth_arcsec: [100, -100, -100, 100, 100, -100]  # xy xz yx yz zx zy
    vrw_ug_sqrt_hz: 200
    powerlaw_gamma: [-2, -2, -2]
    powerlaw_sigma_mm_s: [0, 0, 0]
    quantum_mm_s: 0
    vibration_m_s2: [0.1, 0.05, 0.2]
