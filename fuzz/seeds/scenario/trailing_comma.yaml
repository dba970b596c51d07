{name: flow_style, seed: 1, motion: [{type: rest, duration_s: 1}]},
