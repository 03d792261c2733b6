# expect: found a second YAML document | holding key 'time' at line 12 | expected one document per case file
problem: dynamics
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [0.0]
    max: [0.01]
    spacing: 0.001
    material: steel_elastic
---  #<<
time:
  end_time: 1.0e-6
