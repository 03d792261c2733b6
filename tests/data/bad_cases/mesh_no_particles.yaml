# expect: key 'bodies[0]' | 'ring' has no particles | expected at least one particle
problem: dynamics
dimension: 3
bodies:
  - name: ring  #<<
    shape: mesh
    file: ../meshes/torus.obj
    spacing: 10.0
    material: steel_elastic
time:
  end_time: 1.0e-6
