name: static_day_paper
description: "static_day with the paper estimator: a nine-axis day at rest, its calibration scored over 24 h."
seed: 1

# The memory of a nine-axis day (README, "Cost"): what a run holds per sample when an estimator
# calibrates the magnetometer (the readings, the true field, the direction error and the channels
# the scores and figures read). static_day.yaml's sensor and motion.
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
  - {name: paper, type: paper}

evaluation:
  warmup_s: 10
