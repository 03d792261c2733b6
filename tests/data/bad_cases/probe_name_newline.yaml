# expect: key 'probes[0].name' | found 'tip\x0avelocity' | control characters (it is a CSV column)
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
  - name: "tip\nvelocity"  #<<
    quantity: velocity_x
    at: [0.005]
