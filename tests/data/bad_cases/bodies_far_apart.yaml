# expect: key 'bodies' | the particles span 1000 m in x (from body 'a' to body 'b') | more than the 2^28 cells the neighbour search holds
problem: dynamics
dimension: 2
bodies:
  - {name: a, shape: box, min: [0, 0], max: [0.01, 0.01], spacing: 0.001, material: steel_elastic}
  - {name: b, shape: box, min: [1000.0, 1000.0], max: [1000.01, 1000.01], spacing: 0.001, material: steel_elastic}  #<<
contact: {}
time: {end_time: 1.0e-6}
