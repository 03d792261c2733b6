# expect: key 'bodies[0].file' | found '/dev/zero' (not a regular file | expected a particle CSV file
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: /dev/zero  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
