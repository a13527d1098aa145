#!/usr/bin/python3
"""Writes docs/render/part.off: a torus (32 x 16 quads, each as two triangles, closed,
outward faces) beside an L-shaped bracket (an upright and a narrower foot touching it),
the mesh of docs/render.md's drawings."""
import math, os

here = os.path.dirname(os.path.abspath(__file__))
pts, faces = [], []

def torus(nu, nv, R, r, cx, cy, cz):
    base = len(pts)
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            pts.append((cx + (R + r * math.cos(v)) * math.cos(u), cy + (R + r * math.cos(v)) * math.sin(u), cz + r * math.sin(v)))
    for i in range(nu):
        for j in range(nv):
            a, b = base + i * nv + j, base + ((i + 1) % nu) * nv + j
            c, d = base + ((i + 1) % nu) * nv + (j + 1) % nv, base + i * nv + (j + 1) % nv
            faces.append((a, b, c))
            faces.append((a, c, d))

def box(lo, hi):
    base = len(pts)
    for k in range(8):
        pts.append((hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2]))
    for f in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        faces.append(tuple(base + i for i in f))

torus(32, 16, 1.0, 0.35, 0, 0, 0.35)
box((1.6, -1.0, 0), (2.2, 1.0, 1.6))   # the bracket's upright
box((2.2, -0.8, 0), (3.4, 0.8, 0.4))   # and its foot
with open(os.path.join(here, "part.off"), "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)))
    for p in pts:
        f.write("%.17g %.17g %.17g\n" % p)
    for q in faces:
        f.write("%d %s\n" % (len(q), " ".join(map(str, q))))
