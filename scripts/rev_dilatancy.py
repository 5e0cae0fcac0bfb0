#!/usr/bin/python3
"""How far REVs dilate in shear, against the DEM's own neighbourhoods: eps_v against the shear.

Usage: rev_dilatancy.py [-o PNG] [--dem LOCAL_CSV[=LABEL] ...] SHEAR_CSV ...

SHEAR_CSV is a rev_shear_study table (one row per size, constraint, point and increment held:
simple shear at constant normal stress p); LOCAL_CSV a dem_local_strain table (eps_v and shear
of every grain's neighbourhood between the consolidated state and a snapshot). Draws, per REV
size and constraint, the mean eps_v over the points still held and the points' ends (where
they lose -p or their equilibrium), and the DEM neighbourhoods' mean eps_v in bins of the
shear. Prints the table of both at shears 0.05, 0.1, 0.15, 0.2, 0.3 and 0.5, and per REV size
the median shear and eps_v at which its points are lost.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SHEARS = (0.05, 0.1, 0.15, 0.2, 0.3, 0.5)


def read(path):
    d = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return np.atleast_1d(d)


def rev_curves(table):
    """{(size, constraint): (gammas, mean eps_v, [(gamma_end, eps_v_end)], points, G)}."""
    out = {}
    for key in sorted({(int(r["size"]), str(r["constraint"])) for r in table}):
        rows = table[(table["size"] == key[0]) & (table["constraint"] == key[1])]
        gammas = np.unique(rows["gamma"])
        mean = np.array([rows["eps_v"][np.isclose(rows["gamma"], g)].mean() for g in gammas])
        ends = []
        for p in np.unique(rows["point"]):
            mine = rows[rows["point"] == p]
            last = np.argmax(mine["increment"])
            ends.append((mine["gamma"][last], mine["eps_v"][last]))
        out[key] = (gammas, mean, ends, len(ends), rows["final"].max())
    return out


def dem_bins(table, width=0.05):
    """Centres of the shear bins, the mean eps_v and the count in each."""
    edges = np.arange(0.0, table["shear"].max() + width, width)
    centres, means, counts = [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (table["shear"] >= a) & (table["shear"] < b)
        if inside.sum() >= 5:
            centres.append(0.5 * (a + b))
            means.append(table["eps_v"][inside].mean())
            counts.append(int(inside.sum()))
    return np.array(centres), np.array(means), np.array(counts)


def at(x, y, value):
    if len(x) == 0 or value < x.min() - 1e-12 or value > x.max() + 1e-12:
        return float("nan")
    return float(np.interp(value, x, y))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shear", nargs="+", help="rev_shear_study tables")
    ap.add_argument("--dem", action="append", default=[], help="dem_local_strain table[=LABEL]")
    ap.add_argument("-o", "--output", default="rev_dilatancy.png")
    args = ap.parse_args(argv)

    curves = {}
    for path in args.shear:
        if not os.path.isfile(path):
            sys.exit(f"rev_dilatancy.py: no table {path}")
        curves.update(rev_curves(read(path)))
    dems = []
    for spec in args.dem:
        path, _, label = spec.partition("=")
        if not os.path.isfile(path):
            sys.exit(f"rev_dilatancy.py: no table {path}")
        dems.append((label or os.path.basename(path), dem_bins(read(path))))

    header = "eps_v [%] at shear " + " ".join(f"{g:>6}" for g in SHEARS)
    print(header)
    for (size, kind), (g, ev, ends, n, _) in curves.items():
        cells = " ".join(f"{100 * at(g, ev, s):6.2f}" for s in SHEARS)
        print(f"{kind} REV_{size:<13d} {cells}")
    for label, (c, ev, _) in dems:
        cells = " ".join(f"{100 * at(c, ev, s):6.2f}" for s in SHEARS)
        print(f"DEM {label:<14.14s} {cells}")
    print("points lost: median shear and eps_v there (of the points)")
    for (size, kind), (g, ev, ends, n, final) in curves.items():
        lost = [e for e in ends if e[0] < final - 1e-12]
        if lost:
            gl, el = np.median([e[0] for e in lost]), np.median([e[1] for e in lost])
            print(f"{kind} REV_{size}: {len(lost)} of {n} lost, median at shear {gl:.2f}, "
                  f"eps_v {100 * el:.1f} %")
        else:
            print(f"{kind} REV_{size}: none of {n} lost to shear {final:.2f}")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (size, kind), (g, ev, ends, n, _) in curves.items():
        line = ax.plot(g, 100 * ev, label=f"{kind} REV_{size} ({n} points), mean")[0]
        ends = np.array(ends)
        ax.plot(ends[:, 0], 100 * ends[:, 1], "x", color=line.get_color(), ms=5)
    for label, (c, ev, _) in dems:
        ax.plot(c, 100 * ev, "o--", ms=3, label=f"DEM neighbourhoods, {label}")
    ax.set_xlabel("shear γ")
    ax.set_ylabel("ε_v [%]")
    ax.set_title("Simple shear at constant p (REVs) and the DEM's neighbourhoods\n"
                 "×: where a point loses −p or its equilibrium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=130)
    print(f"Written: {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
