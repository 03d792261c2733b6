# expect: key 'contact.pairs[0]' | found the body 'a' paired with itself | expected two different bodies
problem: dynamics
dimension: 2
bodies:
  - {name: a, shape: box, min: [0, 0], max: [0.01, 0.01], spacing: 0.001, material: steel_elastic}
  - {name: b, shape: box, min: [0.02, 0], max: [0.03, 0.01], spacing: 0.001, material: steel_elastic}
contact:
  pairs: [[a, a]]  #<<
time: {end_time: 1.0e-6}
