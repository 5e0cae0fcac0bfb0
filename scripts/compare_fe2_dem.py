#!/usr/bin/python3
"""Compares an FE2 run with the pure-DEM run of the same specimen.

Usage: compare_fe2_dem.py FE2_DIR DEM_DIR [-o file.png] [--table file.md]
                          [--maps file.png] [--rev REV_DIR] [--maps-strain 0.03]
                          [--also LABEL=DIR ...]

Reads FE2_DIR/response.csv (fe2_biaxial) and DEM_DIR/response.csv (dem_biaxial); both have the
columns eps11, eps22, eps_v, T11, T22 in SI units, compression negative. Draws
  left:  -T22 [kPa] against -eps22 [%] for both, peaks marked;
  right: eps_v [%] against -eps22 [%] (positive = dilation);
and prints (and writes with --table) a Markdown table: the secant stiffness at -eps22 = 0.1 %
(from the first row), the peak of -T22 and its strain, -T22 at 5 % and 10 % (where reached),
and eps_v at 2 % and 5 %. Writes FE2_DIR/comparison.png unless -o is given. With --maps, also
the maps of fe2_maps.py at -eps22 = maps-strain (DEM grain rotation beside FE2 phi, the REV
study's REV_5 |<M>| from REV_DIR beside FE2 |m|). --also draws further FE2 runs (e.g. another
boundary constraint) into the curves, with their table columns.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fe2_maps  # noqa: E402


def read_response(path):
    """The columns of a response.csv as a dict of float arrays; needs eps22, eps_v, T22."""
    data = np.genfromtxt(path, delimiter=",", names=True, invalid_raise=False)
    for c in ("eps22", "eps_v", "T22"):
        if c not in data.dtype.names:
            raise ValueError(f"{path}: no column {c}")
    return {n: np.atleast_1d(data[n]) for n in data.dtype.names}


def at(strain, values, s):
    """values interpolated at compressive strain s (-eps22), or None past the end."""
    if s > strain[-1] + 1e-12:
        return None
    return float(np.interp(s, strain, values))


def summary(r):
    s = -r["eps22"]
    t = -r["T22"]
    k = int(np.argmax(t))
    t01 = at(s, t, 0.001)
    return {
        "secant stiffness at 0.1 % [MPa]": None if t01 is None else (t01 - t[0]) / 0.001 / 1e6,
        "peak -T22 [kPa]": t[k] / 1e3,
        "-eps22 at peak [%]": 100 * s[k],
        "-T22 at 5 % [kPa]": None if at(s, t, 0.05) is None else at(s, t, 0.05) / 1e3,
        "-T22 at 10 % [kPa]": None if at(s, t, 0.10) is None else at(s, t, 0.10) / 1e3,
        "eps_v at 2 % [%]": None if at(s, r["eps_v"], 0.02) is None else 100 * at(s, r["eps_v"], 0.02),
        "eps_v at 5 % [%]": None if at(s, r["eps_v"], 0.05) is None else 100 * at(s, r["eps_v"], 0.05),
        "last -eps22 [%]": 100 * s[-1],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fe2")
    ap.add_argument("dem")
    ap.add_argument("-o", "--output")
    ap.add_argument("--table")
    ap.add_argument("--maps", help="also draw the maps (fe2_maps.py) into this PNG")
    ap.add_argument("--rev", help="a rev_study output folder of DEM_DIR, for the |<M>| map")
    ap.add_argument("--maps-strain", type=float, default=0.03)
    ap.add_argument("--label", default="", help="the label of FE2_DIR's run (e.g. D)")
    ap.add_argument("--also", action="append", default=[], metavar="LABEL=DIR",
                    help="another FE2 run to draw and tabulate")
    a = ap.parse_args()
    fe2 = read_response(os.path.join(a.fe2, "response.csv"))
    dem = read_response(os.path.join(a.dem, "response.csv"))
    runs = [(f"FE² {a.label}".strip(), fe2)]
    for item in a.also:
        label, sep, folder = item.partition("=")
        if not sep:
            ap.error(f"--also needs LABEL=DIR, got '{item}'")
        runs.append((f"FE² {label}", read_response(os.path.join(folder, "response.csv"))))
    sd = summary(dem)
    fmt = lambda v: "—" if v is None else f"{v:.3g}"  # noqa: E731
    head = " | ".join(f"{n} | {n} / DEM" for n, _ in runs)
    lines = [f"| quantity | pure DEM | {head} |", "| --- | --- |" + " --- | --- |" * len(runs)]
    sums = [summary(r) for _, r in runs]
    for key in sd:
        cells = []
        for sf in sums:
            ratio = None if sf[key] is None or not sd[key] else sf[key] / sd[key]
            cells.append(f"{fmt(sf[key])} | {fmt(ratio)}")
        lines.append(f"| {key} | {fmt(sd[key])} | " + " | ".join(cells) + " |")
    table = "\n".join(lines)
    print(table)
    if a.table:
        with open(a.table, "w") as f:
            f.write(table + "\n")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    curves = [(dem, "pure DEM", "k-")] + [(r, n, f"C{i}-") for i, (n, r) in enumerate(runs)]
    for r, label, style in curves:
        s = -100 * r["eps22"]
        ax[0].plot(s, -r["T22"] / 1e3, style, lw=1.2, label=label)
        ax[1].plot(s, 100 * r["eps_v"], style, lw=1.2, label=label)
        k = int(np.argmax(-r["T22"]))
        ax[0].plot(s[k], -r["T22"][k] / 1e3, "o", color=style[:-1] or "k", ms=4)
    ax[0].set_xlabel("-ε22 [%]")
    ax[0].set_ylabel("-T22 [kPa]")
    ax[1].set_xlabel("-ε22 [%]")
    ax[1].set_ylabel("εv [%] (dilation > 0)")
    for x in ax:
        x.grid(alpha=0.3)
        x.legend()
    fig.tight_layout()
    out = a.output or os.path.join(a.fe2, "comparison.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    if a.maps:
        return fe2_maps.draw_or_report(a.fe2, a.dem, a.rev, a.maps_strain, a.maps, "compare_fe2_dem")
    return 0


if __name__ == "__main__":
    sys.exit(main())
