#!/usr/bin/env python3
"""A sightline subject: answers orient2d eval requests with Python's naive float determinant.

    sightline fuzz --op orient2d --subject 'python3 examples/subjects/orient2d_subject.py'
"""
import json
import sys


def number(x):  # eval numbers: JSON numbers or hex-float strings such as "0x1.8p-1"
    return float.fromhex(x) if isinstance(x, str) else float(x)


for line in sys.stdin:
    (px, py), (qx, qy), (rx, ry) = [[number(c) for c in p] for p in json.loads(line)["points"]]
    det = (qx - px) * (ry - py) - (qy - py) * (rx - px)
    print(json.dumps({"ok": True, "sign": (det > 0) - (det < 0)}), flush=True)
