#!/bin/sh
# Draws docs/render.md's pictures of docs/render/part.off (made by make_part.py): the
# visible-only picture (cairo), the same regions with exact coverage (--aa exact) and the
# hidden-line drawing by sightline render, and matplotlib's picture.
# Usage: docs/render/pictures.sh build/release/cli/sightline
set -e
cli=${1:-build/release/cli/sightline}
here=$(dirname "$0")
view="--eye 3.2,-5.5,4.2 --target 1.1,0,0.4 --up 0,0,1 --size 480x360"
/usr/bin/python3 "$here/make_part.py"
"$cli" render "$here/part.off" -o "$here/part_visible_only.png" --visible-only $view
"$cli" render "$here/part.off" -o "$here/part_aa_exact.png" --aa exact $view
"$cli" render "$here/part.off" -o "$here/part_lines.png" --lines visible+hidden $view
/usr/bin/python3 "$here/mplot3d.py"
