# expect: key 'bodies[0].pair_failure' | found nothing (the key has no value)
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
    pair_failure: ~  #<<
time:
  end_time: 1.0e-6
