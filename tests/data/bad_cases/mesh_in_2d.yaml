# expect: key 'bodies[0].shape' | found 'mesh' | a mesh is a 3D surface
problem: dynamics
dimension: 2
bodies:
  - name: part
    shape: mesh  #<<
    file: ../meshes/cube.stl
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
