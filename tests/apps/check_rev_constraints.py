#!/usr/bin/python3
"""Checks a rev_constraint_study table (the homogeneous biaxial path, <T>11 = -p held) for its
physics.

Usage: check_rev_constraints.py TABLE

- Compression stiffens every constraint's mean response: T22 falls (compression negative) at
  every increment.
- The held confinement lets the REVs widen: eps11 grows from the first increment to the last.
- The affine constraint D is the stiff bound: its first increment lowers T22 at least as much
  as that of P and of T (the same REVs).
"""

import csv
import sys
from collections import defaultdict


def main(path):
    rows = list(csv.DictReader(open(path)))
    curves = defaultdict(list)
    for r in rows:
        curves[(r["size"], r["constraint"])].append(r)
    failures = []
    first_drop = {}
    for key, c in curves.items():
        c.sort(key=lambda r: int(r["increment"]))
        t22 = [float(r["T22"]) for r in c]
        if len(t22) < 3:
            failures.append(f"{key}: only {len(t22)} increments")
            continue
        if any(b >= a for a, b in zip(t22, t22[1:])):
            failures.append(f"{key}: T22 does not fall at every increment: {t22}")
        if float(c[-1]["eps11"]) <= float(c[1]["eps11"]):
            failures.append(f"{key}: eps11 does not grow ({c[1]['eps11']} -> {c[-1]['eps11']})")
        first_drop[key] = t22[0] - t22[1]
    for (size, kind), drop in first_drop.items():
        if kind != "D" and (size, "D") in first_drop and drop > first_drop[(size, "D")]:
            failures.append(f"REV_{size}: {kind} stiffer than D in the first increment "
                            f"({drop:.0f} against {first_drop[(size, 'D')]:.0f} Pa)")
    if not any(k[1] == "D" for k in first_drop) or len(first_drop) < 2:
        failures.append("the table needs D and another constraint")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(curves)} curves: first-increment drops of T22 " +
          ", ".join(f"{k[1]} REV_{k[0]} {v / 1e3:.1f} kPa" for k, v in first_drop.items()))
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
