# expect: key 'bodies[0].spacing' | body 'block' would have about 2.5e+08 particles | a box of 2 x 1 x 1 m at spacing 0.002 m | expected a case that fits
problem: dynamics
dimension: 3
bodies:
  - name: block
    shape: box
    min: [0.0, 0.0, 0.0]
    max: [2.0, 1.0, 1.0]
    spacing: 0.002  #<<
    material: steel_elastic
time:
  end_time: 1.0e-6
