# expect: key 'bodies[0].file' | enclosing a volume of 0 | expected a surface that encloses a volume
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_flat.stl  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
