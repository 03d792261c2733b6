# expect: key 'bodies[0].file' | header that announces | in a file of | expected a mesh file: STL (ASCII or binary), OBJ, PLY or OFF
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_lying_header.off  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
