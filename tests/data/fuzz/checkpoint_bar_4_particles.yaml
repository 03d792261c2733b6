# The case behind checkpoint_bar_4_particles.h5, the fuzz seed of tests/fuzz/fuzz_checkpoint_file:
#   tlsph run checkpoint_bar_4_particles.yaml --no-plot --output out  (out/checkpoint_000000001.h5)
problem: dynamics
dimension: 1
bodies:
  - {name: bar, shape: box, min: [0], max: [0.004], spacing: 0.001, material: steel_elastic}
boundary_conditions:
  - {name: piston, type: velocity, region: {min: [0], max: [0.001]}, velocity: [10.0]}
time: {end_time: 1.0e-8}
output: {interval: 1.0e-6, fields: []}
checkpoint: {interval: 1, keep: 1}
