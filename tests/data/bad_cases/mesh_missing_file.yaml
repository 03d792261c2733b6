# expect: key 'bodies[0].file' | no such file | expected a mesh file
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/no_such_mesh.stl  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
