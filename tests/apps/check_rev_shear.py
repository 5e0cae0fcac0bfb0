#!/usr/bin/python3
"""Checks a rev_shear_study table (shear at constant normal stress, static or as a DEM).

Usage: check_rev_shear.py TABLE TOLERANCE

- Every row holds <T>11 = <T>22 = -p to TOLERANCE, or to five times it where the row is marked
  loose (an REV that jumps between states), and most rows are not loose: the stress control
  works.
- The first increment raises the shear stress of every point held there: a positive shear
  strain meets a positive shear stiffness (the sign convention of gamma12, gamma21 and T12, T21).
- Every point held to at least three increments has dilated from its first sheared increment
  to its last: the consolidated specimen is dense, and a dense packing dilates in shear.
"""

import csv
import sys
from collections import defaultdict


def main(path, tolerance):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit(f"{path}: no rows")
    failures = []
    loose = 0
    for r in rows:
        bound = tolerance * (5 if r["loose"] == "1" else 1)
        loose += r["loose"] == "1"
        for c in ("T11_over_p", "T22_over_p"):
            if abs(float(r[c]) + 1) > bound:
                failures.append(f"point {r['point']} increment {r['increment']}: {c} = {r[c]}")
    if loose > len(rows) // 4:
        failures.append(f"{loose} of {len(rows)} rows held loosely only")
    paths = defaultdict(list)
    for r in rows:
        paths[(r["size"], r["constraint"], r["point"])].append(r)
    stiff = dilated = 0
    for key, p in paths.items():
        p.sort(key=lambda r: int(r["increment"]))
        if len(p) >= 2:
            if float(p[1]["tau_over_p"]) <= float(p[0]["tau_over_p"]):
                failures.append(f"{key}: tau / p fell in the first increment "
                                f"({p[0]['tau_over_p']} -> {p[1]['tau_over_p']})")
            stiff += 1
        if len(p) >= 4:
            if float(p[-1]["eps_v"]) <= float(p[1]["eps_v"]):
                failures.append(f"{key}: no dilation ({p[1]['eps_v']} -> {p[-1]['eps_v']})")
            dilated += 1
    if stiff == 0 or dilated == 0:
        failures.append(f"too few points held to check ({stiff} past one increment, "
                        f"{dilated} past three)")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(rows)} rows, {len(paths)} points: {stiff} with the shear stiffness checked, "
          f"{dilated} with the dilation")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], float(sys.argv[2])))
