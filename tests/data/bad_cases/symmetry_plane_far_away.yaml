# expect: key 'boundary_conditions[0]' | symmetry plane 'far' at x = 10 m | mirrors nothing | expected the plane at a body's face
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
boundary_conditions:
  - name: far  #<<
    type: symmetry_plane
    normal: x
    position: 10.0
time:
  end_time: 1.0e-6
