# expect: key 'probes[0].at' | probe 'tip' at (0.5) is 0.4905 m from the nearest particle | expected one within a kernel support (2h = 0.0024 m)
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
probes:
  - name: tip
    quantity: velocity_x
    at: [0.5]  #<<
