# expect: key 'bodies[0].name' | found 'bar\x0d' | a name of printable characters
problem: dynamics
dimension: 1
bodies:
  - name: "bar\r"  #<<
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
