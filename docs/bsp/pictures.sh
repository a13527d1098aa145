#!/bin/sh
# Draws docs/bsp/*.svg|png: the cyclic sticks and the interpenetrating triangles by painter,
# newell and bsp (sightline render), and by matplotlib's mplot3d (mplot3d.py), side by side.
# Usage: docs/bsp/pictures.sh build/release/cli/sightline
set -e
cli=${1:-build/release/cli/sightline}
here=$(dirname "$0")
for method in painter newell bsp; do
  "$cli" render "$here/cyclic.off" -o "$here/cyclic_$method.svg" --method "$method" --eye 10,-15,1100 --fov 34 \
    --size 300x300 --color-by id --kernel exact
  "$cli" render "$here/interpenetrating.off" -o "$here/interpenetrating_$method.svg" --method "$method" --eye 70,-110,420 \
    --up 0,0,1 --fov 32 --size 300x300 --color-by id --kernel exact
done
/usr/bin/python3 "$here/mplot3d.py"
for f in "$here"/*_painter.svg "$here"/*_newell.svg "$here"/*_bsp.svg; do rsvg-convert "$f" -o "${f%.svg}.png"; done
/usr/bin/python3 "$here/compose.py"
