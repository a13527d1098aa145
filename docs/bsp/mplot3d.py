#!/usr/bin/python3
"""The same scenes drawn by matplotlib's mplot3d (Poly3DCollection sorts polygons by a
single depth per polygon), seen from the same eye direction as sightline's pictures, with
the same colour per face. Writes docs/bsp/<scene>_matplotlib.png."""
import math, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

here = os.path.dirname(os.path.abspath(__file__))

def read_off(path):
    with open(path) as f:
        words = f.read().split()
    nv, nf = int(words[1]), int(words[2])
    pos = 4
    pts = [tuple(float(w) for w in words[pos + 3 * i: pos + 3 * i + 3]) for i in range(nv)]
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(words[pos]); faces.append([pts[int(w)] for w in words[pos + 1: pos + 1 + n]]); pos += 1 + n
    return faces

def id_color(i):  # cli/render.cpp's id_color
    v = ((i + 1) * 2654435761) % 511 + 1
    return (((v >> 6) & 7) / 7, ((v >> 3) & 7) / 7, (v & 7) / 7)

for scene in ("cyclic", "interpenetrating"):
    faces = read_off(os.path.join(here, scene + ".off"))
    fig = plt.figure(figsize=(3, 3), dpi=100)
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(faces, facecolors=[id_color(i) for i in range(len(faces))], edgecolors="none"))
    xs, ys, zs = zip(*[p for f in faces for p in f])
    ax.set_xlim(min(xs), max(xs)); ax.set_ylim(min(ys), max(ys)); ax.set_zlim(min(zs), max(zs))
    # The eyes of pictures.sh, as elevation and azimuth.
    eye = (10, -15, 1100) if scene == "cyclic" else (70, -110, 420)
    ax.view_init(elev=math.degrees(math.atan2(eye[2], math.hypot(eye[0], eye[1]))), azim=-90 if scene == "cyclic" else math.degrees(math.atan2(eye[1], eye[0])))
    ax.set_box_aspect((max(xs) - min(xs), max(ys) - min(ys), max(zs) - min(zs)))
    ax.set_axis_off()
    fig.subplots_adjust(0, 0, 1, 1)
    fig.savefig(os.path.join(here, scene + "_matplotlib.png"))
