# expect: key 'bodies[0].spacing' | body 'rod' would have about 3e+09 particles | a box of 3e+09 m at spacing 1 m | expected at most 2147483647
problem: dynamics
dimension: 1
bodies:
  - name: rod
    shape: box
    min: [0.0]
    max: [3.0e9]
    spacing: 1.0  #<<
    material: steel_elastic
time:
  end_time: 1.0e-6
