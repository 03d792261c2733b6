# expect: key 'time.end_time' | found '1e-310' (a number below the smallest normal double | expected a number > 0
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
  end_time: 1e-310  #<<
