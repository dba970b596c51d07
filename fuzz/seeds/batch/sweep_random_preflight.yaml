name: sweep_checked
scenario: paper_desk_rotation_9axis.yaml
estimators: [paper]
seeds: [1]
axes:
  - {path: simulation.physics_dt_s, values: [0.001, 5e-8, 1e-10]}
  - {path: simulation.sample_rate_hz, range: {from: 0.01, to: 100, step: 25}}
sampling: {random: 4, seed: 3}
objectives: [max heading_rmse_deg]
