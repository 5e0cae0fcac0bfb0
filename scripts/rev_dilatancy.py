#!/usr/bin/python3
"""How far REVs dilate in shear, against the DEM's own neighbourhoods: eps_v against the shear.

Usage: rev_dilatancy.py [-o PNG] [--dem LOCAL_CSV[=LABEL] ...] SHEAR_CSV[=LABEL] ...

SHEAR_CSV is a rev_shear_study table (one row per size, constraint, point and increment held:
REVs sheared by gamma12 = gamma21 = gamma / 2, periodic cells by gamma12 = gamma, at constant
normal stress p); LOCAL_CSV a dem_local_strain
table (eps_v and shear of every grain's neighbourhood between the consolidated state and a
snapshot); a LABEL names the table's curves (e.g. "static", "flow"). Draws, per table, REV size
and constraint, the mean eps_v over the points still held and
the points' ends (where they are lost), and the DEM neighbourhoods' mean eps_v in bins of the
shear. Prints the table of both at shears 0.05, 0.1, 0.15, 0.2, 0.3, 0.5 and 1: for the REVs the
mean over the points held at that shear (their count in brackets), for the DEM the mean over
the neighbourhoods within 0.025 of it (their count); per REV size the median shear and eps_v
at which its points are lost. The REVs' shear is the invariant the DEM's side uses,
2 sqrt(((gamma11 - gamma22) / 2)^2 + (gamma / 2)^2), from their adjusted normal strains.

The volume change is the area change J - 1 = det(I + gamma) - 1 (det(I + H) - 1 for the DEM)
where every table has it (column area_change), else the trace eps_v = gamma11 + gamma22, which
exceeds J - 1 by g^2 / 4 under a symmetric shear g (2.25 % at g = 0.3) and not at all under a
simple shear.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SHEARS = (0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)
VOLUME = "eps_v"  # the volume change column: area_change where every table has it


def read(path):
    d = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return np.atleast_1d(d)


def rev_groups(table):
    """{(size, constraint): rows} of a rev_shear_study table."""
    return {key: table[(table["size"] == key[0]) & (table["constraint"] == key[1])]
            for key in sorted({(int(r["size"]), str(r["constraint"])) for r in table})}


def rev_curve(rows):
    """The mean invariant shear and mean volume change per increment over the points held
    there, [(shear, volume change, lost) at each point's end], the points and G of one size and
    constraint."""
    shear = invariant_shear(rows)
    # Per increment (a cell's shear differs a little from point to point).
    at = [rows["increment"] == i for i in np.unique(rows["increment"])]
    mean_shear = np.array([shear[k].mean() for k in at])
    mean = np.array([rows[VOLUME][k].mean() for k in at])
    ends = []
    for p in np.unique(rows["point"]):
        mine = np.nonzero(rows["point"] == p)[0]
        last = mine[np.argmax(rows["increment"][mine])]
        # Lost: the table's mark, or (older tables) a last shear below the path's final one.
        lost = bool(rows["lost"][last]) if "lost" in rows.dtype.names else \
            rows["gamma"][last] < rows["final"][last] - 1e-12
        ends.append((shear[last], rows[VOLUME][last], lost))
    return mean_shear, mean, ends, len(ends), rows["final"].max()


def dem_bins(table, width=0.05):
    """Centres of the shear bins, the mean eps_v and the count in each."""
    edges = np.arange(0.0, table["shear"].max() + width, width)
    centres, means, counts = [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (table["shear"] >= a) & (table["shear"] < b)
        if inside.sum() >= 5:
            centres.append(0.5 * (a + b))
            means.append(table[VOLUME][inside].mean())
            counts.append(int(inside.sum()))
    return np.array(centres), np.array(means), np.array(counts)


def invariant_shear(rows):
    """2 sqrt(((gamma11 - gamma22) / 2)^2 + (gamma / 2)^2), the DEM side's measure; gamma if the
    table has no normal strains."""
    if "gamma11" not in rows.dtype.names:
        return rows["gamma"]
    return 2 * np.sqrt((0.5 * (rows["gamma11"] - rows["gamma22"])) ** 2 + (0.5 * rows["gamma"]) ** 2)


def rev_at(rows, shear):
    """Mean eps_v of the points whose path reaches the invariant `shear` (each interpolated in
    its own path), and their count."""
    values = []
    for p in np.unique(rows["point"]):
        mine = rows[rows["point"] == p]
        mine = mine[np.argsort(mine["increment"])]
        g = invariant_shear(mine)
        if g.max() >= shear:
            values.append(np.interp(shear, np.maximum.accumulate(g), mine[VOLUME]))
    return (float(np.mean(values)), len(values)) if values else (float("nan"), 0)


def dem_at(table, shear, half=0.025):
    """Mean eps_v of the neighbourhoods within `half` of `shear`, and their count."""
    inside = np.abs(table["shear"] - shear) <= half
    return (table[VOLUME][inside].mean(), int(inside.sum())) if inside.any() else (float("nan"), 0)


def cell(value, count):
    return f"{100 * value:6.2f} ({count:4d})" if count else f"{'':13s}"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shear", nargs="+", help="rev_shear_study tables")
    ap.add_argument("--dem", action="append", default=[], help="dem_local_strain table[=LABEL]")
    ap.add_argument("-o", "--output", default="rev_dilatancy.png")
    args = ap.parse_args(argv)

    global VOLUME
    inputs = []
    for spec in args.shear + args.dem:
        path = spec.partition("=")[0]
        if not os.path.isfile(path):
            sys.exit(f"rev_dilatancy.py: no table {path}")
        inputs.append(read(path))
    VOLUME = "area_change" if all("area_change" in t.dtype.names for t in inputs) else "eps_v"
    curves = {}  # (label, size, constraint) -> (rows, curve)
    for spec, table in zip(args.shear, inputs):
        label = spec.partition("=")[2]
        for (size, kind), rows in rev_groups(table).items():
            curves[(label, size, kind)] = (rows, rev_curve(rows))
    dems = []
    for spec, table in zip(args.dem, inputs[len(args.shear):]):
        path, _, label = spec.partition("=")
        dems.append((label or os.path.basename(path), dem_bins(table), table))

    def name(label, size, kind):
        body = f"cell {size} wide" if kind == "C" else f"{kind} REV_{size}"
        return body + (f", {label}" if label else "")

    what = "J - 1" if VOLUME == "area_change" else "eps_v"
    print(f"{what} [%] (points) at shear " + " ".join(f"{g:>13}" for g in SHEARS))
    for key, (rows, _) in curves.items():
        cells = " ".join(cell(*rev_at(rows, g)) for g in SHEARS)
        print(f"{name(*key):<28.28s} {cells}")
    for label, _, table in dems:
        cells = " ".join(cell(*dem_at(table, g)) for g in SHEARS)
        print(f"DEM {label:<24.24s} {cells}")
    print(f"points lost: median shear and {what} there (of the points)")
    for key, (_, (g, ev, ends, n, final)) in curves.items():
        lost = [e for e in ends if e[2]]
        if lost:
            gl, el = np.median([e[0] for e in lost]), np.median([e[1] for e in lost])
            print(f"{name(*key)}: {len(lost)} of {n} lost, median at shear {gl:.2f}, "
                  f"{what} {100 * el:.1f} %")
        else:
            print(f"{name(*key)}: none of {n} lost to shear {final:.2f}")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, (_, (g, ev, ends, n, final)) in curves.items():
        line = ax.plot(g, 100 * ev, label=f"{name(*key)} ({n} points), mean")[0]
        ends = np.array([e[:2] for e in ends if e[2]] or [(np.nan, np.nan)])
        ax.plot(ends[:, 0], 100 * ends[:, 1], "x", color=line.get_color(), ms=5)
    for label, (c, ev, _), _ in dems:
        ax.plot(c, 100 * ev, "o--", ms=3, label=f"DEM neighbourhoods, {label}")
    ax.set_xlabel("shear 2√(((γ11 − γ22)/2)² + ((γ12 + γ21)/2)²)")
    ax.set_ylabel("area change J − 1 [%]" if VOLUME == "area_change" else "ε_v = γ11 + γ22 [%]")
    ax.set_title("REVs and periodic cells sheared at constant p, and the DEM's neighbourhoods\n"
                 "×: where a point loses −p, its equilibrium or its frame")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=130)
    print(f"Written: {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
