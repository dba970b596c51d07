# A day at rest (issue 12): static_long over 24 h at 100 Hz, the run that measures how a run's
# memory grows with its length (README, "Cost"). The same sensor as static_long: white noise and
# Gauss-Markov bias instability on the gyro and accelerometer, for imubench allan <out>/imu.csv.
# Every key and its unit, default and range: scenarios/README.md (or `imubench params`).
name: static_day
description: "A day at rest with white noise and Gauss-Markov bias instability: the input of imubench allan."
seed: 1

simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}

environment: {gravity_mps2: 9.81, field_magnitude_uT: 54.5, inclination_deg: 59, declination_deg: -7}

motion:
  - {type: rest, duration_s: 86400}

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
