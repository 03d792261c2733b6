# wave_bar.yaml with the paper's difference form of the momentum equation (eq. 68),
#   m_I a_I = -V_I sum_J V_J (P_J - P_I) g_IJ,
# instead of the variational form; everything else is the same. cases/wave_bar/README.md compares
# the two ("Difference form").
#
#   tlsph run cases/wave_bar/wave_bar_difference.yaml --output wave_bar_difference_out
#
# An elastic steel bar hit by a piston, in one-dimensional strain (dimension: 1, so every particle
# moves along x only and the lateral strain is zero). The piston is the bar's two leftmost
# particle layers, driven at v0 = 10 m/s from t = 0.
#
# Analytic answer (uniaxial strain): the P-wave speed c = sqrt((K + 4G/3) / rho) = 5856 m/s for
# E = 200 GPa, nu = 0.3, rho = 7850 kg/m^3; behind the front v_x = v0 and
# sigma_xx = -rho c v0 = -459.7 MPa; the front reaches a point at distance d from the piston face
# at t = d / c (8.54 us at x = 0.05 m, 17.08 us at x = 0.1 m). The free right end (0.2 m, reached
# at 34.2 us) reflects the front as a release wave that doubles the velocity (x = 0.15 m at 42.7 us).
#
#   tlsph run cases/wave_bar/wave_bar.yaml --output wave_bar_out
problem: dynamics
description: steel bar, piston impact at 10 m/s, 1D strain
dimension: 1
bodies:
  - name: bar
    shape: box
    min: [-0.0001]          # [m] x < 0: the two piston layers
    max: [0.2]              # [m] the bar is 0.2 m long
    spacing: 0.00005        # [m] 4002 particles
    material: steel_elastic # library: rho 7850, E 200 GPa, nu 0.3
    kernel: cubic_spline
    h_factor: 1.2
    correction: total_lagrangian
    momentum: difference
boundary_conditions:
  - name: piston
    type: velocity
    region: {min: [-0.0001], max: [0.0]}
    velocity: [10.0]        # [m/s]
time:
  end_time: 4.5e-5          # [s]
  cfl: 0.3
output:
  interval: 2.5e-6          # [s] particle fields: 19 frames
  timeseries_interval: 1.0e-7
  fields: [velocity, displacement, stress, pressure, density]
checkpoint:
  interval: 2000            # [steps]
  keep: 2
probes:
  - name: vx_quarter
    quantity: velocity_x
    at: [0.05]
    arrival_from: [0.0]
    expected: 10.0
  - name: vx_middle
    quantity: velocity_x
    at: [0.1]
    arrival_from: [0.0]
    expected: 10.0
  - name: vx_three_quarters
    quantity: velocity_x
    at: [0.15]
    arrival_from: [0.0]
    expected: 10.0
  - name: sxx_middle
    quantity: stress_xx
    region: {min: [0.099], max: [0.101]}
    arrival_from: [0.0]
    expected: -4.597e8
