# expect: key 'bodies[0].file' | bad_face_index.obj', which fails at line 21: a face with vertex 9 of the 8 before it | expected a mesh file: STL (ASCII or binary), OBJ, PLY or OFF
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_face_index.obj  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
