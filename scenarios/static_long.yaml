# Two hours at rest (issue 3): the static long recording that feeds the Allan proof. The gyro and
# accelerometer carry white noise and a first-order Gauss-Markov bias instability; run it, then
#   imubench allan <out>/imu.csv
# reads off N, and the Gauss-Markov hump (peak 0.617 sigma at tau = 1.89 T_c, eval/allan.hpp)
# gives back sigma and T_c (docs/metrics.md).
# Every key and its unit, default and range: scenarios/README.md (or `imubench params`).
name: static_long
description: "Two hours at rest with white noise and Gauss-Markov bias instability: the input of imubench allan."
seed: 1

simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}

environment: {gravity_mps2: 9.81, field_magnitude_uT: 54.5, inclination_deg: 59, declination_deg: -7}

motion:
  - {type: rest, duration_s: 7200}

sensor:
  gyro:
    noise_density_dps_per_rthz: 0.007
    bias_instability_dps: [0.01, 0.01, 0.01]
    bias_correlation_time_s: [20, 20, 20]
  accel:
    noise_density_mps2_per_rthz: 0.0011768
    bias_instability_mps2: [0.002, 0.002, 0.002]
    bias_correlation_time_s: [20, 20, 20]
  mag:
    noise_density_uT_per_rthz: 0.03

estimators:
  - {name: mahony6, type: mahony6}

evaluation:
  warmup_s: 10
