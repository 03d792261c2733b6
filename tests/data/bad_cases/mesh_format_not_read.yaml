# expect: key 'bodies[0].file' | is not named .stl, .obj, .ply or .off | expected a mesh file: STL (ASCII or binary), OBJ, PLY or OFF
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_cube.3mf  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
