#!/usr/bin/python3
"""Maps of an FE2 run beside the pure-DEM run of the same specimen at one axial strain.

Usage: fe2_maps.py FE2_DIR DEM_DIR [--rev REV_DIR] [--strain 0.03] [-o maps.png]

Top row:    DEM grain rotation since the consolidated state (snapshot 0) | FE2 phi, on the
            deformed configurations. Both CCW positive, in degrees, on one colour scale.
Bottom row: |<M>| of the REV study's REV_5 at its basis particles (REV_DIR/rev_5.csv, drawn if
            --rev is given) | FE2 |m| = sqrt(m1^2 + m2^2) [N/m], on one colour scale.
The DEM state is the snapshot (DEM_DIR/snapshots) nearest to -eps22 = strain, the FE2 state the
ParaView output (FE2_DIR/fe2_NNNNN.pvtu) nearest to it; their strains are in the titles. Writes
FE2_DIR/maps.png unless -o is given; prints the ranges and the means of |rotation| and |phi|.
"""

import argparse
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cosmic_snapshot import read_snapshot  # noqa: E402
from cosmic_vtu import read_pvtu  # noqa: E402


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, invalid_raise=False)


def nearest_fe2(fe2_dir, strain):
    """(path, -eps22) of the FE2 output nearest to the strain, from response.csv's steps."""
    resp = read_csv(os.path.join(fe2_dir, "response.csv"))
    eps = dict(zip(np.atleast_1d(resp["step"]).astype(int), -np.atleast_1d(resp["eps22"])))
    best = None
    for path in glob.glob(os.path.join(fe2_dir, "fe2_*.pvtu")):
        step = int(re.search(r"fe2_(\d+)\.pvtu$", path).group(1))
        if step in eps and (best is None or abs(eps[step] - strain) < abs(best[1] - strain)):
            best = (path, eps[step])
    if best is None:
        raise FileNotFoundError(f"{fe2_dir}: no fe2_NNNNN.pvtu of a step in response.csv")
    return best


def nearest_dem(dem_dir, strain):
    """(snapshot path, step, -eps22) of the DEM snapshot nearest to the strain."""
    resp = read_csv(os.path.join(dem_dir, "response.csv"))
    steps, eps = np.atleast_1d(resp["step"]).astype(int), -np.atleast_1d(resp["eps22"])
    best = None
    for path in sorted(glob.glob(os.path.join(dem_dir, "snapshots", "snapshot_*.bin"))):
        n = int(re.search(r"snapshot_(\d+)\.bin$", path).group(1))
        if n == 0:
            continue
        s = read_snapshot(path)
        e = float(np.interp(s.step, steps, eps))
        if best is None or abs(e - strain) < abs(best[2] - strain):
            best = (path, s.step, e)
        if e > strain + 0.01:
            break
    if best is None:
        raise FileNotFoundError(f"{dem_dir}/snapshots: no snapshot after the consolidated one")
    return best


def triangles(grid):
    """Each (sub)cell of a quadrilateral patch split into two triangles."""
    tri = []
    for c in grid.cells:
        if len(c) == 4:  # VTK_QUAD order: counter-clockwise
            tri += [(c[0], c[1], c[2]), (c[0], c[2], c[3])]
        elif len(c) == 3:
            tri.append(tuple(c))
    return np.array(tri)


def draw(fe2_dir, dem_dir, rev_dir, strain, out):
    fe2_path, fe2_eps = nearest_fe2(fe2_dir, strain)
    dem_path, dem_step, dem_eps = nearest_dem(dem_dir, strain)
    g = read_pvtu(fe2_path)
    x = g.points[:, :2] + g.point_data["u"][:, :2]
    tri = Triangulation(x[:, 0], x[:, 1], triangles(g))
    phi = np.degrees(g.point_data["phi"])
    m_abs = g.point_data["m_abs"]
    s = read_snapshot(dem_path)
    s0 = read_snapshot(os.path.join(dem_dir, "snapshots", "snapshot_0000.bin"), s.run_id)
    rot = np.degrees(s.rotation - s0.rotation)
    lim = float(np.percentile(np.abs(np.concatenate([rot, phi])), 99)) or 1.0
    rev = None
    if rev_dir:
        r = read_csv(os.path.join(rev_dir, "rev_5.csv"))
        snap = int(re.search(r"snapshot_(\d+)\.bin$", dem_path).group(1))
        keep = (np.atleast_1d(r["snapshot"]).astype(int) == snap) & (r["status"] == 0)
        if not keep.any():
            raise ValueError(f"{rev_dir}/rev_5.csv: no REV of snapshot {snap}")
        grains = r["grain"][keep].astype(int)
        rev = (s.centre[grains], r["M_norm"][keep])
    mlim = float(np.percentile(np.concatenate([m_abs] + ([rev[1]] if rev else [])), 99)) or 1.0
    fig, ax = plt.subplots(2, 2, figsize=(10, 10.5), constrained_layout=True)
    pc = PolyCollection(s.polygons(), array=rot, cmap="RdBu_r", linewidths=0)
    pc.set_clim(-lim, lim)
    ax[0, 0].add_collection(pc)
    ax[0, 0].set_title(f"pure DEM: grain rotation, -ε22 = {100 * dem_eps:.2f} %", fontsize=9)
    tp = ax[0, 1].tripcolor(tri, phi, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
    ax[0, 1].set_title(f"FE²: φ, -ε22 = {100 * fe2_eps:.2f} %", fontsize=9)
    fig.colorbar(tp, ax=ax[0, :], shrink=0.7, label="rotation [deg] (CCW > 0)")
    if rev:
        sc = ax[1, 0].scatter(rev[0][:, 0], rev[0][:, 1], c=rev[1], s=6, cmap="viridis",
                              vmin=0, vmax=mlim)
        ax[1, 0].set_title(f"REV study: REV_5 |⟨M⟩|, -ε22 = {100 * dem_eps:.2f} %", fontsize=9)
    else:
        ax[1, 0].text(0.5, 0.5, "no REV study given (--rev)", ha="center",
                      transform=ax[1, 0].transAxes)
    tm = ax[1, 1].tripcolor(tri, m_abs, cmap="viridis", vmin=0, vmax=mlim, shading="gouraud")
    ax[1, 1].set_title(f"FE²: |m|, -ε22 = {100 * fe2_eps:.2f} %", fontsize=9)
    fig.colorbar(tm, ax=ax[1, :], shrink=0.7, label="couple stress magnitude [N/m]")
    w = s.wall_position
    for a in ax.flat:
        a.set_xlim(min(w[0], x[:, 0].min()), max(w[1], x[:, 0].max()))
        a.set_ylim(min(w[2], x[:, 1].min()), max(w[3], x[:, 1].max()))
        a.set_aspect("equal")
        a.set_xlabel("x [m]")
        a.set_ylabel("y [m]")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"DEM  {os.path.basename(dem_path)} at -eps22 {100 * dem_eps:.2f} %: rotation "
          f"[{rot.min():.2f}, {rot.max():.2f}] deg, mean |rotation| {np.abs(rot).mean():.2f} deg")
    print(f"FE2  {os.path.basename(fe2_path)} at -eps22 {100 * fe2_eps:.2f} %: phi "
          f"[{phi.min():.2f}, {phi.max():.2f}] deg, mean |phi| {np.abs(phi).mean():.2f} deg, "
          f"|m| [{m_abs.min():.3g}, {m_abs.max():.3g}] N/m")
    if rev:
        print(f"REV_5 |<M>| [{rev[1].min():.3g}, {rev[1].max():.3g}] N/m, mean "
              f"{rev[1].mean():.3g} N/m over {len(rev[1])} REVs")
    print(f"wrote {out}")


def draw_or_report(fe2_dir, dem_dir, rev_dir, strain, out, program="fe2_maps"):
    """draw(), with a bad or missing input reported on stderr; returns the exit status."""
    try:
        draw(fe2_dir, dem_dir, rev_dir, strain, out)
    except (OSError, ValueError, KeyError) as e:
        print(f"{program}: no maps: {e}", file=sys.stderr)
        return 1
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fe2")
    ap.add_argument("dem")
    ap.add_argument("--rev", help="a rev_study output folder (rev_5.csv) of the DEM run")
    ap.add_argument("--strain", type=float, default=0.03, help="-eps22 of the maps")
    ap.add_argument("-o", "--output")
    a = ap.parse_args(argv)
    return draw_or_report(a.fe2, a.dem, a.rev, a.strain, a.output or os.path.join(a.fe2, "maps.png"))


if __name__ == "__main__":
    sys.exit(main())
