#!/usr/bin/python3
"""Where an FE2 (or macro) run's deformation concentrates between two ParaView outputs.

    fe2_localization.py [--output maps.png] RUN:STEP_A:STEP_B[=LABEL] [...]

For each RUN (an Output/Directory of fe2_biaxial) it reads fe2_<STEP_A>.pvtu and
fe2_<STEP_B>.pvtu and prints, for the increment of the strain between them, the magnitude
of its deviatoric symmetric part |dev sym dgamma| = sqrt(((dg11 - dg22) / 2)^2 + e12^2),
e12 = (dg12 + dg21) / 2, over the output's cell averages:
  max / mean   1 for a homogeneous increment, larger the more it concentrates;
  share        the fraction of the output points above half the maximum;
  at           where the maximum is [mm].
With --output it draws the maps side by side, each titled LABEL (default: the run's folder).
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cosmic_vtu  # noqa: E402

KEYS = ("gamma_11", "gamma_12", "gamma_21", "gamma_22")


def increment(run, a, b):
    grids = []
    for step in (a, b):
        path = os.path.join(run, f"fe2_{step:05d}.pvtu")
        if not os.path.exists(path):
            raise SystemExit(f"fe2_localization.py: {path} does not exist (Output/ParaView "
                             f"interval sets which steps are written)")
        grids.append(cosmic_vtu.read_pvtu(path))
    ga, gb = grids
    if ga.points.shape != gb.points.shape:
        raise SystemExit(f"fe2_localization.py: {run}: the outputs of steps {a} and {b} have "
                         f"different meshes")
    d = {k: gb.point_data[k] - ga.point_data[k] for k in KEYS}
    e12 = 0.5 * (d["gamma_12"] + d["gamma_21"])
    dev = np.sqrt((0.5 * (d["gamma_11"] - d["gamma_22"])) ** 2 + e12 ** 2)
    return gb.points, dev


def parse(spec):
    body, _, label = spec.partition("=")
    parts = body.rsplit(":", 2)
    if len(parts) != 3 or not parts[1].isdigit() or not parts[2].isdigit():
        raise SystemExit(f"fe2_localization.py: '{spec}' is not RUN:STEP_A:STEP_B[=LABEL]")
    run, a, b = parts[0], int(parts[1]), int(parts[2])
    return run, a, b, label or os.path.basename(os.path.normpath(run))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("pairs", nargs="+", help="RUN:STEP_A:STEP_B[=LABEL]")
    ap.add_argument("--output", help="write the maps to this .png")
    args = ap.parse_args(argv)
    maps = []
    for spec in args.pairs:
        run, a, b, label = parse(spec)
        points, dev = increment(run, a, b)
        i = int(dev.argmax())
        print(f"{label} ({run}) {a}->{b}: max |dev dgamma| {dev.max():.4g}, mean {dev.mean():.4g}, "
              f"max / mean {dev.max() / dev.mean():.2f}, share above max / 2 "
              f"{(dev > 0.5 * dev.max()).mean():.3f}, at ({points[i, 0] * 1e3:.1f}, "
              f"{points[i, 1] * 1e3:.1f}) mm")
        maps.append((f"{label}, {a}->{b}", points, dev))
    if args.output:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, len(maps), figsize=(2.6 * len(maps), 4.6), squeeze=False)
        for ax, (title, points, dev) in zip(axs[0], maps):
            t = ax.tricontourf(points[:, 0] * 1e3, points[:, 1] * 1e3, dev, 20, cmap="viridis")
            ax.set_aspect("equal")
            ax.set_title(title, fontsize=8)
            ax.set_xlabel("x [mm]", fontsize=8)
            ax.tick_params(labelsize=7)
            fig.colorbar(t, ax=ax, shrink=0.7).ax.tick_params(labelsize=7)
        axs[0][0].set_ylabel("y [mm]", fontsize=8)
        fig.suptitle("|dev sym Δγ| between two outputs", fontsize=9)
        fig.tight_layout()
        fig.savefig(args.output, dpi=110)
        print(f"wrote {args.output}")


if __name__ == "__main__":
    main(sys.argv[1:])
