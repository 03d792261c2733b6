# plate_impact_2d.yaml with the paper's difference form of the momentum equation (eq. 68),
#   m_I a_I = -V_I sum_J V_J (P_J - P_I) g_IJ,
# in both plates instead of the variational form; everything else is the same.
# cases/plate_impact_2d/README.md reports what happens ("Difference form": it does not finish).
#
#   tlsph run cases/plate_impact_2d/plate_impact_2d_difference.yaml --output plate_impact_2d_difference_out
#
# Titanium flyer on an aluminium target at 550 m/s, 2D plane strain (paper section 5.2).
# Elastic-perfectly plastic plates, particle-to-particle contact,
# Total Lagrangian correction (Method B), about 5000 particles.
#
# The paper gives the masses per unit thickness (flyer 0.0442 kg/m, target 0.112 kg/m), not the
# sizes. Chosen here: one spacing dx = 0.1 mm for both plates (5020 particles, the paper's 5000);
# flyer 9.8 mm x 1.0 mm (98 x 10 particles, 4530 x 9.8e-6 = 0.0444 kg/m, +0.4 %), target
# 20.2 mm x 2.0 mm (202 x 20 particles, 2780 x 4.04e-5 = 0.1123 kg/m, +0.3 %).
# One-dimensional estimate at the interface (elastic impedances, plane strain P-wave moduli):
#   Z_Ti = rho c_P = 4530 x 6303 = 28.55 MPa s/m, Z_Al = 2780 x 6440 = 17.90 MPa s/m
#   interface velocity u = Z_Ti v0 / (Z_Ti + Z_Al) = 338 m/s, stress Z_Al u = 6.05 GPa
# far above both yield stresses, so both plates yield at the contact.
#
problem: dynamics
description: Ti flyer on Al target, 550 m/s, plane strain, EPP, contact, Method B
dimension: 2
bodies:
  - name: flyer
    shape: box
    min: [-0.0049, 0.0001]  # [m] 9.8 mm wide, centred on x = 0: size chosen from the mass
    max: [0.0049, 0.0011]   # [m] 1.0 mm thick; 0.1 mm gap above the target (NOT STATED: chosen)
    spacing: 1.0e-4         # [m] chosen: 5020 particles in all (paper: 5000)
    material: ti6al4v       # rho 4530, E 116 GPa, nu 0.342 (paper); yield 1098 MPa (chosen, see README)
    velocity: [0.0, -550.0] # [m/s] paper: normal to the target
    kernel: cubic_spline    # chosen (section 5.1's cubic B-spline)
    h_factor: 1.2           # chosen (section 5.1)
    correction: total_lagrangian  # Method B (paper)
    momentum: difference
    hourglass: 0.0          # chosen: none
  - name: target
    shape: box
    min: [-0.0101, -0.002]  # [m] 20.2 mm wide, 2 mm thick: size chosen from the mass
    max: [0.0101, 0.0]
    spacing: 1.0e-4
    material: al2024        # rho 2780, E 74.3 GPa, nu 0.342 (paper); yield 369 MPa (chosen, see README)
    kernel: cubic_spline
    h_factor: 1.2
    correction: total_lagrangian
    momentum: difference
contact:
  type: particle_to_particle  # paper
  penalty_factor: 1.0         # chosen: the solver's default (lattice-spring stiffness)
  pairs: [[flyer, target]]
time:
  end_time: 6.0e-6          # [s] chosen: contact at 0.18 us, waves cross both plates several times
  cfl: 0.3                  # chosen (solver default)
output:
  interval: 5.0e-7          # [s] 13 frames
  timeseries_interval: 1.0e-8
  fields: [velocity, displacement, stress, pressure, von_mises, plastic_strain, density]
probes:
  - name: vy_flyer_centre   # flyer centre, expected to drop to the interface velocity -u
    quantity: velocity_y
    at: [0.0, 0.0006]
  - name: vy_target_top     # target centre just below the contact
    quantity: velocity_y
    at: [0.0, -0.0001]
  - name: sy_target
    quantity: stress_yy
    region: {min: [-0.001, -0.0008], max: [0.001, -0.0004]}
  - name: eps_p_target_top
    quantity: plastic_strain
    region: {min: [-0.001, -0.0003], max: [0.001, 0.0]}
