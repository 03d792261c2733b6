# expect: key 'contact' | found nothing (the key has no value) | expected a value, or the key left out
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
contact:  #<<
