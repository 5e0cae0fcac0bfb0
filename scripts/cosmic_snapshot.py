#!/usr/bin/python3
"""Reader of cosmic's binary contact-network snapshots (format version 1).

The layout is documented in docs/snapshot-format.md and micro/include/cosmic/micro/snapshot_io.h.
Usage:

    from cosmic_snapshot import read_snapshot
    s = read_snapshot("snapshot_000100.bin")            # or read_snapshot(path, expected_run_id=...)
    s.centre        # (N, 2) float64 [m]
    s.polygons()    # list of (n_g, 2) vertex arrays, one per grain

Run as a script to print a summary: python3 cosmic_snapshot.py file.bin
"""

import struct
import sys
import zlib
from dataclasses import dataclass, field

import numpy as np

MAGIC = b"COSMICSN"
END_MARKER = b"SNAP_END"
FORMAT_VERSION = 1
HEADER_BYTES = 96
TRAILER_BYTES = 12
_MAX_COUNT = 0x7FFFFFFF


class SnapshotError(ValueError):
    """A file that is not a valid snapshot (the message names the file and the problem)."""


@dataclass
class Snapshot:
    """One contact-network snapshot. Units SI; rotations CCW positive [rad]."""

    run_id: int
    step: int
    time: float
    wall_position: np.ndarray  # (4,) x left, x right, y bottom, y top [m]
    centre: np.ndarray  # (N, 2) [m]
    rotation: np.ndarray  # (N,) accumulated [rad]
    velocity: np.ndarray  # (N, 2) [m/s]
    angular_velocity: np.ndarray  # (N,) [rad/s]
    vertex_offset: np.ndarray  # (N+1,) int32
    vertices: np.ndarray  # (V, 2) [m]
    contact_i: np.ndarray  # (C,) int32
    contact_j: np.ndarray  # (C,) int32; -1 - w for wall w
    contact_point: np.ndarray  # (C, 2) [m]
    contact_normal: np.ndarray  # (C, 2) unit, from i towards j
    contact_force: np.ndarray  # (C, 2) force on j [N/m]
    contact_overlap_area: np.ndarray  # (C,) [m^2]
    path: str = field(default="")

    @property
    def grain_count(self):
        return len(self.centre)

    @property
    def contact_count(self):
        return len(self.contact_i)

    @property
    def is_wall(self):
        return self.contact_j < 0

    def polygons(self):
        """The vertex array (n_g, 2) of every grain, as a list (views into self.vertices)."""
        return np.split(self.vertices, self.vertex_offset[1:-1])


def expected_size(n, v, c):
    ints = n + 1 + 2 * c
    return HEADER_BYTES + 8 * (6 * n + 2 * v + 7 * c) + 4 * ints + (ints % 2) * 4 + TRAILER_BYTES


def _refuse(path, what):
    raise SnapshotError(f"cannot read snapshot '{path}': {what}")


def decode_snapshot(data, path="<bytes>", expected_run_id=None):
    """Decodes a file image (bytes); same checks and messages as the C++ reader."""
    size = len(data)
    if size < 8 or data[:8] != MAGIC:
        _refuse(path, 'not a cosmic contact-network snapshot (bad magic, expected "COSMICSN")')
    if size < HEADER_BYTES:
        _refuse(path, f"truncated: expected at least {HEADER_BYTES} bytes of header, "
                f"file has {size} bytes")
    (version,) = struct.unpack_from("<I", data, 8)
    if version != FORMAT_VERSION:
        _refuse(path, f"snapshot format version {version}, this build reads version "
                f"{FORMAT_VERSION}")
    run_id, step, time, n, v, c = struct.unpack_from("<QqdQQQ", data, 16)
    if max(n, v, c) > _MAX_COUNT:
        _refuse(path, f"counts inconsistent: header says {n} grains, {v} vertices, "
                f"{c} contacts (corrupt header?)")
    expected = expected_size(n, v, c)
    if size != expected:
        kind = "truncated" if size < expected else "size mismatch (trailing data)"
        _refuse(path, f"{kind}: expected {expected} bytes for {n} grains, {v} vertices, "
                f"{c} contacts, file has {size} bytes")
    if data[size - TRAILER_BYTES:size - 4] != END_MARKER:
        _refuse(path, 'corrupt: end marker "SNAP_END" missing')
    (stored,) = struct.unpack_from("<I", data, size - 4)
    computed = zlib.crc32(memoryview(data)[:size - 4]) & 0xFFFFFFFF
    if stored != computed:
        _refuse(path, f"checksum mismatch (stored 0x{stored:08x}, computed 0x{computed:08x}): "
                "the file is corrupt")
    if expected_run_id is not None and expected_run_id != run_id:
        _refuse(path, f"snapshot belongs to run 0x{run_id:016x}, expected run "
                f"0x{expected_run_id:016x}")

    pos = 64
    arrays = {}

    def take(name, dtype, count, shape):
        nonlocal pos
        a = np.frombuffer(data, dtype=dtype, count=count, offset=pos)
        pos += a.nbytes
        arrays[name] = a.reshape(shape).copy()

    f8, i4 = np.dtype("<f8"), np.dtype("<i4")
    take("wall_position", f8, 4, (4,))
    take("centre", f8, 2 * n, (n, 2))
    take("rotation", f8, n, (n,))
    take("velocity", f8, 2 * n, (n, 2))
    take("angular_velocity", f8, n, (n,))
    take("vertices", f8, 2 * v, (v, 2))
    take("contact_point", f8, 2 * c, (c, 2))
    take("contact_normal", f8, 2 * c, (c, 2))
    take("contact_force", f8, 2 * c, (c, 2))
    take("contact_overlap_area", f8, c, (c,))
    take("vertex_offset", i4, n + 1, (n + 1,))
    take("contact_i", i4, c, (c,))
    take("contact_j", i4, c, (c,))
    s = Snapshot(run_id=run_id, step=step, time=time, path=str(path), **arrays)
    error = consistency_error(s)
    if error:
        _refuse(path, error)
    return s


def consistency_error(s):
    """Empty string if the offsets and contact ids are consistent, else what is wrong."""
    off, n, v = s.vertex_offset, s.grain_count, len(s.vertices)
    if off[0] != 0:
        return f"counts inconsistent: vertex_offset[0] is {off[0]}, expected 0"
    bad = np.nonzero(np.diff(off) < 0)[0]
    if bad.size:
        g = int(bad[0])
        return (f"counts inconsistent: vertex_offset not monotone at grain {g} "
                f"({off[g]} then {off[g + 1]})")
    if off[-1] != v:
        return f"counts inconsistent: last vertex_offset is {off[-1]} but there are {v} vertices"
    i, j = s.contact_i, s.contact_j
    ok = (i >= 0) & (i < n) & (((j >= 0) & (j < n) & (j != i)) | ((j < 0) & (j >= -4)))
    bad = np.nonzero(~ok)[0]
    if bad.size:
        k = int(bad[0])
        return (f"counts inconsistent: contact {k} has grain ids ({i[k]}, {j[k]}) out of range "
                f"for {n} grains (j may be -1..-4 for a wall)")
    return ""


def read_snapshot(path, expected_run_id=None):
    """Reads and checks a snapshot file; raises SnapshotError (or OSError) if it is not valid."""
    with open(path, "rb") as f:
        data = f.read()
    return decode_snapshot(data, path, expected_run_id)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    for path in argv[1:]:
        try:
            s = read_snapshot(path)
        except (SnapshotError, OSError) as e:
            print(e, file=sys.stderr)
            return 1
        print(f"{path}: run 0x{s.run_id:016x}, step {s.step}, time {s.time:.6g} s, "
              f"{s.grain_count} grains, {len(s.vertices)} vertices, {s.contact_count} contacts "
              f"({int(s.is_wall.sum())} with walls)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
