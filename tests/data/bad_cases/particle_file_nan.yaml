# expect: key 'bodies[0].file' | particles_nan.csv:7: found y = nan | expected a finite number
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: particles_nan.csv  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
