#!/usr/bin/env python3
"""Seams of librsvg on two adjacent one-colour triangles (docs/coverage.md).

Writes each pair of triangles and the polygon they tile as SVGs (black on white, no
strokes), rasterizes them with rsvg-convert, and counts the pixels where the pair comes out
lighter than the union polygon: the background leaking through the shared edge. Reads the
PNGs with zlib only (8-bit, non-interlaced, as rsvg-convert writes them).

    python3 docs/coverage/seams.py [OUTDIR]
"""
import os
import struct
import subprocess
import sys
import zlib

CASES = {
    "diagonal": ([(0, 0), (200, 0), (200, 200)], [(0, 0), (200, 200), (0, 200)], [(0, 0), (200, 0), (200, 200), (0, 200)]),
    "sheared": ([(0, 0), (200, 0), (130, 200)], [(0, 0), (130, 200), (0, 200)], [(0, 0), (200, 0), (130, 200), (0, 200)]),
}


def svg(polygons):
    body = "".join('<polygon points="%s" fill="#000000"/>\n' % " ".join("%g,%g" % p for p in poly) for poly in polygons)
    return ('<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200" viewBox="0 0 200 200">\n'
            '<rect width="200" height="200" fill="#ffffff"/>\n' + body + "</svg>\n")


def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    i, idat = 8, b""
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        kind, chunk = data[i + 4:i + 8], data[i + 8:i + 8 + n]
        i += 12 + n
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and interlace == 0, path
        elif kind == b"IDAT":
            idat += chunk
    raw = zlib.decompress(idat)
    bpp = {6: 4, 2: 3, 0: 1, 4: 2}[colour]
    stride, rows, prev, p = w * bpp, [], bytearray(w * bpp), 0
    for _ in range(h):
        f = raw[p]
        line = bytearray(raw[p + 1:p + 1 + stride])
        p += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "seams-out"
    os.makedirs(out, exist_ok=True)
    version = subprocess.run(["rsvg-convert", "--version"], capture_output=True, text=True).stdout.strip()
    print(version + "\n\n| case | seam pixels | most extra grey (of 255) |\n|---|---:|---:|")
    for name, (t1, t2, union) in CASES.items():
        pngs = []
        for tag, polys in (("pair", [t1, t2]), ("union", [union])):
            s, p = os.path.join(out, name + "_" + tag + ".svg"), os.path.join(out, name + "_" + tag + ".png")
            open(s, "w").write(svg(polys))
            subprocess.run(["rsvg-convert", s, "-o", p], check=True)
            pngs.append(read_png(p))
        (w, h, bpp, pair), (_, _, _, alone) = pngs
        seams, worst = 0, 0
        for y in range(h):
            for x in range(w):
                d = pair[y][x * bpp] - alone[y][x * bpp]
                if d > 1:
                    seams, worst = seams + 1, max(worst, d)
        print("| %s | %d | %d |" % (name, seams, worst))


if __name__ == "__main__":
    main()
