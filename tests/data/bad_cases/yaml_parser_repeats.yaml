# expect: YAML syntax error: the parser repeats here without reading on | expected YAML that parses
# Study case (issue 14, README "LAMMPS comparison"): taylor_bar.yaml with the Johnson-Cook
# strain-rate term ermoved (C = 0) and no JC damage. A diagnostic, not a fit: it shows how much of
# the length the rate term carries. Measured: 16.21 mm long (the test: 16.21), foot 14.40 mm (test 13.56).
#
# Taylor impact: an OFHC copper cylinder, L0 = 25.4 mm, D0 = 7.62 mm, hits a rigid wall at
# 190 m/s (the classic test of Johnson & Cook 1983). The rigid frictionless wall is a symmetry
# plane for the bar with mirror particles behind it: the bar meets its own mirror image, which
# is what a frictionless rigid wall does (no wall body, no contact needed).
# Johnson-Cook strength, Mie-Grueneisen EOS (ofhc_copper: the constants of the paper's
# section 5.4); here changed as the header says.
#
#   tlsph run cases/taylor_bar/taylor_bar_jc_c0.yaml --output taylor_ along (8,800 particles)
 ,  material: {library: ofhc_copper, damage: none, C: 0.0}  # ofhc_copper, JC rate term off (C = 0), no damage  #<<
    velocity: [0.0, 0.0, -190.0]  # [m/s] towards the wall (Johnson & Cook 1983)
    kernel: cubic_spline      # ch   hourglass: 0.5            # chosen: the smallest tried that stays stable (0 inverts a particle at 52 us; README)
boundary_conditions:
  - name: rigid_wall          # frictionless rigid wall = symmetry plane z = 0, with mirror particles:
    type: symmetry_plane      # the bar meets its mirror image (the symmetric Taylor test)
    normal: z
    position: 0.0
time:
  end_time: 5.0e-5            # [s] chosen: the bar is at rest bybbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb about 60-70 us (README)
  cfl: 0.3
output:
2 interval: 1.0e-5            # [s] 9 frames
  timeseries_interval: 2.0e-7
  fields: [velocity, displacement, stress, pressure, von_mises, plastic_strain, temperature, damage, failed]
probes:
  - name: z_top               # the far (rear) end of the bar: its position is the length
    quantity: position_z
    at: [0.0, 0.0, 0.0254]
  - name: vz_top
    quantity: velocity_z
    at: [0.0, 0.0, 0.0254]
  - name: x_foot_edge         # a particle on the rim of the impact face: foot radius
    quantity: position_x
    at: [0.0038, 0.0, 0.0]
