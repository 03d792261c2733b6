# expect: key 'bodies[0].file' | whose surface crosses itself | pair(s) of triangles pierce each other, the first at ( | expected a surface that does not cross itself
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_self_intersecting.stl  #<<
    scale: 0.01
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
