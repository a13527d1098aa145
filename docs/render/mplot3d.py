#!/usr/bin/python3
"""docs/render/part.off drawn by matplotlib's mplot3d (Poly3DCollection: one depth per
polygon, painted back to front; shaded), from the direction of pictures.sh's eye. Writes
docs/render/part_matplotlib.png."""
import math, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

here = os.path.dirname(os.path.abspath(__file__))
words = open(os.path.join(here, "part.off")).read().split()
nv, nf = int(words[1]), int(words[2])
pts = [tuple(float(w) for w in words[4 + 3 * i: 7 + 3 * i]) for i in range(nv)]
pos, faces = 4 + 3 * nv, []
for _ in range(nf):
    n = int(words[pos]); faces.append([pts[int(w)] for w in words[pos + 1: pos + 1 + n]]); pos += 1 + n

eye, target = (3.2, -5.5, 4.2), (1.1, 0, 0.4)  # pictures.sh's camera
d = [e - t for e, t in zip(eye, target)]
fig = plt.figure(figsize=(4.8, 3.6), dpi=100)
ax = fig.add_subplot(projection="3d")
def shade(f):  # render's flat shading: Lambert towards the eye direction, two-sided
    a, b, c = f[0], f[1], f[2]
    u, v = [b[i] - a[i] for i in range(3)], [c[i] - a[i] for i in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    ln, ld = math.sqrt(sum(x * x for x in n)) or 1, math.sqrt(sum(x * x for x in d))
    s = 0.25 + 0.75 * abs(sum(n[i] * d[i] for i in range(3))) / (ln * ld)
    return (0.55 * s + 0.05, 0.68 * s + 0.05, 0.85 * s + 0.05)
ax.add_collection3d(Poly3DCollection(faces, facecolors=[shade(f) for f in faces], edgecolors="none"))
xs, ys, zs = zip(*pts)
ax.set_xlim(min(xs), max(xs)); ax.set_ylim(min(ys), max(ys)); ax.set_zlim(min(zs), max(zs))
ax.set_box_aspect((max(xs) - min(xs), max(ys) - min(ys), max(zs) - min(zs)))
ax.view_init(elev=math.degrees(math.atan2(d[2], math.hypot(d[0], d[1]))), azim=math.degrees(math.atan2(d[1], d[0])))
ax.set_axis_off()
fig.subplots_adjust(0, 0, 1, 1)
fig.savefig(os.path.join(here, "part_matplotlib.png"))
