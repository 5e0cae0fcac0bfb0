#!/usr/bin/python3
"""Table and plots of the FE2 convergence series of scripts/fe2_convergence.sh.

Usage: fe2_convergence.py SERIES_DIR [DEM_DIR]

Reads SERIES_DIR/mesh_<nx>x<ny>/ and SERIES_DIR/rev_<n>/ (fe2_biaxial output folders) and
writes SERIES_DIR/convergence.md, a table per series (cells or REV size, REVs, -T22 at fixed
strains, the peak if one is reached, eps_v, macro Newton iterations per step, REV evaluations
per second of REV time) with the change to the finest or largest member, and
SERIES_DIR/convergence.png: -T22 and eps_v against -eps22 for each series (DEM_DIR's curve
beside them, if given), and the Newton residual of every iteration of every step of the
finest mesh (newton.csv), so that the rate is visible.
"""

import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STRAINS = (0.001, 0.005, 0.01, 0.015, 0.02, 0.03)  # a run that stops earlier gives —


def read(path):
    d = np.genfromtxt(path, delimiter=",", names=True, invalid_raise=False)
    return {n: np.atleast_1d(d[n]) for n in d.dtype.names}


def at(r, key, s):
    e = -r["eps22"]
    return float(np.interp(s, e, r[key])) if len(e) > 1 and s <= e[-1] + 1e-12 else None


def row(r):
    t = -r["T22"] / 1e3
    k = int(np.argmax(t))
    peak = (t[k], -100 * r["eps22"][k]) if 0 < k < len(t) - 1 else None
    rev_seconds = float(np.sum(r["rev_seconds"]))
    return {
        "T22": [None if at(r, "T22", s) is None else -at(r, "T22", s) / 1e3 for s in STRAINS],
        "ev": None if at(r, "eps_v", 0.01) is None else 100 * at(r, "eps_v", 0.01),
        "peak": peak,
        "newton": float(np.mean(r["newton_iterations"][1:])) if len(t) > 1 else None,
        "rate": float(np.sum(r["rev_evaluations"])) / rev_seconds if rev_seconds > 0 else None,
        "last": -100 * r["eps22"][-1],
    }


def series(folder, prefix):
    out = []
    for name in os.listdir(folder):
        m = re.fullmatch(prefix + r"(\d+)(?:x(\d+))?", name)
        path = os.path.join(folder, name, "response.csv")
        if m and os.path.isfile(path):
            key = tuple(int(g) for g in m.groups() if g)
            out.append((key, name, read(path)))
    return sorted(out)


def rev_count(r):
    """REVs of a run: step 0 evaluates each once per Newton iteration, its residual included."""
    return int(round(r["rev_evaluations"][0] / (r["newton_iterations"][0] + 1)))


def table(title, label, members):
    fmt = lambda v, p=1: "—" if v is None else f"{v:.{p}f}"  # noqa: E731
    head = " | ".join(f"−T22 at {100 * s:g} % [kPa]" for s in STRAINS)
    lines = [f"### {title}", "", f"| {label} | REVs | {head} | εv at 1 % | peak | last −ε22 | "
             "Newton / step | REV evaluations / s of REV time |", "|" + " --- |" * (len(STRAINS) + 8)]
    finest = row(members[-1][2])
    for key, name, r in members:
        n = rev_count(r)
        x = row(r)
        cells = []
        for v, ref in zip(x["T22"], finest["T22"]):
            rel = "" if v is None or ref is None or r is members[-1][2] else f" ({100 * (v / ref - 1):+.1f} %)"
            cells.append(fmt(v) + rel)
        peak = "—" if x["peak"] is None else f"{x['peak'][0]:.1f} kPa at {x['peak'][1]:.2f} %"
        lines.append(f"| {'×'.join(map(str, key))} | {n} | " + " | ".join(cells) +
                     f" | {fmt(x['ev'], 2)} % | {peak} | {fmt(x['last'], 2)} % | "
                     f"{fmt(x['newton'])} | {fmt(x['rate'], 0)} |")
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__)
        return 1
    folder = argv[1]
    dem = read(os.path.join(argv[2], "response.csv")) if len(argv) == 3 else None
    meshes, sizes = series(folder, "mesh_"), series(folder, "rev_")
    if not meshes and not sizes:
        print(f"fe2_convergence: no mesh_* or rev_* run in {folder}", file=sys.stderr)
        return 1
    text = "FE² convergence series (scripts/fe2_convergence.sh); changes against the last row.\n\n"
    if meshes:
        text += table("Mesh series (REV_5)", "cells", meshes) + "\n"
    if sizes:
        text += table("REV-size series", "REV size", sizes)
    with open(os.path.join(folder, "convergence.md"), "w") as f:
        f.write(text)
    print(text)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for members, style in ((meshes, "-"), (sizes, "--")):
        for key, name, r in members:
            s = -100 * r["eps22"]
            ax[0].plot(s, -r["T22"] / 1e3, style, lw=1.1, label=name)
            ax[1].plot(s, 100 * r["eps_v"], style, lw=1.1, label=name)
    if dem is not None:
        end = max(-100 * r["eps22"][-1] for _, _, r in meshes + sizes)
        keep = -100 * dem["eps22"] <= end + 0.2
        for i, key in ((0, "T22"), (1, "eps_v")):
            scale = -1e-3 if key == "T22" else 100
            ax[i].plot(-100 * dem["eps22"][keep], scale * dem[key][keep], "k-", lw=1, label="pure DEM")
    ax[0].set_ylabel("-T22 [kPa]")
    ax[1].set_ylabel("εv [%] (dilation > 0)")
    if meshes:
        newton = os.path.join(folder, meshes[-1][1], "newton.csv")
        if os.path.isfile(newton):
            n = read(newton)
            for step in np.unique(n["step"]):
                m = n["step"] == step
                ax[2].semilogy(n["iteration"][m], n["residual"][m], "-", lw=0.6, alpha=0.6)
            ax[2].set_title(f"{meshes[-1][1]}: Newton residual of every step", fontsize=9)
            ax[2].set_xlabel("iteration")
            ax[2].set_ylabel("|R| [N/m]")
    for a in ax[:2]:
        a.set_xlabel("-ε22 [%]")
        a.legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    out = os.path.join(folder, "convergence.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
