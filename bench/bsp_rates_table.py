#!/usr/bin/python3
"""Markdown table of fuzz summary.json files: per op and kernel, per family, the share of
cases with each tag. Usage: bsp_rates_table.py DIR... (sightline fuzz --out directories)."""
import json, sys
print("| op | kernel | family | cases | " + " | ".join(["tag rates"]) + " |")
print("|---|---|---|---|---|")
for d in sys.argv[1:]:
    s = json.load(open(d + "/summary.json"))
    op = s.get("op", d)
    for c in s["counts"]:
        tags = ", ".join("%s %.0f%%" % (t, 100.0 * n / c["cases"]) for t, n in zip(s["tags"], c["tags"]) if n) or "none"
        print("| %s | %s | %s | %d | %s |" % (op, c["kernel"], c["family"], c["cases"], tags))
