#!/usr/bin/env python3
"""Writes the small triangle meshes the tests and cases use (tests/data/meshes/, cases/taylor_bar/).

    python3 scripts/make_meshes.py

Good meshes: a unit cube (ASCII STL, binary STL, OBJ, OFF, PLY in ASCII and both binary orders), a sphere (a subdivided octahedron projected
onto the sphere, so its bounding box is the sphere's) in metres and in millimetres, a torus
(non-convex, genus 1) and the Taylor bar's cylinder. Bad meshes: a box with a missing face (open),
a cube with one triangle turned over (inconsistent normals), a flat double-sided square (zero
volume) and a file that is no mesh. Everything is computed, nothing is drawn by hand.
"""
import math
import os
import struct

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(TOP, "tests", "data", "meshes")


def cube(lo=(0.0, 0.0, 0.0), hi=(1.0, 1.0, 1.0)):
    """12 outward triangles of the box [lo, hi]."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        tris += [(v[a], v[b], v[c]), (v[a], v[c], v[d])]
    return tris


def sphere(radius, level, centre=(0.0, 0.0, 0.0)):
    """An octahedron subdivided `level` times, its vertices pushed onto the sphere."""
    def norm(p):
        r = math.sqrt(sum(c * c for c in p))
        return tuple(c / r for c in p)
    px, nx, py, ny, pz, nz = (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)
    tris = [(px, py, pz), (py, nx, pz), (nx, ny, pz), (ny, px, pz),
            (py, px, nz), (nx, py, nz), (ny, nx, nz), (px, ny, nz)]
    for _ in range(level):
        out = []
        for a, b, c in tris:
            ab = norm(tuple((i + j) / 2 for i, j in zip(a, b)))
            bc = norm(tuple((i + j) / 2 for i, j in zip(b, c)))
            ca = norm(tuple((i + j) / 2 for i, j in zip(c, a)))
            out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        tris = out
    return [tuple(tuple(centre[k] + radius * p[k] for k in range(3)) for p in t) for t in tris]


def torus(R, r, nu, nv):
    """Torus about z: tube radius r at distance R, nu x nv quads split into outward triangles."""
    def point(i, j):
        u, w = 2 * math.pi * i / nu, 2 * math.pi * j / nv
        return ((R + r * math.cos(w)) * math.cos(u), (R + r * math.cos(w)) * math.sin(u), r * math.sin(w))
    tris = []
    for i in range(nu):
        for j in range(nv):
            i1, j1 = (i + 1) % nu, (j + 1) % nv  # the seam reuses the first ring's vertices exactly
            a, b = point(i, j), point(i1, j)
            c, d = point(i1, j1), point(i, j1)
            tris += [(a, b, c), (a, c, d)]
    return tris


def cylinder(radius, length, segments):
    """Closed cylinder about z from z = 0 to z = length."""
    ring = [(radius * math.cos(2 * math.pi * k / segments), radius * math.sin(2 * math.pi * k / segments))
            for k in range(segments)]
    tris = []
    for k in range(segments):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % segments]
        tris += [((0.0, 0.0, 0.0), (x1, y1, 0.0), (x0, y0, 0.0)),
                 ((0.0, 0.0, length), (x0, y0, length), (x1, y1, length)),
                 ((x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, length)),
                 ((x0, y0, 0.0), (x1, y1, length), (x0, y0, length))]
    return tris


def normal(t):
    a, b, c = t
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    s = math.sqrt(sum(x * x for x in n)) or 1.0
    return tuple(x / s for x in n)


def write_stl_ascii(path, tris):
    with open(path, "w") as f:
        f.write("solid tlsph\n")
        for t in tris:
            f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % normal(t))
            for p in t:
                f.write("      vertex %.9g %.9g %.9g\n" % p)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid tlsph\n")


def write_stl_binary(path, tris):
    with open(path, "wb") as f:
        f.write(b"tlsph scripts/make_meshes.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(struct.pack("<H", 0))


def indexed(tris, first):
    index, verts, faces = {}, [], []
    for t in tris:
        face = []
        for p in t:
            if p not in index:
                index[p] = len(verts) + first
                verts.append(p)
            face.append(index[p])
        faces.append(face)
    return verts, faces


def write_off(path, tris):
    verts, faces = indexed(tris, 0)
    with open(path, "w") as f:
        f.write("OFF\n# tlsph scripts/make_meshes.py\n%d %d 0\n" % (len(verts), len(faces)))
        for p in verts:
            f.write("%.9g %.9g %.9g\n" % p)
        for a, b, c in faces:
            f.write("3 %d %d %d\n" % (a, b, c))


def write_ply(path, tris, form):
    """form: ascii, binary_little_endian or binary_big_endian; double x y z, int indices."""
    verts, faces = indexed(tris, 0)
    with open(path, "wb") as f:
        f.write(("ply\nformat %s 1.0\ncomment tlsph scripts/make_meshes.py\nelement vertex %d\n"
                 "property double x\nproperty double y\nproperty double z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (form, len(verts), len(faces))).encode())
        order = "<" if form == "binary_little_endian" else ">"
        for p in verts:
            f.write(("%.17g %.17g %.17g\n" % p).encode() if form == "ascii" else struct.pack(order + "3d", *p))
        for t in faces:
            f.write(("3 %d %d %d\n" % tuple(t)).encode() if form == "ascii" else struct.pack(order + "B3i", 3, *t))


def write_obj(path, tris):
    verts, faces = indexed(tris, 1)
    with open(path, "w") as f:
        f.write("# tlsph scripts/make_meshes.py\n")
        for p in verts:
            f.write("v %.9g %.9g %.9g\n" % p)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a, b, c))


def main():
    os.makedirs(MESHES, exist_ok=True)
    m = lambda name: os.path.join(MESHES, name)
    write_stl_ascii(m("cube.stl"), cube())
    write_stl_binary(m("cube_binary.stl"), cube())
    write_obj(m("cube.obj"), cube())
    write_off(m("cube.off"), cube())
    write_ply(m("cube.ply"), cube(), "ascii")
    write_ply(m("cube_le.ply"), cube(), "binary_little_endian")
    write_ply(m("cube_be.ply"), cube(), "binary_big_endian")
    write_stl_binary(m("sphere_m.stl"), sphere(0.005, 3))
    write_stl_binary(m("sphere_mm.stl"), sphere(5.0, 3))
    write_obj(m("torus.obj"), torus(2.0, 0.75, 30, 15))
    open_box = cube()[:-2]                      # the x = x0 face is missing
    write_stl_ascii(m("bad_open_box.stl"), open_box)
    flipped = cube()
    a, b, c = flipped[3]
    flipped[3] = (a, c, b)                      # one triangle turned over
    write_stl_ascii(m("bad_flipped_triangle.stl"), flipped)
    # Two overlapping cubes in one file, not joined by a Boolean union: each closed and consistent,
    # the surface crossing itself where their faces meet (no two faces in one plane).
    write_stl_ascii(m("bad_self_intersecting.stl"), cube() + cube((0.5, 0.3, 0.2), (1.5, 1.3, 1.2)))
    # A tetrahedron whose four corners lie in one plane: closed and consistently oriented, no volume.
    p0, p1, p2, p3 = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.25, 0.25, 0.0)
    write_stl_ascii(m("bad_flat.stl"), [(p0, p2, p1), (p0, p1, p3), (p1, p2, p3), (p2, p0, p3)])
    with open(m("bad_not_a_mesh.stl"), "w") as f:
        f.write("this is not a mesh\n")
    # The cube with its last face naming a ninth vertex of eight.
    with open(m("cube.obj")) as f:
        lines = f.read().splitlines()
    lines[-1] = "f 1 7 9"
    with open(m("bad_face_index.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    # Headers that announce far more than the file holds (a reader that believed them allocated
    # until the memory ran out).
    with open(m("bad_lying_header.ply"), "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
                "property float z\nelement face 2000000000\nproperty list uchar int vertex_indices\n"
                "end_header\n0 0 0\n")
    with open(m("bad_lying_header.off"), "w") as f:
        f.write("OFF\n100000000 100000000 0\n0 0 0\n")
    # The Taylor bar of cases/taylor_bar: D0 7.62 mm, L0 25.4 mm, in millimetres (scale: 0.001).
    write_stl_binary(os.path.join(TOP, "cases", "taylor_bar", "taylor_bar_cylinder_mm.stl"),
                     cylinder(3.81, 25.4, 64))


if __name__ == "__main__":
    main()
