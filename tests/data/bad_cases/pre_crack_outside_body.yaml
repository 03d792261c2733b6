# expect: key 'bodies[0].pre_cracks[0]' | passes 0.0505 m from the nearest particle of body 'plate' | cuts no pair | expected a cut through the body
problem: dynamics
dimension: 2
bodies:
  - name: plate
    shape: box
    min: [0.0, 0.0]
    max: [0.01, 0.01]
    spacing: 0.001
    material: steel_elastic
    pre_cracks:
      - {from: [0.06, 0.0], to: [0.06, 0.01]}  #<<
time:
  end_time: 1.0e-6
