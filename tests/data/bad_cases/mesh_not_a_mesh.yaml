# expect: key 'bodies[0].file' | bad_not_a_mesh.stl' | is neither a binary STL | expected a mesh file: STL (ASCII or binary), OBJ, PLY or OFF
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_not_a_mesh.stl  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
