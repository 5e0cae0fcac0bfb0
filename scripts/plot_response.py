#!/usr/bin/python3
"""Plots the macroscopic response of a biaxial run.

Usage: plot_response.py <output_dir> [-o file.png]

Reads <output_dir>/response.csv (header: step,time,eps11,eps22,eps_v,T11,T22,kinetic_energy,
coordination,max_overlap_ratio; SI units, compression negative) and draws
  left:  axial stress -T22 [kPa] against axial strain -eps22 [%], with the peak marked;
  right: volumetric strain eps_v [%] against -eps22 [%] (positive = dilation).
Writes <output_dir>/response.png unless -o is given.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REQUIRED = ("step", "time", "eps11", "eps22", "eps_v", "T11", "T22")


def read_response(path):
    """The columns of response.csv as a dict of float arrays (by header name).

    Rows with a wrong number of fields or unparsable numbers (e.g. a last line being written
    by a running job) are skipped with a note on stderr.
    """
    with open(path) as f:
        header = f.readline().strip().split(",")
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(missing)} (header: {header})")
        rows, skipped = [], 0
        for line in f:
            fields = line.strip().split(",")
            if len(fields) != len(header):
                skipped += 1 if line.strip() else 0
                continue
            try:
                rows.append([float(x) for x in fields])
            except ValueError:
                skipped += 1
    if skipped:
        print(f"plot_response: {path}: skipped {skipped} malformed row(s)", file=sys.stderr)
    if not rows:
        raise ValueError(f"{path}: no data rows")
    data = np.array(rows)
    return {name: data[:, k] for k, name in enumerate(header)}


def plot_response(r, out_path, title=None):
    strain = -100.0 * r["eps22"]  # axial compression [%]
    stress = -r["T22"] / 1e3  # axial stress, compression positive [kPa]
    lateral = -r["T11"] / 1e3
    vol = 100.0 * r["eps_v"]

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    ax1.plot(strain, stress, color="C0", lw=1.2, label=r"$-T_{22}$ (platens)")
    ax1.plot(strain, lateral, color="C7", lw=0.8, ls="--", label=r"$-T_{11}$ (side walls)")
    k = int(np.nanargmax(stress))
    ax1.plot(strain[k], stress[k], "o", color="C3", ms=6, zorder=3,
             label=f"peak {stress[k]:.4g} kPa at {strain[k]:.3g} %")
    ax1.set_xlabel(r"axial strain $-\varepsilon_{22}$ [%]")
    ax1.set_ylabel(r"axial stress $-T_{22}$ [kPa]")
    ax1.set_xlim(left=min(0.0, float(np.nanmin(strain))))
    ax1.set_ylim(bottom=min(0.0, float(np.nanmin(stress))))
    ax1.grid(alpha=0.3)
    ax1.legend(loc="lower right", fontsize=8)

    ax2.plot(strain, vol, color="C2", lw=1.2)
    ax2.axhline(0.0, color="k", lw=0.5)
    ax2.axvline(strain[k], color="C3", lw=0.8, ls=":")
    ax2.set_xlabel(r"axial strain $-\varepsilon_{22}$ [%]")
    ax2.set_ylabel(r"volumetric strain $\varepsilon_v$ [%] (dilation > 0)")
    ax2.set_xlim(left=min(0.0, float(np.nanmin(strain))))
    ax2.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.savefig(out_path, dpi=150)
    plt.close(fig)
    return k


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("output_dir", help="biaxial output folder containing response.csv")
    p.add_argument("-o", "--output", help="PNG to write (default <output_dir>/response.png)")
    a = p.parse_args(argv)
    csv = os.path.join(a.output_dir, "response.csv")
    out = a.output or os.path.join(a.output_dir, "response.png")
    try:
        r = read_response(csv)
    except (OSError, ValueError) as e:
        print(f"plot_response: {e}", file=sys.stderr)
        return 1
    k = plot_response(r, out, title=os.path.basename(os.path.normpath(a.output_dir)))
    print(f"{out}: {len(r['step'])} rows, peak -T22 = {-r['T22'][k] / 1e3:.4g} kPa "
          f"at -eps22 = {-100 * r['eps22'][k]:.3g} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
