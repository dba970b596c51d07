name: mc_small
scenario:
  name: small
  simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}
  motion:
    - {type: rest, duration_s: 2}
    - {type: handheld_shake, duration_s: 3}
    - {type: desk_rotation, turns: 1, duration_s: 3, direction: clockwise}
  estimators:
    - {name: paper, type: paper}
    - {name: mahony6, type: mahony6}
estimators: [paper, mahony6]
draws: 4
seed: 2
vary:
  - {path: sensor.gyro.turn_on_bias_dps, normal: {mean: 0, sigma: 0.3}}
  - {path: sensor.mag.soft_iron, soft_iron: {symmetric: 0.05, rotation_deg: [0, 10]}}
  - {path: environment.declination_deg, uniform: [-20, 20], also: ["estimators[paper].params.fusion.declination_deg"]}
  - {path: handling_seed, integers: [1, 3]}
  - {path: "motion[1].duration_s", choice: [2.5, 3]}
gates:
  - p95(abs(paper.final_heading_deviation_deg)) < 10
  - mean(paper.heading_rmse_deg) < 2 * mean(mahony6.heading_rmse_deg)
