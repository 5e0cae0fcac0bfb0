#!/usr/bin/python3
"""The ParaView output of two small FE2 runs (1 and 2 ranks), read back with scripts/cosmic_vtu.py.

Usage: check_fields.py RUN_NP1 RUN_NP2

Asserts, at the last output step of RUN_NP1 (its response.csv gives eps22 and eps11):
- the platens: u2 = 0 on the bottom face, u2 = eps22 * H on the top face (rigid, prescribed);
- the side walls: u1 is uniform along each side face (rigid), and their gap grows by
  eps11 * W (the wall strain of response.csv);
- phi and m are finite, and the cell mean of |m| (m_abs) is at least the norm of the cell mean
  of m (m_1, m_2), by the triangle inequality, and 0 only where both are;
- the REV diagnostics: the fractions of points that fell back, are quasi-static or flow lie in
  [0, 1], REVs did Newton iterations, and the accepted states are stable (cell mean of the
  smallest pivot ratio >= -1e-5);
- the REV ellipticity: indicators within [-1, 1], fractions within [0, 1], and a cell without a
  point that admits a band has a positive mean indicator, one with only such points not;
and that RUN_NP2's pieces, merged, hold the same points with the same u, phi and REV Newton
iterations (each REV does the same work on any rank count) to 1e-6 of their largest value (1 rank = 2 ranks; the files hold Float32, whose resolution is 6e-8). Bounds
relative to the motion of a face are 1e-6 for the same reason.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from cosmic_vtu import read_pvtu  # noqa: E402


def last_output(run):
    steps = sorted(int(f[4:9]) for f in os.listdir(run) if f.startswith("fe2_") and f.endswith(".pvtu"))
    if not steps:
        raise SystemExit(f"{run}: no fe2_NNNNN.pvtu")
    return steps[-1], os.path.join(run, f"fe2_{steps[-1]:05d}.pvtu")


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main(run1, run2):
    step, path = last_output(run1)
    g = read_pvtu(path)
    resp = np.genfromtxt(os.path.join(run1, "response.csv"), delimiter=",", names=True)
    row = resp[np.atleast_1d(resp["step"]).astype(int) == step]
    if len(row) != 1:
        fail(f"response.csv has no row of step {step}")
    eps11, eps22 = float(row["eps11"][0]), float(row["eps22"][0])
    X, u = g.points[:, :2], g.point_data["u"][:, :2]
    lo, hi = X.min(axis=0), X.max(axis=0)
    W, H = hi - lo
    tol = 1e-9 * max(W, H)
    bottom, top = np.abs(X[:, 1] - lo[1]) < tol, np.abs(X[:, 1] - hi[1]) < tol
    left, right = np.abs(X[:, 0] - lo[0]) < tol, np.abs(X[:, 0] - hi[0]) < tol
    if eps22 >= 0:
        fail(f"step {step} is not compressed (eps22 = {eps22})")
    checks = [
        ("u2 on the bottom platen", np.abs(u[bottom, 1]).max(), 1e-9 * H),
        ("u2 on the top platen - eps22 H", np.abs(u[top, 1] - eps22 * H).max(), 1e-6 * abs(eps22) * H),
        ("spread of u1 on the left wall", np.ptp(u[left, 0]), 1e-9 * W),
        ("spread of u1 on the right wall", np.ptp(u[right, 0]), 1e-9 * W),
        ("wall gap - eps11 W", abs(u[right, 0].mean() - u[left, 0].mean() - eps11 * W),
         1e-5 * max(abs(eps11), 1e-6) * W),
    ]
    m = np.hypot(g.point_data["m_1"], g.point_data["m_2"])
    checks.append(("|mean m| - mean |m|", (m - g.point_data["m_abs"]).max(), 1e-5 * max(m.max(), 1e-30)))
    for name, value, bound in checks:
        print(f"{name}: {value:.3e} (bound {bound:.3e})")
        if not value <= bound:
            fail(name)
    if not (np.isfinite(g.point_data["phi"]).all() and np.isfinite(m).all()):
        fail("phi or m not finite")
    for name in ("rev_fallback", "rev_quasi_static", "rev_flowing"):
        v = g.point_data[name]
        if not (v.min() >= 0 and v.max() <= 1):
            fail(f"{name} outside [0, 1]: [{v.min()}, {v.max()}]")
    # Ellipticity (docs/method.md 4.5): the indicator lies in [-1, 1]; a cell none of whose points
    # admits a band has a positive mean indicator, one all of whose points do a mean <= 0.
    ell, lost = g.point_data["rev_ellipticity"], g.point_data["rev_not_elliptic"]
    if not (ell.min() >= -1 - 1e-6 and ell.max() <= 1 + 1e-6 and lost.min() >= 0 and lost.max() <= 1):
        fail(f"rev_ellipticity in [{ell.min()}, {ell.max()}], rev_not_elliptic in [{lost.min()}, {lost.max()}]")
    if (ell[lost == 0] <= 0).any() or (ell[lost >= 1 - 1e-6] > 0).any():
        fail("rev_ellipticity and rev_not_elliptic disagree")
    print(f"REV ellipticity: cell means in [{ell.min():.3f}, {ell.max():.3f}], "
          f"largest fraction of points without it {lost.max():.3f}")
    if not g.point_data["rev_newton_iterations"].max() > 0:
        fail("no REV did a Newton iteration")
    pivot = g.point_data["rev_min_pivot_ratio"].min()
    print(f"smallest cell mean of the REVs' pivot ratio: {pivot:.3e}")
    if not pivot >= -1e-5:
        fail("an unstable accepted REV state")
    g2 = read_pvtu(os.path.join(run2, os.path.basename(path)))
    if len(g2.points) != len(g.points):
        fail(f"{len(g2.points)} points on 2 ranks, {len(g.points)} on 1")
    key = lambda P: np.lexsort((P[:, 1], P[:, 0]))  # noqa: E731
    a, b = key(g.points), key(g2.points)
    if np.abs(g.points[a] - g2.points[b]).max() > tol:
        fail("the 2-rank output has other points")
    for name in ("u", "phi", "rev_newton_iterations"):
        v1, v2 = g.point_data[name][a], g2.point_data[name][b]
        d = np.abs(v1 - v2).max() / max(np.abs(v1).max(), 1e-30)
        print(f"{name}: 1 rank - 2 ranks {d:.2e} of the largest value")
        if not d <= 1e-6:
            fail(f"{name} differs between 1 and 2 ranks")
    print(f"OK: {path}, step {step}, {len(g.points)} points")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])
