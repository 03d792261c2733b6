# expect: key 'bodies[0].file' | particles_volume_inf.csv:5: found volume = inf | expected a finite number
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: particles_volume_inf.csv  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
