# expect: key 'probes[0].region' | probe 'beyond' holds no particles | expected one that holds reference positions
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
  - name: beyond
    quantity: velocity_x
    region: {min: [0.02], max: [0.03]}  #<<
