# Spall of OFHC copper: a copper flyer hits a copper target twice its thickness (paper section
# 5.4). As in the paper: 3D, 9375 particles, symmetry planes
# on the four lateral faces (mirror particles: a uniaxial state of strain), particle-to-particle
# contact between the plates. The column is 5 x 5 particles wide and 125 + 250 long.
#
# Symmetric impact at v0 = 305.0 m/s: particle velocity behind the shocks up = v0 / 2 = 152.5 m/s,
# Hugoniot pressure p = rho0 (C0 + S1 up) up = 8960 (3940 + 1.489 * 152.5) 152.5 = 5.69 GPa;
# the target's free surface jumps to about 2 up = v0. The release waves from the flyer's rear
# and the target's free surface meet near the target's middle (flyer : target = 1 : 2), where
# the material is pulled in tension: spall, if the tension reaches the spall stress.
#
#   tlsph run cases/spall_copper/spall_copper_305.yaml --output spall_305_out
problem: dynamics
description: OFHC copper plate impact, flyer 1 mm, target 2 mm, 305.0 m/s, 3D column in 1D strain
dimension: 3
bodies:
  - name: flyer
    shape: box
    min: [-0.001, 0.0, 0.0]     # [m] flyer thickness 1 mm: NOT STATED in the paper (only 1:2); chosen
    max: [0.0, 4.0e-5, 4.0e-5]  # [m] lateral 40 um = 5 particles: the thinnest column the mirror planes allow
    spacing: 8.0e-6             # [m] 125 x 5 x 5 = 3125 particles; with the target 9375 (paper)
    material: &copper           # JC strength + damage, Mie-Grueneisen: the constants of the paper's section 5.4
      library: ofhc_copper
      spall_stress: 5.0e9       # [Pa] NOT STATED in the paper: chosen so that the paper's outcomes
                                # (spall at 305 m/s, none at 290) come out: the largest tensile stress
                                # is 4.87-4.88 GPa at 290 m/s and 5.11-5.14 GPa at 305 m/s without
                                # failure (dx 2-8 um). Measured copper spall strengths are far lower
                                # (~1.3 GPa: see README and spall_copper_305_measured_strength.yaml)
    velocity: [305.0, 0.0, 0.0]   # [m/s] paper
    kernel: cubic_spline        # chosen (the paper's cubic B-spline of section 5.1)
    h_factor: 1.2               # chosen, as section 5.1
    correction: total_lagrangian  # Method B
  - name: target
    shape: box
    min: [0.0, 0.0, 0.0]        # [m] touching: the facing particles are dx apart = the contact distance
    max: [0.002, 4.0e-5, 4.0e-5]  # [m] target thickness 2 mm = 2 x flyer: ratio from the paper
    spacing: 8.0e-6             # [m] 250 x 5 x 5 = 6250 particles
    material: *copper
    kernel: cubic_spline
    h_factor: 1.2
    correction: total_lagrangian
contact:
  type: particle_to_particle    # paper
  penalty_factor: 1.0           # chosen: the solver's default (lattice-spring stiffness)
boundary_conditions:            # the paper's symmetry planes on the lateral faces (mirror particles)
  - {name: side_y0, type: symmetry_plane, normal: y, position: 0.0}
  - {name: side_y1, type: symmetry_plane, normal: y, position: 4.0e-5}
  - {name: side_z0, type: symmetry_plane, normal: z, position: 0.0}
  - {name: side_z1, type: symmetry_plane, normal: z, position: 4.0e-5}
time:
  end_time: 1.6e-6              # [s] chosen: free-surface arrival ~0.42 us, pull-back by ~1.0 us
  cfl: 0.3                      # chosen (solver default)
output:
  interval: 5.0e-8              # [s] 33 frames (the plot takes the largest tension over them)
  timeseries_interval: 5.0e-9
  fields: [velocity, stress, pressure, plastic_strain, damage, failed, temperature]
probes:
  - name: v_free_surface        # target back (free) surface, centre of the column
    quantity: velocity_x
    at: [0.002, 2.0e-5, 2.0e-5]
    expected: 305.0               # ~ impact speed for a symmetric impact
  - name: damage_mid            # target middle (x = 1 mm, half the thickness)
    quantity: damage
    region: {min: [0.00095, 0.0, 0.0], max: [0.00105, 4.0e-5, 4.0e-5]}
  - name: sxx_mid
    quantity: stress_xx
    region: {min: [0.00095, 0.0, 0.0], max: [0.00105, 4.0e-5, 4.0e-5]}
