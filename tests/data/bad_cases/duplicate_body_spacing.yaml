# expect: key 'bodies[0].spacing' appears twice | first at line 8 | expected each key at most once
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    spacing: 0.001
    max: [0.01]
    spacing: 0.0005  #<<
    material: steel_elastic
time:
  end_time: 1.0e-6
