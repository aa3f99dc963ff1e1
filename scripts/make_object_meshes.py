#!/usr/bin/env python3
"""Writes the object meshes of the dataset catalogue in terrains/objects/ (deterministic,
python3 standard library only).

Every mesh is an OFF file in the object frame O of CatalogueObject.mesh (dataset.proto):
FRD-like and right-handed (x along the object's length, y to its right, z DOWN), metres,
resting upright with its lowest point at z = 0 and every vertex at z <= 0, its horizontal
bounding box centred on x = y = 0. Every mesh is closed (each edge shared by exactly two
faces of a shell) and wound so that the right-hand normal (v1 - v0) x (v2 - v0) points out
of the object; the script checks both, and that the enclosed volume is positive, before it
writes anything. Coordinates are written with 6 decimals (1 um).

    python3 scripts/make_object_meshes.py          # rewrites terrains/objects/*.off
"""
import math
import pathlib

OBJECTS = pathlib.Path(__file__).resolve().parent.parent / "terrains" / "objects"


class Mesh:
    """Vertices (x, y, z) and polygonal faces (vertex index lists)."""

    def __init__(self):
        self.vertices = []
        self.faces = []

    def add_vertex(self, p):
        self.vertices.append((float(p[0]), float(p[1]), float(p[2])))
        return len(self.vertices) - 1

    def append(self, other):
        offset = len(self.vertices)
        self.vertices.extend(other.vertices)
        self.faces.extend([[i + offset for i in f] for f in other.faces])


def loft(rings, closed_rings=True, cap_start=True, cap_end=True):
    """A tube through rings (lists of points, all of the same length): quads between
    consecutive rings, and fan caps (around the ring's centroid) at both ends. Returns a
    Mesh whose winding is made outward by orient_outward afterwards."""
    mesh = Mesh()
    n = len(rings[0])
    index = []
    for ring in rings:
        assert len(ring) == n
        index.append([mesh.add_vertex(p) for p in ring])
    for k in range(len(rings) - 1):
        a, b = index[k], index[k + 1]
        for i in range(n if closed_rings else n - 1):
            j = (i + 1) % n
            mesh.faces.append([a[i], a[j], b[j], b[i]])
    for ring_index, reverse in ((0, False), (len(rings) - 1, True)):
        if (ring_index == 0 and not cap_start) or (ring_index != 0 and not cap_end):
            continue
        ring = rings[ring_index]
        centre = tuple(sum(p[c] for p in ring) / n for c in range(3))
        c = mesh.add_vertex(centre)
        ids = index[ring_index]
        for i in range(n):
            j = (i + 1) % n
            tri = [c, ids[j], ids[i]]
            mesh.faces.append(tri[::-1] if reverse else tri)
    return mesh


def signed_volume(mesh):
    volume = 0.0
    for f in mesh.faces:
        v0 = mesh.vertices[f[0]]
        for k in range(1, len(f) - 1):
            v1, v2 = mesh.vertices[f[k]], mesh.vertices[f[k + 1]]
            volume += (v0[0] * (v1[1] * v2[2] - v1[2] * v2[1]) - v0[1] * (v1[0] * v2[2] - v1[2] * v2[0]) +
                       v0[2] * (v1[0] * v2[1] - v1[1] * v2[0])) / 6.0
    return volume


def orient_outward(mesh):
    """Flips every face when the (consistently wound) mesh encloses a negative volume."""
    if signed_volume(mesh) < 0.0:
        mesh.faces = [f[::-1] for f in mesh.faces]
    return mesh


def check_closed_and_consistent(mesh, name):
    """Every directed edge appears once and its reverse once: closed, consistently wound."""
    directed = {}
    for f in mesh.faces:
        for k in range(len(f)):
            edge = (f[k], f[(k + 1) % len(f)])
            assert edge[0] != edge[1], f"{name}: degenerate edge"
            directed[edge] = directed.get(edge, 0) + 1
    for (a, b), count in directed.items():
        assert count == 1, f"{name}: edge {a}-{b} used {count} times in one direction"
        assert directed.get((b, a), 0) == 1, f"{name}: edge {a}-{b} has no opposite (open mesh)"
    assert signed_volume(mesh) > 0.0, f"{name}: not wound outwards"


def normalise_frame(mesh):
    """Moves the mesh so its horizontal bounding box is centred on x = y = 0 and its
    lowest point (largest z, z is down) is at z = 0."""
    xs = [p[0] for p in mesh.vertices]
    ys = [p[1] for p in mesh.vertices]
    zs = [p[2] for p in mesh.vertices]
    dx, dy, dz = -(min(xs) + max(xs)) / 2.0, -(min(ys) + max(ys)) / 2.0, -max(zs)
    mesh.vertices = [(x + dx, y + dy, z + dz) for x, y, z in mesh.vertices]
    return mesh


def cylinder_x(diameter_m, length_m, segments):
    """A capped cylinder lying along x."""
    r = diameter_m / 2.0
    rings = []
    for x in (-length_m / 2.0, length_m / 2.0):
        rings.append([(x, r * math.cos(2 * math.pi * i / segments), r * math.sin(2 * math.pi * i / segments))
                      for i in range(segments)])
    return loft(rings)


def revolve_z(profile, segments):
    """Surface of revolution about the z axis of profile [(radius, z), ...] running from
    one pole (radius 0) to the other, so the result is closed without caps."""
    assert profile[0][0] == 0.0 and profile[-1][0] == 0.0
    mesh = Mesh()
    top = mesh.add_vertex((0.0, 0.0, profile[0][1]))
    rings = []
    for radius, z in profile[1:-1]:
        rings.append([mesh.add_vertex((radius * math.cos(2 * math.pi * i / segments),
                                       radius * math.sin(2 * math.pi * i / segments), z))
                      for i in range(segments)])
    bottom = mesh.add_vertex((0.0, 0.0, profile[-1][1]))
    n = segments
    for i in range(n):
        j = (i + 1) % n
        mesh.faces.append([top, rings[0][i], rings[0][j]])
        for k in range(len(rings) - 1):
            mesh.faces.append([rings[k][i], rings[k + 1][i], rings[k + 1][j], rings[k][j]])
        mesh.faces.append([bottom, rings[-1][j], rings[-1][i]])
    return mesh


def sphere(diameter_m, segments, stacks):
    r = diameter_m / 2.0
    profile = [(0.0, -r)]
    for k in range(1, stacks):
        theta = math.pi * k / stacks
        profile.append((r * math.sin(theta), -r * math.cos(theta)))
    profile.append((0.0, r))
    return revolve_z(profile, segments)


def truncated_cone(base_diameter_m, top_diameter_m, height_m, segments):
    """Frustum standing on its base (z = 0), top at z = -height."""
    rb, rt = base_diameter_m / 2.0, top_diameter_m / 2.0
    profile = [(0.0, -height_m), (rt, -height_m), (rb, 0.0), (0.0, 0.0)]
    return revolve_z(profile, segments)


def torus_flat(major_radius_m, radial_semi_axis_m, vertical_semi_axis_m, major_segments, minor_segments):
    """A torus lying flat (axis along z) with an elliptical cross-section."""
    mesh = Mesh()
    ids = []
    for i in range(major_segments):
        phi = 2 * math.pi * i / major_segments
        row = []
        for j in range(minor_segments):
            theta = 2 * math.pi * j / minor_segments
            rho = major_radius_m + radial_semi_axis_m * math.cos(theta)
            row.append(mesh.add_vertex((rho * math.cos(phi), rho * math.sin(phi),
                                        vertical_semi_axis_m * math.sin(theta))))
        ids.append(row)
    for i in range(major_segments):
        i2 = (i + 1) % major_segments
        for j in range(minor_segments):
            j2 = (j + 1) % minor_segments
            mesh.faces.append([ids[i][j], ids[i2][j], ids[i2][j2], ids[i][j2]])
    return mesh


def box(length_m, width_m, height_m, x0=0.0, z_bottom=0.0):
    """Axis-aligned box centred on (x0, 0), bottom face at z_bottom (z down)."""
    mesh = Mesh()
    hx, hy = length_m / 2.0, width_m / 2.0
    for z in (z_bottom, z_bottom - height_m):
        for x, y in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)):
            mesh.add_vertex((x0 + x, y, z))
    mesh.faces = [[0, 1, 2, 3], [4, 7, 6, 5], [0, 4, 5, 1], [1, 5, 6, 2], [2, 6, 7, 3], [3, 7, 4, 0]]
    return mesh


def cable(diameter_m, length_m, along_segments, around_segments):
    """A sinuous cable lying on the seabed: a tube along y = sum of two gentle sines of x."""
    r = diameter_m / 2.0
    rings = []
    for k in range(along_segments + 1):
        x = -length_m / 2.0 + length_m * k / along_segments
        y = 0.35 * math.sin(2 * math.pi * x / 9.0) + 0.12 * math.sin(2 * math.pi * x / 3.7 + 0.6)
        dy = (0.35 * 2 * math.pi / 9.0 * math.cos(2 * math.pi * x / 9.0) +
              0.12 * 2 * math.pi / 3.7 * math.cos(2 * math.pi * x / 3.7 + 0.6))
        norm = math.hypot(1.0, dy)
        nx, ny = -dy / norm, 1.0 / norm  # horizontal normal of the path
        ring = []
        for i in range(around_segments):
            a = 2 * math.pi * i / around_segments
            ring.append((x + r * math.cos(a) * nx, y + r * math.cos(a) * ny, r * math.sin(a)))
        rings.append(ring)
    return loft(rings)


def wreck():
    """A small ship-like hull, 20 m long, 6 m beam, 3 m from keel to deck, with a deckhouse
    5 m x 3.2 m x 1 m aft of midships: lofted superellipse sections from a transom stern to a
    fine bow, closed by a flat deck."""
    length, beam, depth = 20.0, 6.0, 3.0
    stations, half_points = 41, 12
    rings = []
    for k in range(stations):
        xn = -1.0 + 2.0 * k / (stations - 1)  # -1 stern, +1 bow
        if xn >= 0.0:
            half_beam = beam / 2.0 * math.sqrt(max(1.0 - xn ** 2.4, 0.0))
        else:
            half_beam = beam / 2.0 * (1.0 - 0.3 * xn ** 4)
        half_beam = max(half_beam, 0.06)
        keel = depth * (1.0 - (0.55 * xn ** 6 if xn >= 0.0 else 0.25 * xn ** 8))
        ring = []
        # u from 0 (starboard deck edge) through the keel (pi/2) to pi (port deck edge);
        # the ring closes along the deck.
        for i in range(2 * half_points + 1):
            u = math.pi * i / (2 * half_points)
            cu, su = math.cos(u), math.sin(u)
            y = half_beam * math.copysign(abs(cu) ** (2.0 / 3.0), cu)
            z = -depth + keel * abs(su) ** (2.0 / 3.0)
            ring.append((length / 2.0 * xn, y, z))
        rings.append(ring)
    hull = orient_outward(loft(rings))
    deckhouse = orient_outward(box(5.0, 3.2, 1.0, x0=-4.0, z_bottom=-depth))
    check_closed_and_consistent(hull, "wreck hull")
    check_closed_and_consistent(deckhouse, "wreck deckhouse")
    hull.append(deckhouse)
    return hull


def icosphere(subdivisions):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    verts = [tuple(c / math.sqrt(1 + t * t) for c in v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
             (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        midpoint = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                p = [(verts[a][c] + verts[b][c]) / 2.0 for c in range(3)]
                n = math.sqrt(sum(c * c for c in p))
                verts.append(tuple(c / n for c in p))
                midpoint[key] = len(verts) - 1
            return midpoint[key]

        new_faces = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    mesh = Mesh()
    mesh.vertices = list(verts)
    mesh.faces = [list(f) for f in faces]
    return mesh


def rock(seed, size_m, flatten):
    """An irregular rock: an icosphere whose radius is perturbed by a few random lobes
    (sums of cosines of the angle to random directions, from a fixed LCG), then squashed
    vertically by `flatten` and scaled to about size_m across."""
    state = seed

    def rand():
        nonlocal state
        state = (state * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        return (state >> 11) / float(1 << 53)

    lobes = []
    for _ in range(9):
        z = 2.0 * rand() - 1.0
        a = 2.0 * math.pi * rand()
        s = math.sqrt(1.0 - z * z)
        lobes.append(((s * math.cos(a), s * math.sin(a), z), 0.05 + 0.13 * rand(), 1.0 + 3.0 * rand()))
    mesh = icosphere(3)
    out = []
    for v in mesh.vertices:
        radius = 1.0
        for d, amp, sharp in lobes:
            c = v[0] * d[0] + v[1] * d[1] + v[2] * d[2]
            radius += amp * (max(c, 0.0) ** sharp - 0.3)
        radius = max(radius, 0.45)
        out.append((v[0] * radius * size_m / 2.0 * (1.0 + 0.04 * rand()),
                    v[1] * radius * size_m / 2.0 * 0.85,
                    v[2] * radius * size_m / 2.0 * flatten))
    mesh.vertices = out
    return orient_outward(mesh)


def write_off(mesh, name, description):
    mesh = normalise_frame(orient_outward(mesh))
    check_closed_and_consistent(mesh, name)
    xs = [p[0] for p in mesh.vertices]
    ys = [p[1] for p in mesh.vertices]
    zs = [p[2] for p in mesh.vertices]
    lines = ["OFF"]
    for text in description:
        lines.append("# " + text)
    lines.append(f"# Frame O: x along the object, y right, z down; lowest point z = 0; metres. "
                 f"Bounds x [{min(xs):.3f}, {max(xs):.3f}], y [{min(ys):.3f}, {max(ys):.3f}], "
                 f"z [{min(zs):.3f}, {max(zs):.3f}].")
    lines.append("# Generated by scripts/make_object_meshes.py; do not edit.")
    lines.append(f"{len(mesh.vertices)} {len(mesh.faces)} 0")

    def fmt(value):
        text = f"{value:.6f}"
        return "0.000000" if text == "-0.000000" else text

    for x, y, z in mesh.vertices:
        lines.append(f"{fmt(x)} {fmt(y)} {fmt(z)}")
    for f in mesh.faces:
        lines.append(" ".join([str(len(f))] + [str(i) for i in f]))
    (OBJECTS / name).write_text("\n".join(lines) + "\n")
    print(f"{name}: {len(mesh.vertices)} vertices, {len(mesh.faces)} faces, "
          f"{max(xs) - min(xs):.3f} x {max(ys) - min(ys):.3f} x {max(zs) - min(zs):.3f} m, "
          f"volume {signed_volume(mesh):.3f} m^3")


def main():
    OBJECTS.mkdir(parents=True, exist_ok=True)
    write_off(cylinder_x(0.53, 2.0, 32), "mine_cylinder.off",
              ["Cylindrical ground mine, diameter 0.53 m, length 2.0 m, lying with its axis along x."])
    write_off(sphere(1.0, 32, 16), "mine_sphere.off", ["Spherical moored/ground mine, diameter 1.0 m."])
    write_off(truncated_cone(0.98, 0.40, 0.48, 48), "manta_mine.off",
              ["Manta-type ground mine: truncated cone, base diameter 0.98 m, top 0.40 m, height 0.48 m."])
    write_off(torus_flat(0.265, 0.06, 0.10, 48, 16), "tyre.off",
              ["Car tyre lying flat: torus, outer diameter 0.65 m, inner 0.41 m, 0.20 m tall."])
    write_off(cylinder_x(0.5, 12.0, 32), "pipe.off",
              ["Pipeline section, diameter 0.5 m, length 12 m, lying along x, capped ends."])
    write_off(cable(0.08, 20.0, 200, 8), "cable.off",
              ["Seabed cable, diameter 0.08 m, 20 m long along x, gently sinuous (about +-0.45 m)."])
    write_off(box(1.2, 0.8, 0.8), "box.off", ["Crate or container: box 1.2 m x 0.8 m x 0.8 m."])
    write_off(wreck(), "wreck.off",
              ["Small ship wreck: lofted hull 20 m x 6 m, 3 m keel to deck, closed deck,",
               "deckhouse 5 m x 3.2 m x 1 m: about 20 m x 6 m x 4 m overall, bow towards +x."])
    write_off(rock(1, 1.5, 0.7), "rock_1.off", ["Irregular rock about 1.5 m across (perturbed icosphere)."])
    write_off(rock(2, 1.5, 0.55), "rock_2.off", ["Irregular flat rock about 1.5 m across (perturbed icosphere)."])
    write_off(rock(3, 1.6, 0.8), "rock_3.off", ["Irregular rounded rock about 1.6 m across (perturbed icosphere)."])


if __name__ == "__main__":
    main()
