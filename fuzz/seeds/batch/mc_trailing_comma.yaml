{name: mc_flow, scenario: paper_desk_rotation_9axis.yaml, estimators: [paper], draws: 2, vary: [{path: sensor_seed, integers: [1, 2]}]},
