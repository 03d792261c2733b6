# Taylor impact from a CAD surface: the bar of taylor_bar_coarse.yaml (OFHC copper, L0 = 25.4 mm,
# D0 = 7.62 mm, 190 m/s on a rigid frictionless wall, Johnson & Cook 1983), its body given as a
# closed triangle mesh in millimetres (taylor_bar_cylinder_mm.stl: a 64-sided prism written by
# scripts/make_meshes.py) instead of `shape: cylinder`. The lattice is the one `shape: box` would
# put over the mesh's bounding box, cut to the inside of the surface (src/MeshFill.hpp); the
# 64-gon is inscribed in the circle, so at this spacing it holds the same particles as the
# cylinder shape (tests/host_mesh.cpp). Look at the particles before running:
#
#   tlsph check cases/taylor_bar/taylor_bar_mesh.yaml --write-particles taylor_bar_mesh_particles
#   tlsph run cases/taylor_bar/taylor_bar_mesh.yaml --output taylor_bar_mesh_out
problem: dynamics
description: Taylor bar from an STL mesh, OFHC copper, L 25.4 mm, D 7.62 mm, 190 m/s on a rigid frictionless wall
dimension: 3
bodies:
  - name: bar
    shape: mesh
    file: taylor_bar_cylinder_mm.stl  # D0 7.62 mm, L0 25.4 mm (Johnson & Cook 1983); impact face on z = 0
    scale: 0.001              # the file is in millimetres
    spacing: 6.35e-4          # [m] coarse resolution check: 12 across, 40 along
    material: ofhc_copper     # JC A B n C m, D1-D5, G, rho, c_v, T_melt; MG C0 S1 gamma0 a (paper section 5.4)
    velocity: [0.0, 0.0, -190.0]  # [m/s] towards the wall (Johnson & Cook 1983)
    kernel: cubic_spline      # chosen
    h_factor: 1.2             # chosen
    correction: total_lagrangian  # Method B
    hourglass: 0.5            # chosen: the smallest tried that stays stable (0 inverts a particle at 52 us; README)
boundary_conditions:
  - name: rigid_wall          # frictionless rigid wall = symmetry plane z = 0, with mirror particles:
    type: symmetry_plane      # the bar meets its mirror image (the symmetric Taylor test)
    normal: z
    position: 0.0
time:
  end_time: 8.0e-5            # [s] chosen: the bar is at rest by about 60-70 us (README)
  cfl: 0.3
output:
  interval: 1.0e-5            # [s] 9 frames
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
