#!/usr/bin/env python3
"""Checks two fe2_biaxial response.csv files: the first row is the confined state (T11 and T22
within 5 % of -p) with no point whose tangent admits a band (rev_not_elliptic and not_elliptic
0: the confined REVs are elastic, docs/method.md 4.5), later rows are compressed (T22 below the
first row's, eps22 < 0), and the two runs (1 and 2 MPI ranks) agree to a relative 1e-8 in every
strain and stress column and exactly in the counts of points that admit a band.
Usage: check_response.py ONE.csv TWO.csv PRESSURE"""
import csv
import sys


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    a, b, p = rows(sys.argv[1]), rows(sys.argv[2]), float(sys.argv[3])
    ok = True
    if len(a) < 2 or len(a) != len(b):
        print(f"FAIL: {len(a)} and {len(b)} rows")
        return 1
    for key in ("T11", "T22"):
        v = float(a[0][key])
        if abs(v + p) > 0.05 * p:
            print(f"FAIL: first row {key} = {v} Pa, not within 5 % of -p = {-p}")
            ok = False
    for key in ("rev_not_elliptic", "not_elliptic"):
        if int(a[0][key]) != 0:
            print(f"FAIL: first row {key} = {a[0][key]}: a confined REV admits a band")
            ok = False
    for r in a[1:]:
        if not (float(r["eps22"]) < 0 and float(r["T22"]) < float(a[0]["T22"])):
            print(f"FAIL: step {r['step']} is not compressed: {r}")
            ok = False
    for ra, rb in zip(a, b):
        for key in ("eps11", "eps22", "eps_v", "T11", "T22"):
            x, y = float(ra[key]), float(rb[key])
            if abs(x - y) > 1e-8 * max(abs(x), abs(y), 1e-12 if key.startswith("eps") else p):
                print(f"FAIL: step {ra['step']} {key}: {x} (1 rank) vs {y} (2 ranks)")
                ok = False
        for key in ("rev_not_elliptic", "not_elliptic"):
            if ra[key] != rb[key]:
                print(f"FAIL: step {ra['step']} {key}: {ra[key]} (1 rank) vs {rb[key]} (2 ranks)")
                ok = False
    print("first row T11 %.1f kPa, T22 %.1f kPa; %d rows agree on 1 and 2 ranks" %
          (float(a[0]["T11"]) / 1e3, float(a[0]["T22"]) / 1e3, len(a)) if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
