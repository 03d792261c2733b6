# expect: key 'bodies[0].spacing' | body 'slab' would have about 1e+13 particles | found 1e+13 lattice points | expected at most 2147483647 (32-bit particle indices)
problem: dynamics
dimension: 3
bodies:
  - name: slab
    shape: box
    min: [0.0, 0.0, 0.0]
    max: [100.0, 100.0, 1.0]
    spacing: 0.001  #<<
    material: steel_elastic
time:
  end_time: 1.0e-6
