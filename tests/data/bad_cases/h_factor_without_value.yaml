# expect: key 'bodies[0].h_factor' | found nothing (the key has no value)
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
    h_factor:  #<<
time:
  end_time: 1.0e-6
