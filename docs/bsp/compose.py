#!/usr/bin/python3
"""Puts docs/bsp/<scene>_{painter,newell,bsp,matplotlib}.png side by side in docs/bsp/side_by_side.png."""
import os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.image as mpimg

here = os.path.dirname(os.path.abspath(__file__))
methods = ["painter", "newell", "bsp", "matplotlib"]
fig, axes = plt.subplots(2, 4, figsize=(9.6, 5.2), dpi=100)
for r, scene in enumerate(["cyclic", "interpenetrating"]):
    for c, m in enumerate(methods):
        ax = axes[r][c]
        ax.imshow(mpimg.imread(os.path.join(here, "%s_%s.png" % (scene, m))))
        ax.set_xticks([]); ax.set_yticks([])
        if r == 0: ax.set_title({"painter": "sightline painter (centroid)", "newell": "sightline newell",
                                  "bsp": "sightline bsp", "matplotlib": "matplotlib mplot3d"}[m], fontsize=9)
        if c == 0: ax.set_ylabel(scene, fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "side_by_side.png"))
