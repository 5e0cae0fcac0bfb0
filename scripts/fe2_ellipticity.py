#!/usr/bin/python3
"""Where FE2 runs can form a band: -T22, eps_v and the share of points whose tangent has lost
ellipticity (docs/method.md 4.5), against -eps22.

Usage: fe2_ellipticity.py [--dem DEM_DIR] [--study CSV] [-o PNG] RUN[=LABEL] ...

RUN is an fe2_biaxial output folder; its response.csv gives rev_not_elliptic (the REV tangents
alone) and not_elliptic (with the shares of the viscous and the Cosserat regularization), drawn
as fractions of the points (REVs of step 0: rev_evaluations / (Newton iterations + 1)). CSV is a
rev_constraint_study table (its nonelliptic column: the homogeneous path), DEM_DIR a dem_biaxial
run (its curves in the first two panels). Prints, per run, the strain at which a tenth and half of
the points have lost ellipticity, with and without the regularizations.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    d = np.genfromtxt(path, delimiter=",", names=True, invalid_raise=False)
    return {n: np.atleast_1d(d[n]) for n in d.dtype.names}


def first_at(strain, fraction, level):
    k = np.nonzero(fraction >= level)[0]
    return f"{strain[k[0]]:.2f} %" if len(k) else "—"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="RUN[=LABEL]")
    ap.add_argument("--dem", help="dem_biaxial output folder")
    ap.add_argument("--study", help="rev_constraint_study table (rev_constraints.csv)")
    ap.add_argument("-o", "--output", default="fe2_ellipticity.png")
    a = ap.parse_args(argv[1:])
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    print("| run | points | a tenth not elliptic (REVs) | half (REVs) | a tenth (with regularizations) | half |")
    print("| --- | --- | --- | --- | --- | --- |")
    for spec in a.runs:
        path, _, label = spec.partition("=")
        label = label or os.path.basename(os.path.normpath(path))
        r = read(os.path.join(path, "response.csv"))
        if "rev_not_elliptic" not in r:
            print(f"fe2_ellipticity: {path}/response.csv has no rev_not_elliptic column", file=sys.stderr)
            return 1
        points = r["rev_evaluations"][0] / (r["newton_iterations"][0] + 1)
        s = -100 * r["eps22"]
        line = ax[0].plot(s, -r["T22"] / 1e3, lw=1.2, label=label)[0]
        ax[1].plot(s, 100 * r["eps_v"], lw=1.2, color=line.get_color(), label=label)
        rev, total = r["rev_not_elliptic"] / points, r["not_elliptic"] / points
        ax[2].plot(s, rev, "--", lw=1, color=line.get_color(), label=f"{label}: REV tangents")
        ax[2].plot(s, total, "-", lw=1.2, color=line.get_color(), label=f"{label}: with regularizations")
        print(f"| {label} | {points:.0f} | {first_at(s, rev, 0.1)} | {first_at(s, rev, 0.5)} | "
              f"{first_at(s, total, 0.1)} | {first_at(s, total, 0.5)} |")
    end = max(max(line.get_xdata().max() for line in ax[0].get_lines()), 0.5) + 0.5
    if a.dem:
        d = read(os.path.join(a.dem, "response.csv"))
        keep = -100 * d["eps22"] <= end
        ax[0].plot(-100 * d["eps22"][keep], -d["T22"][keep] / 1e3, "k-", lw=1, label="pure DEM")
        ax[1].plot(-100 * d["eps22"][keep], 100 * d["eps_v"][keep], "k-", lw=1, label="pure DEM")
    if a.study:
        t = read(a.study)
        for size, style in zip(np.unique(t["size"]), (":", "-.", (0, (1, 3)))):
            m = (t["size"] == size) & (-100 * t["eps22"] <= end)
            ax[2].plot(-100 * t["eps22"][m], t["nonelliptic"][m], linestyle=style, color="k", lw=1.2,
                       label=f"REV_{int(size)} on the homogeneous path")
    ax[0].set_ylabel("-T22 [kPa]")
    ax[1].set_ylabel("εv [%] (dilation > 0)")
    ax[2].set_ylabel("share of points not elliptic")
    for x in ax:
        x.set_xlabel("-ε22 [%]")
        x.grid(alpha=0.3)
        x.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
