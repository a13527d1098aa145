#!/usr/bin/python3
"""matplotlib's mplot3d depth sort as a `painter` subject (docs/peers.md).

mplot3d draws a Poly3DCollection by sorting its polygons on one depth each (the mean of the
projected z of their vertices, zsort="average") and painting the farthest first. This peer
builds that collection in an orthographic Axes3D looking along the request's `direction`
(mplot3d has no camera at an arbitrary eye: an `eye` request is refused), with equal axis
limits and a cubic box so that the view is not stretched, lets mplot3d sort it
(Poly3DCollection.do_3d_projection), and reads the order back from the face colours, which
mplot3d sorts with the polygons: polygon i gets a colour that encodes i.

  sightline fuzz --op painter --subject '/usr/bin/python3 peers/painter/mplot3d_subject.py'
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


class Refusal(Exception):
    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


def number(x, what):
    try:
        v = float.fromhex(x) if isinstance(x, str) else float(x)
    except (TypeError, ValueError):
        raise Refusal("bad_argument", what + ": expected a number")
    if not math.isfinite(v):
        raise Refusal("bad_argument", what + ": not finite")
    return v


def point(p, what):
    if not isinstance(p, list) or len(p) != 3:
        raise Refusal("wrong_arity", what + ": expected three coordinates")
    return [number(c, what) for c in p]


def painter(request, figure):
    if request.get("op") != "painter":
        raise Refusal("unknown_op", "this peer answers painter only")
    for key in request:
        if key not in ("op", "scene", "direction", "eye", "key"):
            raise Refusal("bad_argument", 'unknown key "%s"' % key)
    if request.get("key", "centroid") != "centroid":
        raise Refusal("bad_argument", "key: mplot3d sorts on the centroid's depth only")
    if "direction" not in request:
        raise Refusal("bad_argument", "direction: required (mplot3d has no camera at an arbitrary eye)")
    dx, dy, dz = point(request["direction"], "direction")
    norm = math.sqrt(dx * dx + dy * dy + dz * dz)
    if norm == 0:
        raise Refusal("degenerate", "direction: zero")
    scene = request.get("scene")
    if not isinstance(scene, dict) or any(k not in ("polygons", "triangles") for k in scene):
        raise Refusal("bad_argument", "scene: expected {\"polygons\": [...]} or {\"triangles\": [...]}")
    raw = [p for k in sorted(scene) for p in scene[k]]
    polygons = []
    for p in raw:
        if not isinstance(p, list) or len(p) < 3:
            raise Refusal("wrong_arity", "scene: a polygon needs at least three points")
        polygons.append([point(q, "scene") for q in p])
    if not polygons:
        return {"ok": True, "fragments": []}
    coords = [c for p in polygons for q in p for c in q]
    lo, hi = min(coords), max(coords)
    if lo == hi:
        lo, hi = lo - 1, hi + 1
    figure.clf()
    ax = figure.add_subplot(projection="3d")
    ax.set_proj_type("ortho")
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlim(lo, hi), ax.set_ylim(lo, hi), ax.set_zlim(lo, hi)
    # The eye of (elev, azim) is along (cos e cos a, cos e sin a, sin e): opposite the direction.
    ax.view_init(elev=math.degrees(math.asin(max(-1.0, min(1.0, -dz / norm)))), azim=math.degrees(math.atan2(-dy, -dx)))
    colours = [((i % 256) / 255, (i // 256 % 256) / 255, (i // 65536 % 256) / 255, 1.0) for i in range(len(polygons))]
    collection = Poly3DCollection(polygons, facecolors=colours, zsort="average")
    ax.add_collection3d(collection)
    ax.M = ax.get_proj()
    collection.do_3d_projection()
    order = [round(c[0] * 255) + 256 * round(c[1] * 255) + 65536 * round(c[2] * 255) for c in collection._facecolors2d]
    return {"ok": True, "fragments": [{"polygon": raw[i], "source": i} for i in order]}


def main():
    if sys.argv[1:] == ["--version"]:
        print("matplotlib " + matplotlib.__version__ + " (mplot3d)")
        return
    figure = plt.figure()
    for line in sys.stdin:
        try:
            try:
                request = json.loads(line)
            except ValueError:
                raise Refusal("invalid_json", "the line is not JSON")
            if not isinstance(request, dict):
                raise Refusal("invalid_json", "the line is not a JSON object")
            answer = painter(request, figure)
        except Refusal as e:
            answer = {"ok": False, "error": {"code": e.code, "message": str(e)}}
        print(json.dumps(answer), flush=True)


if __name__ == "__main__":
    main()
