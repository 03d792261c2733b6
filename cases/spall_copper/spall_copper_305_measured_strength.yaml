# What a measured copper spall strength (1.3 GPa instead of the 5.0 GPa that reproduces the
# paper's outcomes) does at 305 m/s: the target spalls early, a scab flies off and the free
# surface shows a pull-back and ring-up. Otherwise as spall_copper_305_fine.yaml.
# Spall of OFHC copper: a copper flyer hits a copper target twice its thickness, 1D strain
# (paper section 5.4). The resolution study of
# spall_copper_305.yaml: dimension: 1 is the same uniaxial state of strain as the paper's 3D column
# between symmetry planes (measured: the 3D column's cross-sections are uniform to 1e-9, and its
# results equal the 1D ones at the same spacing to 0.3 %), at 1/30 of the cost, so the thickness
# can be resolved with 4x finer spacing than the 9375-particle column: dx = 2 um.
#
# Symmetric impact at v0 = 305 m/s: particle velocity behind the shocks up = v0 / 2 = 152.5 m/s,
# Hugoniot pressure p = rho0 (C0 + S1 up) up = 8960 (3940 + 1.489 * 152.5) 152.5 = 5.69 GPa;
# the target's free surface jumps to about 2 up = v0. The release fans from the flyer's rear and
# the target's free surface meet near the target's middle (flyer : target = 1 : 2), where the
# material is pulled in tension: spall, if the tension reaches the spall stress.
#
#   tlsph run cases/spall_copper/spall_copper_305_measured_strength.yaml --output spall_305_measured_out
problem: dynamics
description: OFHC copper plate impact, flyer 1 mm, target 2 mm, 305 m/s, 1D strain, dx 4 um, spall stress 1.3 GPa
dimension: 1
bodies:
  - name: flyer
    shape: box
    min: [-0.001]           # [m] flyer thickness 1 mm: NOT STATED in the paper (only 1:2); chosen
    max: [0.0]
    spacing: 4.0e-6         # [m] 250 particles through the flyer
    material: &copper       # JC strength + damage, Mie-Grueneisen: constants of the paper's section 5.4
      library: ofhc_copper
      spall_stress: 1.3e9   # [Pa] a measured OFHC copper spall strength (order of the plate-impact
                            # literature values, 1.2-1.5 GPa; see README: not verified against a paper here)
    velocity: [305.0]       # [m/s] paper
    kernel: cubic_spline    # chosen (the paper's cubic B-spline of section 5.1)
    h_factor: 1.2           # chosen, as section 5.1
    correction: total_lagrangian  # Method B
  - name: target
    shape: box
    min: [0.0]              # [m] touching: first particles dx apart = the contact distance
    max: [0.002]            # [m] target thickness 2 mm = 2 x flyer: ratio from the paper
    spacing: 4.0e-6         # [m] 500 particles
    material: *copper
    kernel: cubic_spline
    h_factor: 1.2
    correction: total_lagrangian
contact:
  type: particle_to_particle  # paper
  penalty_factor: 1.0         # chosen: the solver's default (lattice-spring stiffness)
time:
  end_time: 1.6e-6          # [s] chosen: free-surface arrival ~0.42 us, pull-back by ~1.0 us
  cfl: 0.3                  # chosen (solver default)
output:
  interval: 1.0e-8          # [s] 161 frames (the plot takes the largest tension over them)
  timeseries_interval: 5.0e-9
  fields: [velocity, stress, pressure, plastic_strain, damage, failed, temperature]
probes:
  - name: v_free_surface    # target back (free) surface: the last particle
    quantity: velocity_x
    at: [0.002]
    expected: 305.0         # ~ impact speed for a symmetric impact
  - name: damage_mid        # target middle (x = 1 mm, half the thickness)
    quantity: damage
    region: {min: [0.00095], max: [0.00105]}
  - name: sxx_mid
    quantity: stress_xx
    region: {min: [0.00095], max: [0.00105]}
