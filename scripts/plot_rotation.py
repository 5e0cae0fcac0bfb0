#!/usr/bin/python3
"""Draws a snapshot's grains coloured by accumulated rotation, so shear bands show.

Usage: plot_rotation.py <snapshot.bin> [--reference <snapshot0.bin>] [-o file.png]
                        [--vmax DEG] [--dpi N]

Colour = rotation - reference rotation (if --reference is given) in degrees, CCW positive, on a
diverging colormap with symmetric limits (+-vmax; default the 99th percentile of |rotation|).
Writes <snapshot>.png next to the snapshot unless -o is given.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cosmic_snapshot import SnapshotError, read_snapshot  # noqa: E402


def rotation_degrees(s, ref=None):
    rot = s.rotation.copy()
    if ref is not None:
        if ref.grain_count != s.grain_count:
            raise SnapshotError(f"reference '{ref.path}' has {ref.grain_count} grains, "
                                f"snapshot '{s.path}' has {s.grain_count}")
        rot -= ref.rotation
    return np.degrees(rot)


def symmetric_limit(values, vmax=None):
    if vmax is not None and vmax > 0:
        return float(vmax)
    if values.size == 0:
        return 1.0
    v = float(np.percentile(np.abs(values), 99.0))
    return v if v > 0 else 1.0


def plot_rotation(s, out_path, ref=None, vmax=None, dpi=150):
    deg = rotation_degrees(s, ref)
    lim = symmetric_limit(deg, vmax)
    polys = s.polygons()
    w = s.wall_position
    width, height = w[1] - w[0], w[3] - w[2]
    if not (width > 0 and height > 0) and len(s.vertices):
        lo, hi = s.vertices.min(axis=0), s.vertices.max(axis=0)
        width, height = hi - lo
    aspect = height / width if width > 0 and height > 0 else 1.0
    fig_w = 6.5
    fig, ax = plt.subplots(figsize=(fig_w, min(14.0, max(3.0, fig_w * aspect * 0.85))),
                           constrained_layout=True)
    pc = PolyCollection(polys, array=deg, cmap="RdBu_r", edgecolors=(0.35, 0.35, 0.35, 0.6),
                        linewidths=0.1)
    pc.set_clim(-lim, lim)
    ax.add_collection(pc)
    if w[1] > w[0] and w[3] > w[2]:
        ax.plot([w[0], w[1], w[1], w[0], w[0]], [w[2], w[2], w[3], w[3], w[2]], "k-", lw=0.8)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    what = "rotation since reference" if ref is not None else "accumulated rotation"
    ax.set_title(f"{what}, step {s.step}, t = {s.time:.4g} s, {s.grain_count} grains", fontsize=9)
    cb = fig.colorbar(pc, ax=ax, shrink=0.6, aspect=30, extend="both")
    cb.set_label(f"{what} [deg] (CCW > 0)")
    fig.savefig(out_path, dpi=dpi)
    plt.close(fig)
    return lim


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("snapshot", help="binary contact-network snapshot (.bin)")
    p.add_argument("--reference", help="snapshot whose rotations are subtracted (e.g. step 0)")
    p.add_argument("-o", "--output", help="PNG to write (default <snapshot>.png)")
    p.add_argument("--vmax", type=float, help="colour limit [deg] (default 99th percentile)")
    p.add_argument("--dpi", type=int, default=150)
    a = p.parse_args(argv)
    out = a.output or os.path.splitext(a.snapshot)[0] + ".png"
    try:
        s = read_snapshot(a.snapshot)
        ref = read_snapshot(a.reference, expected_run_id=s.run_id) if a.reference else None
        lim = plot_rotation(s, out, ref=ref, vmax=a.vmax, dpi=a.dpi)
    except (OSError, SnapshotError) as e:
        print(f"plot_rotation: {e}", file=sys.stderr)
        return 1
    print(f"{out}: {s.grain_count} grains, colour limit +-{lim:.3g} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
