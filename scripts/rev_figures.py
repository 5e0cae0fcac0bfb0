#!/usr/bin/python3
"""Figures of the REV study in the manner of Ehlers et al. (2003), Figs. 7-11.

Usage: rev_figures.py <rev_study folder> <biaxial folder> [-o FIGDIR] [--smoothing D]
                      [--instants K1,K2,K3,K4]

Reads the rev_study output (basis_particles.csv, band_particles.csv, rev_<n>.csv, summary.txt)
and the biaxial run's response.csv. Writes into FIGDIR (default <rev_study folder>/figures):
  fig7a_basis_particles.png   basis particles, the ones inside/outside the first band marked
  fig7b_stress_strain.png     T22 vs eps22 with the band onsets (stress drops) marked
  fig8a/8b_couple_stress_rev<n>.png     |<M>| = sqrt(m1^2 + m2^2) vs eps22, inside / outside
  fig9a/9b_asymmetry_rev<n>.png         |<T>12 - <T>21| vs eps22, inside / outside
  fig10_map_rev<n0>.png, fig11_map_rev<n1>.png   maps of |<M>| at four instants around the
      first band, each basis particle's value averaged over the basis particles within
      --smoothing mean grain diameters (default 2), at the reference positions; one colour
      scale for both (the 99th percentile of the first size).
  fig12_band_vs_rest.png      population view: mean |<M>| and |<T>12 - <T>21| over the REVs
      whose basis particle lies in the band (top 10 % of the rotation measure of
      band_measure.csv) and over the rest (bottom 50 %), for each size; printed as a table.
  fig13_size_floor.png        with three or more sizes: mean |<M>| against the mean number of
      boundary particles N_b, log-log, at the reference state (snapshot 0) and for the band
      and the rest at the last snapshot, with the 1/sqrt(N_b) line of uncorrelated
      boundary couples through the reference-state points; printed as a table.
Compression is negative; strains are shown as -eps22 in %.
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"error: {path} is empty")
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def num(a):
    return a.astype(float)


def stress_drops(eps, t22, fraction=0.15, second_fraction=0.08):
    """Indices where |T22| first falls below (1 - fraction) of its running peak, and the next
    such drop (second_fraction) after the stress has recovered from the first."""
    onsets = []
    start, frac = 0, fraction
    for _ in range(2):
        peak = None
        found = None
        for k in range(start, len(t22)):
            if peak is None or abs(t22[k]) > abs(t22[peak]):
                peak = k
            if abs(t22[k]) < (1 - frac) * abs(t22[peak]):
                found = (peak, k)
                break
        if found is None:
            break
        onsets.append(found)
        # restart at the end of this drop: the minimum within the next 1 % of strain
        k1 = found[1]
        window = [k for k in range(k1, len(t22)) if abs(eps[k] - eps[k1]) < 0.01]
        start = min(window, key=lambda k: abs(t22[k]))
        frac = second_fraction
    return onsets


def series(rev, index):
    sel = num(rev["index"]) == index
    return -100 * num(rev["eps22"])[sel], num(rev["M_norm"])[sel], num(rev["asymmetry"])[sel]


def size_floor(revs, sizes, in_band, rest, seps, out):
    """Fig. 13: the finite-REV floor of |<M>| (see docs/homogenization.md)."""
    last = max(seps)
    rows = []
    for n in sizes:
        rev = revs[n]
        snap = num(rev["snapshot"]).astype(int)
        idx = num(rev["index"]).astype(int)
        ok = num(rev["status"]) == 0
        m = num(rev["M_norm"])
        first = (snap == 0) & ok
        end = (snap == last) & ok
        nb = np.mean(num(rev["boundary"])[first])
        rows.append((n, nb, np.mean(m[first]), np.mean(m[end & in_band[idx]]),
                     np.mean(m[end & rest[idx]])))
    rows = np.array(rows)
    print(f"finite-REV floor: mean |<M>| [N/m] at snapshot 0 and, band / rest, at "
          f"-eps22 = {seps[last]:.2f} %")
    for r in rows:
        print(f"  REV_{int(r[0])}: N_b {r[1]:6.1f}  reference {r[2]:6.2f}  "
              f"(x sqrt(N_b) = {r[2] * np.sqrt(r[1]):5.1f})  band {r[3]:6.2f}  rest {r[4]:6.2f}")
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(rows[:, 1], rows[:, 2], "ko-", label="snapshot 0 (reference), all")
    ax.loglog(rows[:, 1], rows[:, 3], "C3s-", label=f"band, -eps22 = {seps[last]:.1f} %")
    ax.loglog(rows[:, 1], rows[:, 4], "C0^-", label=f"rest, -eps22 = {seps[last]:.1f} %")
    c = np.exp(np.mean(np.log(rows[:, 2] * np.sqrt(rows[:, 1]))))
    nb = np.geomspace(rows[:, 1].min(), rows[:, 1].max(), 20)
    ax.loglog(nb, c / np.sqrt(nb), "k:", label=f"{c:.1f} N/m / sqrt(N_b)")
    for r in rows:
        ax.annotate(f"REV_{int(r[0])}", (r[1], r[2]), textcoords="offset points",
                    xytext=(4, -10), fontsize=7)
    ax.set_xlabel("mean number of boundary particles N_b [-]")
    ax.set_ylabel("mean |<M>| [N/m]")
    ax.set_title("couple stress of finite REVs")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig13_size_floor.png"), dpi=130)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study")
    ap.add_argument("biaxial")
    ap.add_argument("-o", "--outdir")
    ap.add_argument("--smoothing", type=float, default=2.0)
    ap.add_argument("--instants", help="four snapshot numbers for the maps")
    a = ap.parse_args(argv)
    out = a.outdir or os.path.join(a.study, "figures")
    os.makedirs(out, exist_ok=True)

    basis = read_csv(os.path.join(a.study, "basis_particles.csv"))
    band = read_csv(os.path.join(a.study, "band_particles.csv"))
    resp = read_csv(os.path.join(a.biaxial, "response.csv"))
    summary = {}
    with open(os.path.join(a.study, "summary.txt")) as f:
        for line in f:
            p = line.split()
            if len(p) == 2:
                summary[p[0]] = p[1]
    d = float(summary["mean_equal_area_diameter_m"])
    sizes = sorted(
        int(f[4:-4]) for f in os.listdir(a.study) if f.startswith("rev_") and f.endswith(".csv")
    )
    inside = int(band["index"][band["role"] == "inside"][0])
    outside = int(band["index"][band["role"] == "outside"][0])
    bx, by = 1e3 * num(basis["x"]), 1e3 * num(basis["y"])

    # 7a: basis particles
    fig, ax = plt.subplots(figsize=(4, 7))
    ax.plot(bx, by, ".", ms=2, color="0.4", label=f"basis particles ({len(bx)})")
    for idx, c, lab in ((inside, "C3", "inside band"), (outside, "C0", "outside band")):
        ax.plot(bx[idx], by[idx], "o", ms=9, mfc="none", mec=c, mew=2, label=lab)
        for n, ls in zip(sizes, ("-", "--")):
            ax.add_patch(plt.Circle((bx[idx], by[idx]), 1e3 * n * d / 2, fill=False, ec=c, ls=ls))
    ref = os.path.join(a.biaxial, "snapshots", "snapshot_0000.bin")
    if os.path.exists(ref):  # the walls of the reference state
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from cosmic_snapshot import read_snapshot

        w = 1e3 * np.asarray(read_snapshot(ref).wall_position, dtype=float)
        ax.plot([w[0], w[1], w[1], w[0], w[0]], [w[2], w[2], w[3], w[3], w[2]], "k-", lw=1)
        ax.set_xlim(w[0] - 1, w[1] + 1)
        ax.set_ylim(w[2] - 1, w[3] + 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x1 [mm]")
    ax.set_ylabel("x2 [mm]")
    ax.set_title("basis particles (REV_%s circles)" % "/".join(map(str, sizes)))
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7a_basis_particles.png"), dpi=150)
    plt.close(fig)

    # 7b: stress-strain with band onsets
    eps, t22 = num(resp["eps22"]), num(resp["T22"])
    onsets = stress_drops(eps, t22)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(-100 * eps, -t22 / 1e3, "k-", lw=1)
    for n, (pk, k) in enumerate(onsets):
        ax.axvline(-100 * eps[k], color="C3" if n == 0 else "C1", ls="--",
                   label=f"stress drop {n + 1}: -eps22 = {-100 * eps[k]:.2f} %")
    ax.set_xlabel("-eps22 [%]")
    ax.set_ylabel("-T22 [kPa]")
    ax.set_title("biaxial test: platen stress")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7b_stress_strain.png"), dpi=150)
    plt.close(fig)
    band_eps = [-100 * eps[k] for _, k in onsets]

    revs = {n: read_csv(os.path.join(a.study, f"rev_{n}.csv")) for n in sizes}
    # 8 and 9: indicators inside / outside
    letters = "ab"
    ymax = {}
    for fig_no, col, ylabel, name in ((8, 1, "|<M>| [N/m]", "couple_stress"),
                                      (9, 2, "|<T>12 - <T>21| [kPa]", "asymmetry")):
        curves = {}
        for n in sizes:
            for idx in (inside, outside):
                s = series(revs[n], idx)
                y = s[col] / (1e3 if fig_no == 9 else 1)
                curves[(n, idx)] = (s[0], y)
        ymax[fig_no] = max(np.nanmax(c[1]) for c in curves.values())
        for li, n in enumerate(sizes):
            fig, ax = plt.subplots(figsize=(6, 4))
            for idx, c, lab in ((inside, "C3", "inside band"), (outside, "C0", "outside band")):
                x, y = curves[(n, idx)]
                ax.plot(x, y, "o-", ms=3, color=c, label=f"{lab} (grain {basis['grain'][idx]})")
            for k, e in enumerate(band_eps):
                ax.axvline(e, color="0.6", ls="--", lw=1)
            ax.set_ylim(0, 1.05 * ymax[fig_no])  # same scale for both sizes
            ax.set_xlabel("-eps22 [%]")
            ax.set_ylabel(ylabel)
            ax.set_title(f"REV_{n}: {name.replace('_', ' ')}")
            ax.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"fig{fig_no}{letters[li % 2]}_{name}_rev{n}.png"),
                        dpi=150)
            plt.close(fig)

    # 10 and 11: smoothed maps at four instants around the first band
    snaps = np.unique(num(revs[sizes[0]]["snapshot"]).astype(int))
    seps = {int(s): -100 * float(num(revs[sizes[0]]["eps22"])[
        num(revs[sizes[0]]["snapshot"]) == s][0]) for s in snaps}
    if a.instants:
        inst = [int(v) for v in a.instants.split(",")]
    else:
        e1 = band_eps[0] if band_eps else 2.0
        # before, at, just after and well after the first drop
        targets = [e1 - 0.5, e1, e1 + 0.5, e1 + 1.5]
        inst = [min(snaps, key=lambda s: abs(seps[int(s)] - t)) for t in targets]
    X = np.stack([num(basis["x"]), num(basis["y"])], axis=1)
    r2 = (a.smoothing * d) ** 2
    nbr = [np.nonzero(((X - X[k]) ** 2).sum(axis=1) <= r2)[0] for k in range(len(X))]
    common_vmax = None  # one colour scale for both maps, set by the smaller REV
    for fig_no, n in zip((10, 11), sizes[:2]):
        rev = revs[n]
        vals = []
        for s in inst:
            sel = num(rev["snapshot"]) == s
            m = num(rev["M_norm"])[sel]
            idx = num(rev["index"])[sel].astype(int)
            v = np.full(len(X), np.nan)
            v[idx] = m
            vals.append(np.array([np.nanmean(v[nb]) for nb in nbr]))
        if common_vmax is None:
            common_vmax = np.nanpercentile(np.concatenate(vals), 99)
        vmax = common_vmax
        fig, axs = plt.subplots(1, 4, figsize=(12, 6), sharey=True)
        for ax, s, v in zip(axs, inst, vals):
            sc = ax.scatter(bx, by, c=v, s=6, cmap="viridis", vmin=0, vmax=vmax)
            ax.set_aspect("equal")
            ax.set_title(f"-eps22 = {seps[int(s)]:.2f} %")
            ax.set_xlabel("x1 [mm]")
        axs[0].set_ylabel("x2 [mm]")
        fig.colorbar(sc, ax=axs, label=f"|<M>| of REV_{n}, smoothed over {a.smoothing:g} d [N/m]")
        fig.suptitle(f"REV_{n}: couple stress magnitude around the first shear band")
        fig.savefig(os.path.join(out, f"fig{fig_no}_map_rev{n}.png"), dpi=120)
        plt.close(fig)
    # 12: band vs rest, over the whole population of REVs
    meas = num(read_csv(os.path.join(a.study, "band_measure.csv"))["rotation_measure"])
    in_band = meas > np.percentile(meas, 90)
    rest = meas < np.percentile(meas, 50)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    print("population means (band = top 10 % rotation measure, rest = bottom 50 %):")
    for n, ls in zip(sizes, ("-", "--")):
        rev = revs[n]
        snap = num(rev["snapshot"]).astype(int)
        idx = num(rev["index"]).astype(int)
        rows = []
        for s_ in snaps:
            sel = snap == s_
            i_ = idx[sel]
            m, asym = num(rev["M_norm"])[sel], num(rev["asymmetry"])[sel] / 1e3
            rows.append((seps[int(s_)], np.nanmean(m[in_band[i_]]), np.nanmean(m[rest[i_]]),
                         np.nanmean(asym[in_band[i_]]), np.nanmean(asym[rest[i_]])))
        rows = np.array(rows)
        axs[0].plot(rows[:, 0], rows[:, 1], "C3" + ls, label=f"REV_{n} band")
        axs[0].plot(rows[:, 0], rows[:, 2], "C0" + ls, label=f"REV_{n} rest")
        axs[1].plot(rows[:, 0], rows[:, 3], "C3" + ls, label=f"REV_{n} band")
        axs[1].plot(rows[:, 0], rows[:, 4], "C0" + ls, label=f"REV_{n} rest")
        for r in rows[:: max(1, len(rows) // 10)]:
            print(f"  REV_{n} -eps22 {r[0]:5.2f} %: |<M>| band {r[1]:6.2f} rest {r[2]:6.2f} N/m;"
                  f" |T12-T21| band {r[3]:6.2f} rest {r[4]:6.2f} kPa")
    for ax, lab in zip(axs, ("mean |<M>| [N/m]", "mean |<T>12 - <T>21| [kPa]")):
        for e in band_eps:
            ax.axvline(e, color="0.6", ls="--", lw=1)
        ax.set_xlabel("-eps22 [%]")
        ax.set_ylabel(lab)
        ax.legend(fontsize=7)
    fig.suptitle("REVs centred in the first band vs the rest")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig12_band_vs_rest.png"), dpi=130)
    plt.close(fig)
    if len(sizes) >= 3:
        size_floor(revs, sizes, in_band, rest, seps, out)
    print("figures in", out)
    for n in sizes:
        for idx, lab in ((inside, "inside"), (outside, "outside")):
            x, m, asym = series(revs[n], idx)
            pre = x < (band_eps[0] if band_eps else 2.0) - 0.3
            post = (x > (band_eps[0] if band_eps else 2.0)) & (x < 5.0)
            print(f"REV_{n} {lab}: |<M>| mean before band {np.nanmean(m[pre]):.3g} N/m, "
                  f"after (band..5%) {np.nanmean(m[post]):.3g} N/m; |T12-T21| before "
                  f"{np.nanmean(asym[pre]) / 1e3:.3g} kPa, after {np.nanmean(asym[post]) / 1e3:.3g}"
                  " kPa")


if __name__ == "__main__":
    main(sys.argv[1:])
