#!/usr/bin/python3
"""The seam comparison of docs/coverage.md: one flat-shaded mesh drawn four ways.

The mesh is a cube whose six sides are each triangulated by a jittered 6 x 6 grid (72
triangles a side, 432 in all), so every visible side is one colour cut by many shared
edges. It is drawn
  - by `sightline render --aa exact` (per-region exact area, no OVER),
  - by librsvg (`rsvg-convert`) from `sightline render --visible-only`'s SVG (each face's
    exactly visible region, no strokes),
  - by cairo directly (`sightline render --visible-only -o x.png`, the same regions),
  - by matplotlib (Agg), the same region polygons as a PolyCollection with no edges,
and a seam pixel is a pixel whose square lies inside one side's silhouette (by 0.01 pixel)
but whose colour is not that side's colour. Prints the table and writes the pictures and
a magnified crop of each.

    /usr/bin/python3 docs/coverage/seam_pictures.py SIGHTLINE [OUTDIR]   (default OUTDIR: docs/coverage)

Needs rsvg-convert (librsvg2-bin), numpy, Pillow and matplotlib (Debian python3-matplotlib).
"""
import os
import random
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from PIL import Image  # noqa: E402

SIZE = 400
N = 6  # grid cells per side


def cube_mesh(path, seed=18):
    """Six sides of [0, 1]^3, each an N x N grid with jittered interior vertices, outward."""
    rng = random.Random(seed)
    points, faces = [], []
    # (origin, u, v) with u x v pointing outwards
    sides = [((0, 0, 0), (0, 1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
             ((0, 0, 0), (1, 0, 0), (0, 0, 1)), ((0, 1, 0), (0, 0, 1), (1, 0, 0)),
             ((0, 0, 0), (0, 0, 1), (0, 1, 0)), ((1, 0, 0), (0, 1, 0), (0, 0, 1))]
    for o, u, v in sides:
        base = len(points)
        for j in range(N + 1):
            for i in range(N + 1):
                a, b = i / N, j / N
                if 0 < i < N and 0 < j < N:
                    a += rng.uniform(-0.3, 0.3) / N
                    b += rng.uniform(-0.3, 0.3) / N
                points.append(tuple(o[k] + a * u[k] + b * v[k] for k in range(3)))
        at = lambda i, j: base + j * (N + 1) + i  # noqa: E731
        for j in range(N):
            for i in range(N):
                p, q, r, s = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
                faces += [(p, q, r), (p, r, s)] if (i + j) % 2 else [(p, q, s), (q, r, s)]
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(points), len(faces)))
        for p in points:
            f.write("%.17g %.17g %.17g\n" % p)
        for t in faces:
            f.write("3 %d %d %d\n" % t)
    return 2 * N * N  # triangles per side


def svg_regions(path):
    """(face id, [(x, y), ...], '#rrggbb') of every <polygon> render wrote."""
    out = []
    for m in re.finditer(r'<polygon points="([^"]*)" fill="(#[0-9a-f]{6})"[^>]*data-face="(\d+)"', open(path).read()):
        pts = [tuple(float(c) for c in p.split(",")) for p in m.group(1).split()]
        out.append((int(m.group(3)), pts, m.group(2)))
    return out


def hull(points):
    pts = sorted(set(points))
    def half(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (p[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(p)
        return h
    lower, upper = half(pts), half(reversed(pts))
    return lower[:-1] + upper[:-1]  # counter-clockwise in (x, y)


def inside_pixels(poly, margin=0.01):
    """Boolean SIZE x SIZE mask of the pixels whose square lies inside the convex polygon."""
    ys, xs = np.mgrid[0:SIZE, 0:SIZE]
    ok = np.ones((SIZE, SIZE), bool)
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        ex, ey = bx - ax, by - ay
        length = (ex * ex + ey * ey) ** 0.5
        for dx in (0, 1):
            for dy in (0, 1):
                ok &= (ex * (ys + dy - ay) - ey * (xs + dx - ax)) / length >= margin
    return ok


def matplotlib_picture(regions, path):
    fig = plt.figure(figsize=(SIZE / 100, SIZE / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_xlim(0, SIZE)
    ax.set_ylim(SIZE, 0)
    ax.axis("off")
    ax.add_collection(PolyCollection([pts for _, pts, _ in regions], facecolors=[c for _, _, c in regions], edgecolors="none",
                                     linewidths=0, antialiased=True))
    fig.savefig(path, dpi=100, facecolor="white")
    plt.close(fig)


def main():
    sightline = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out, exist_ok=True)
    mesh = os.path.join(out, "jittered_cube.off")
    per_side = cube_mesh(mesh)
    size = "--ortho --size %dx%d" % (SIZE, SIZE)  # orthographic: one Lambert shade per side
    run = lambda *args: subprocess.run([sightline, "render", mesh] + list(args) + size.split(), check=True,  # noqa: E731
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    svg = os.path.join(out, "cube_regions.svg")
    run("-o", svg, "--visible-only")
    pictures = {
        "sightline render --aa exact": "cube_aa_exact.png",
        "librsvg (rsvg-convert of the --visible-only SVG)": "cube_rsvg.png",
        "cairo (render --visible-only -o x.png)": "cube_cairo.png",
        "matplotlib %s (Agg, PolyCollection, no edges)" % matplotlib.__version__: "cube_matplotlib.png",
    }
    run("-o", os.path.join(out, "cube_aa_exact.png"), "--aa", "exact")
    subprocess.run(["rsvg-convert", svg, "-o", os.path.join(out, "cube_rsvg.png")], check=True)
    run("-o", os.path.join(out, "cube_cairo.png"), "--visible-only")
    regions = svg_regions(svg)
    matplotlib_picture(regions, os.path.join(out, "cube_matplotlib.png"))
    # Each visible side: the hull of its regions' points, and its colour.
    sides = {}
    for face, pts, colour in regions:
        sides.setdefault(face // per_side, (colour, []))[1].extend(pts)
    masks = [(inside_pixels(hull(pts)), tuple(int(c[i:i + 2], 16) for i in (1, 3, 5))) for c, pts in sides.values()]
    inside = sum(int(m.sum()) for m, _ in masks)
    version = subprocess.run(["rsvg-convert", "--version"], capture_output=True, text=True).stdout.strip()
    print("%d triangles, %d visible sides, %d pixels inside a side's silhouette (%dx%d); %s" % (6 * per_side, len(sides), inside, SIZE, SIZE, version))
    print("| renderer | seam pixels | most levels off (of 255) |")
    print("|---|---:|---:|")
    crops = []
    for name, file in pictures.items():
        img = np.asarray(Image.open(os.path.join(out, file)).convert("RGB")).astype(int)
        seams, worst = 0, 0
        for mask, colour in masks:
            diff = np.abs(img - np.array(colour)).max(axis=2)
            seams += int(((diff > 0) & mask).sum())
            worst = max(worst, int(diff[mask].max()))
        print("| %s | %d | %d |" % (name, seams, worst))
        crops.append((name.split(" (")[0], img))
    # A magnified crop of each picture, side by side.
    ys, xs = np.nonzero(masks[0][0])
    cy, cx = int(ys.mean()), int(xs.mean())
    fig, axes = plt.subplots(1, len(crops), figsize=(4 * len(crops), 4.4), dpi=100)
    for ax, (name, img) in zip(axes, crops):
        ax.imshow(img[cy - 40:cy + 40, cx - 40:cx + 40].astype(np.uint8), interpolation="nearest")
        ax.set_title(name, fontsize=11)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cube_seams_crop.png"))
    plt.close(fig)


if __name__ == "__main__":
    main()
