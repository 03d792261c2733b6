# expect: key 'bodies[0].file' | particles_unit.csv:3: found x = 0.0015mm (a number followed by 'mm' | expected a finite number
problem: dynamics
dimension: 2
bodies:
  - name: cloud
    shape: file
    file: particles_unit.csv  #<<
    spacing: 0.001
    material: steel_elastic
time:
  end_time: 1.0e-6
