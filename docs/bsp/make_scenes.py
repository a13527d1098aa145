#!/usr/bin/python3
"""Writes the scenes of docs/bsp.md as OFF files: three cyclically overlapping sticks,
three interpenetrating triangles, and a torus knotted through a box (a mesh)."""
import math, os
here = os.path.dirname(os.path.abspath(__file__))

def write_off(name, points, faces):
    with open(os.path.join(here, name), "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(points), len(faces)))
        for p in points: f.write("%r %r %r\n" % tuple(float(c) for c in p))
        for face in faces: f.write("%d %s\n" % (len(face), " ".join(map(str, face))))

# Three sticks along the sides of a triangle, each rising along its length: stick i lies
# over stick i+1 where they cross (integer coordinates: exact parallelograms).
tri = [(-40, -30), (44, -26), (0, 44)]
pts, faces = [], []
for i in range(3):
    (ax, ay), (bx, by) = tri[i], tri[(i + 1) % 3]
    dx, dy = bx - ax, by - ay
    sx, sy, ex, ey = 4 * ax - dx, 4 * ay - dy, 4 * bx + dx, 4 * by + dy
    L = math.hypot(dx, dy)
    wx, wy = round(-dy * 14 / L), round(dx * 14 / L)
    zs, ze = -40, 40
    base = len(pts)
    pts += [(sx + wx, sy + wy, zs), (sx - wx, sy - wy, zs), (ex - wx, ey - wy, ze), (ex + wx, ey + wy, ze)]
    faces.append([base, base + 1, base + 2, base + 3])
write_off("cyclic.off", pts, faces)

# Three triangles through a common centre, each piercing the other two.
write_off("interpenetrating.off",
          [(-60, -40, -30), (60, -40, 30), (0, 60, 0),
           (-60, 30, 30), (60, 30, -30), (0, -60, 10),
           (-10, -50, 60), (10, -50, -60), (0, 60, 40)],
          [[0, 1, 2], [3, 4, 5], [6, 7, 8]])

# A torus (24 x 12 quads, split into triangles) through a thin box: many interpenetrations.
R, r, n, m = 1.0, 0.35, 24, 12
pts, faces = [], []
for i in range(n):
    for j in range(m):
        u, v = 2 * math.pi * i / n, 2 * math.pi * j / m
        pts.append((round((R + r * math.cos(v)) * math.cos(u), 6), round((R + r * math.cos(v)) * math.sin(u), 6), round(r * math.sin(v), 6)))
for i in range(n):
    for j in range(m):
        a, b = i * m + j, ((i + 1) % n) * m + j
        c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
        faces += [[a, b, c], [a, c, d]]
base = len(pts)
bx, by, bz = 1.6, 0.12, 0.6
pts += [(x, y, z) for x in (-bx, bx) for y in (-by, by) for z in (-bz, bz)]
idx = lambda x, y, z: base + x * 4 + y * 2 + z
faces += [[idx(0,0,0), idx(0,1,0), idx(1,1,0), idx(1,0,0)], [idx(0,0,1), idx(1,0,1), idx(1,1,1), idx(0,1,1)],
          [idx(0,0,0), idx(1,0,0), idx(1,0,1), idx(0,0,1)], [idx(0,1,0), idx(0,1,1), idx(1,1,1), idx(1,1,0)],
          [idx(0,0,0), idx(0,0,1), idx(0,1,1), idx(0,1,0)], [idx(1,0,0), idx(1,1,0), idx(1,1,1), idx(1,0,1)]]
write_off("torus_box.off", pts, faces)
