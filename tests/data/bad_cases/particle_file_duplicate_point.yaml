# expect: key 'bodies[0].file' | particles_duplicate.csv:11: found the point (0.0025, 0.0005) again | of line 4 | expected points at least 1e-6 of the spacing
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: particles_duplicate.csv  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
