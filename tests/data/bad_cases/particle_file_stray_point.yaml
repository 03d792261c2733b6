# expect: key 'bodies[0].file' | particles_stray.csv:18: found the point (0.0015, 1.5) with no other point within 3 kernel radii | expected every point near the rest of the body
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: particles_stray.csv  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
