name: sweep_small
scenario:
  name: small
  simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}
  motion:
    - {type: rest, duration_s: 2}
    - {type: handheld_shake, duration_s: 3}
    - {type: desk_rotation, turns: 1, duration_s: 3, direction: clockwise}
  estimators:
    - {name: paper, type: paper}
estimators: [paper]
seeds: [1, 2]
axes:
  - {path: "estimators[paper].params.fusion.lambda_a_per_mps2", values: [0, 1]}
  - path: "estimators[paper].params.fusion.lambda_m_per_uT"
    range: {from: 0.01, to: 1, count: 3, scale: log}
objectives: [min heading_rmse_deg, min abs(final_heading_deviation_deg)]
