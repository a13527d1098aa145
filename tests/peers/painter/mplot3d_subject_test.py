"""peers/painter/mplot3d_subject.py: matplotlib's mplot3d sort answers painter requests along a
direction, farthest polygon first, and refuses what it cannot answer with a typed error.

  python3 mplot3d_subject_test.py PEER
"""
import json
import subprocess
import sys

below_above = {"triangles": [[[0, 0, 0], [2, 0, 0], [0, 2, 0]], [[0, 0, 2], [2, 0, 2], [0, 2, 2]]]}
walls = {"polygons": [[[0, 0, 0], [0, 2, 0], [0, 0, 2]], [["0x1.8p+1", 0, 0], [3, 2, 0], [3, 0, 2]]]}
cases = [
    ({"op": "painter", "scene": below_above, "direction": [0, 0, -1]}, [0, 1]),  # looking down: z = 0 is farther
    ({"op": "painter", "scene": below_above, "direction": [0, 0, 1]}, [1, 0]),
    ({"op": "painter", "scene": walls, "direction": ["0x1p+0", 0, 0]}, [1, 0]),  # looking along +x: x = 3 is farther
    ({"op": "painter", "scene": walls, "direction": [-1, 0, 0]}, [0, 1]),
    ({"op": "painter", "scene": walls, "eye": [1, 0, 0]}, "bad_argument"),
    ({"op": "painter", "scene": walls, "direction": [0, 0, 0]}, "degenerate"),
    ({"op": "bsp_build", "scene": walls}, "unknown_op"),
]
lines = [json.dumps(r) for r, _ in cases] + ["not json"]
out = subprocess.run([sys.argv[1]], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=120, check=True).stdout.splitlines()
assert len(out) == len(lines), out
failures = []
for (request, want), line in zip(cases + [(None, "invalid_json")], out):
    answer = json.loads(line)
    if isinstance(want, list):
        got = [f["source"] for f in answer.get("fragments", [])] if answer.get("ok") else answer
        if got != want:
            failures.append("%s: got %s, want %s" % (json.dumps(request), got, want))
        elif answer["fragments"][0]["polygon"] != request["scene"][next(iter(request["scene"]))][want[0]]:
            failures.append("the polygons are not given back as sent: " + line)
    elif answer.get("ok") is not False or answer["error"]["code"] != want:
        failures.append("%s: got %s, want error %s" % (json.dumps(request), line, want))
version = subprocess.run([sys.argv[1], "--version"], capture_output=True, text=True, check=True).stdout
if not version.startswith("matplotlib 3."):
    failures.append("version: " + version)
if failures:
    sys.exit("\n".join(failures))
print("mplot3d peer: %d answers checked" % len(out))
