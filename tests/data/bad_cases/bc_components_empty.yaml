# expect: key 'boundary_conditions[0].components' | found an empty list (the condition would prescribe nothing) | expected a list of one or more of: x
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
  - type: velocity
    body: bar
    velocity: [1.0]
    components: []  #<<
time:
  end_time: 1.0e-6
