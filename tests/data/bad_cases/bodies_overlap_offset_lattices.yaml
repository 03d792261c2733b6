# expect: key 'bodies' | bodies 'left' and 'right' overlap at the start | lies 0.001 m inside the box of 'right' | expected at most a quarter of its spacing
# The two lattices are offset by half a spacing in x and in y: their particles stay 0.71 spacings
# apart, and the distance rule alone (half a spacing) passed this case.
problem: dynamics
dimension: 2
bodies:
  - {name: left, shape: box, min: [0.0, 0.0], max: [0.01, 0.01], spacing: 0.001, material: steel_elastic}
  - {name: right, shape: box, min: [0.0045, 0.0005], max: [0.0145, 0.0105], spacing: 0.001, material: steel_elastic}  #<<
time:
  end_time: 1.0e-6
