# expect: key 'bodies[0].file' | 4 open edge(s), the first at ( | the surface has a hole | expected a closed surface
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_open_box.stl  #<<
    scale: 0.01
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
