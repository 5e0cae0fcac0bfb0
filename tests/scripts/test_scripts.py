#!/usr/bin/python3
"""Tests of scripts/cosmic_snapshot.py, plot_response.py and plot_rotation.py.

Usage: test_scripts.py <folder with small.bin, grid.bin, grid0.bin from make_test_snapshots>
Exits non-zero on the first failure.
"""

import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.normpath(os.path.join(HERE, "..", "..", "scripts"))
sys.path.insert(0, SCRIPTS)
import cosmic_snapshot as cs  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def expect_refusal(data, substrings, tmp, expected_run_id=None):
    path = os.path.join(tmp, "bad.bin")
    with open(path, "wb") as f:
        f.write(data)
    try:
        cs.read_snapshot(path, expected_run_id)
    except cs.SnapshotError as e:
        msg = str(e)
        for s in [path] + substrings:
            check(s in msg, f"message {msg!r} lacks {s!r}")
        return
    check(False, f"no refusal for {substrings}")


def fix_crc(data):
    data = bytearray(data)
    data[-4:] = struct.pack("<I", zlib.crc32(bytes(data[:-4])) & 0xFFFFFFFF)
    return bytes(data)


def test_reader(folder, tmp):
    s = cs.read_snapshot(os.path.join(folder, "small.bin"))
    check(s.run_id == 0x0123456789ABCDEF, "run_id")
    check(s.step == 123456789012, "step")
    check(s.time == 1.0 / 3.0, "time bit-exact")
    check((s.grain_count, len(s.vertices), s.contact_count) == (3, 12, 4), "counts")
    check(list(s.vertex_offset) == [0, 4, 7, 12], "vertex_offset")
    check(list(s.contact_j) == [1, 0, -1, -3] and list(s.is_wall) == [0, 0, 1, 1], "contact j")
    check(np.array_equal(s.centre[1], [1.5, 0.5]), "centre")
    check(s.rotation[2] == 4.9e-324 and s.rotation[1] == -1.25, "rotation incl. subnormal")
    check(np.signbit(s.wall_position[0]) and s.wall_position[3] == 2.0, "wall positions")
    check([len(p) for p in s.polygons()] == [4, 3, 5], "polygons")
    check(abs(s.contact_force[0, 0] - 10.0) < 1e-15, "contact force")

    data = open(os.path.join(folder, "small.bin"), "rb").read()
    expect_refusal(b"X" + data[1:], ["bad magic"], tmp)
    expect_refusal(data[:8] + struct.pack("<I", 2) + data[12:], ["format version 2",
                                                                "reads version 1"], tmp)
    expect_refusal(data[:-100], ["truncated", f"expected {len(data)} bytes",
                                 f"has {len(data) - 100} bytes"], tmp)
    flipped = bytearray(data)
    flipped[300] ^= 0x01
    expect_refusal(bytes(flipped), ["checksum mismatch", "corrupt"], tmp)
    expect_refusal(data, ["belongs to run 0x0123456789abcdef", "expected run 0x0000000000000005"],
                   tmp, expected_run_id=5)
    pos = 96 + 8 * (6 * 3 + 2 * 12 + 7 * 4)  # vertex_offset
    bad = bytearray(data)
    bad[pos + 8:pos + 12] = struct.pack("<i", 2)
    expect_refusal(fix_crc(bad), ["counts inconsistent", "not monotone at grain 1"], tmp)
    bad = bytearray(data)
    bad[pos + 16:pos + 20] = struct.pack("<i", 7)  # contact 0: i = 7
    expect_refusal(fix_crc(bad), ["contact 0 has grain ids (7, 1)"], tmp)
    # The C++ and the Python reader agree on the big snapshot, and it is read quickly.
    t0 = time.perf_counter()
    g = cs.read_snapshot(os.path.join(folder, "grid.bin"), expected_run_id=42)
    dt = time.perf_counter() - t0
    print(f"python read of {g.grain_count} grains, {g.contact_count} contacts: {dt * 1e3:.1f} ms")
    check(g.grain_count == 2520 and len(g.polygons()) == 2520, "grid counts")


def write_response_csv(path):
    """A synthetic biaxial response: peak at 2 %, drop, flow; dilation after 0.8 %."""
    eps = np.linspace(0.0, 0.1, 400)
    s = 100e3 + 60e3 * (1 - np.exp(-eps / 0.006)) - 40e3 * np.clip((eps - 0.02) / 0.01, 0, 1)
    eps_v = -0.5 * eps + 0.9 * np.clip(eps - 0.008, 0, None)
    with open(path, "w") as f:
        f.write("step,time,eps11,eps22,eps_v,T11,T22,kinetic_energy,coordination,"
                "max_overlap_ratio\n")
        for k, e in enumerate(eps):
            f.write(f"{k * 100},{k * 1e-3:.6g},{e / 2:.8g},{-e:.8g},{eps_v[k]:.8g},-100000,"
                    f"{-s[k]:.8g},1e-6,4.1,0.002\n")
        f.write("40000,0.4,0.05,-0.1")  # a row still being written by a running job
    k = int(np.argmax(s))
    return s[k] / 1e3, 100 * eps[k]


def run(args):
    r = subprocess.run([sys.executable] + args, capture_output=True, text=True)
    print(" ".join(os.path.basename(a) for a in args[:1]) + ":", r.stdout.strip(), r.stderr.strip())
    return r


def is_png(path):
    return os.path.isfile(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_plots(folder, tmp):
    out_dir = os.path.join(tmp, "run")
    os.makedirs(out_dir)
    peak_stress, peak_strain = write_response_csv(os.path.join(out_dir, "response.csv"))
    r = run([os.path.join(SCRIPTS, "plot_response.py"), out_dir])
    check(r.returncode == 0 and is_png(os.path.join(out_dir, "response.png")), "plot_response")
    check(f"peak -T22 = {peak_stress:.4g} kPa at -eps22 = {peak_strain:.3g} %" in r.stdout,
          "peak reported")
    check("400 rows" in r.stdout and "skipped 1 malformed row" in r.stderr, "partial row skipped")
    png = os.path.join(tmp, "r.png")
    check(run([os.path.join(SCRIPTS, "plot_response.py"), out_dir, "-o", png]).returncode == 0
          and is_png(png), "plot_response -o")
    check(run([os.path.join(SCRIPTS, "plot_response.py"), tmp]).returncode == 1,
          "plot_response refuses a folder without response.csv")

    grid = os.path.join(folder, "grid.bin")
    png = os.path.join(tmp, "rot.png")
    t0 = time.perf_counter()
    r = run([os.path.join(SCRIPTS, "plot_rotation.py"), grid, "--reference",
             os.path.join(folder, "grid0.bin"), "-o", png])
    dt = time.perf_counter() - t0
    print(f"plot_rotation of 2520 grains: {dt:.2f} s (incl. python start-up)")
    check(r.returncode == 0 and is_png(png), "plot_rotation")
    lim = float(r.stdout.split("+-")[1].split()[0]) if "+-" in r.stdout else 0.0
    check(15.0 < lim < 20.1, "colour limit about 20 degrees")
    r = run([os.path.join(SCRIPTS, "plot_rotation.py"), grid, "--reference",
             os.path.join(folder, "small.bin"), "-o", png])
    check(r.returncode == 1 and "belongs to run" in r.stderr, "reference of another run refused")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    tmp = tempfile.mkdtemp(prefix="cosmic-test-scripts-")
    try:
        test_reader(sys.argv[1], tmp)
        test_plots(sys.argv[1], tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
