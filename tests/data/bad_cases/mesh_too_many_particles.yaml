# expect: key 'bodies[0].spacing' | body 'ring' would have about | a mesh in a box of | expected at most 2147483647
problem: dynamics
dimension: 3
bodies:
  - name: ring
    shape: mesh
    file: ../meshes/torus.obj
    scale: 1.0
    spacing: 0.0005  #<<
    material: steel_elastic
time:
  end_time: 1.0e-6
