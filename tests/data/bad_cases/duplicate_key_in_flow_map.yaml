# expect: key 'boundary_conditions[0].region.min' appears twice | expected each key at most once
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
boundary_conditions:
  - type: fixed
    region: {min: [0.0], max: [0.002], min: [0.001]}  #<<
time:
  end_time: 1.0e-6
