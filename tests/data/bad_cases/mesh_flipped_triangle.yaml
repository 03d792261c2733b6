# expect: key 'bodies[0].file' | 3 edge(s) where two triangles have opposite normals | expected a closed surface whose neighbouring triangles are oriented alike
problem: dynamics
dimension: 3
bodies:
  - name: part
    shape: mesh
    file: ../meshes/bad_flipped_triangle.stl  #<<
    spacing: 0.1
    material: steel_elastic
time:
  end_time: 1.0e-6
