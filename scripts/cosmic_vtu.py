#!/usr/bin/python3
"""Reads the ParaView output of the macro and FE2 apps (deal.II's DataOut): .pvtu and their .vtu
pieces, VTK XML UnstructuredGrid with binary DataArrays compressed by vtkZLibDataCompressor
(UInt32 headers), or uncompressed binary, or ASCII.

read_pvtu(path) -> Grid with
  points      (n, 3) float array (pieces concatenated; shared vertices repeat per cell)
  cells       list of int arrays, the vertices of each cell (into points)
  point_data  dict name -> (n,) or (n, k) float array
Usage as a script: cosmic_vtu.py file.pvtu  (prints the arrays and their ranges).
"""

import base64
import os
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

import numpy as np

_TYPES = {"Float32": "<f4", "Float64": "<f8", "Int32": "<i4", "Int64": "<i8", "UInt8": "<u1",
          "UInt32": "<u4", "UInt64": "<u8", "Int8": "<i1"}


class VtuError(ValueError):
    pass


class Grid:
    def __init__(self):
        self.points = np.zeros((0, 3))
        self.cells = []
        self.point_data = {}


def _decode_binary(text, compressed, path):
    text = "".join(text.split())
    if not compressed:
        raw = base64.b64decode(text)
        (size,) = struct.unpack("<I", raw[:4])
        return raw[4:4 + size]
    # Header: number of blocks, block size, last block size, compressed sizes; base64 on its own.
    first = base64.b64decode(text[:8])
    (blocks,) = struct.unpack("<I", first[:4])
    header_bytes = 4 * (3 + blocks)
    header_chars = 4 * ((header_bytes + 2) // 3)
    header = struct.unpack(f"<{3 + blocks}I", base64.b64decode(text[:header_chars])[:header_bytes])
    data = base64.b64decode(text[header_chars:])
    out, at = [], 0
    for size in header[3:]:
        out.append(zlib.decompress(data[at:at + size]))
        at += size
    if at != len(data):
        raise VtuError(f"{path}: compressed sizes do not add up ({at} of {len(data)} bytes)")
    return b"".join(out)


def _array(node, compressed, path):
    dtype = _TYPES.get(node.get("type"))
    if dtype is None:
        raise VtuError(f"{path}: DataArray '{node.get('Name')}' of type {node.get('type')}")
    fmt = node.get("format", "ascii")
    if fmt == "ascii":
        values = np.array((node.text or "").split(), dtype=dtype)
    elif fmt == "binary":
        values = np.frombuffer(_decode_binary(node.text or "", compressed, path), dtype=dtype)
    else:
        raise VtuError(f"{path}: DataArray format '{fmt}' is not read")
    k = int(node.get("NumberOfComponents", "1"))
    return values.reshape(-1, k) if k > 1 else values


def read_vtu(path):
    root = ET.parse(path).getroot()
    if root.get("header_type", "UInt32") != "UInt32":
        raise VtuError(f"{path}: header_type {root.get('header_type')} is not read")
    compressed = root.get("compressor") == "vtkZLibDataCompressor"
    g = Grid()
    for piece in root.iter("Piece"):
        pts = _array(piece.find("Points/DataArray"), compressed, path).astype(float)
        base = len(g.points)
        arrays = {a.get("Name"): a for a in piece.find("Cells").iter("DataArray")}
        conn = _array(arrays["connectivity"], compressed, path).astype(int)
        offsets = _array(arrays["offsets"], compressed, path).astype(int)
        start = 0
        for end in offsets:
            g.cells.append(conn[start:end] + base)
            start = end
        g.points = np.vstack([g.points, pts])
        pd = piece.find("PointData")
        for a in (pd.iter("DataArray") if pd is not None else []):
            v = _array(a, compressed, path).astype(float)
            if len(v) != len(pts):
                raise VtuError(f"{path}: '{a.get('Name')}' has {len(v)} values for {len(pts)} points")
            g.point_data[a.get("Name")] = (np.concatenate([g.point_data[a.get("Name")], v])
                                           if a.get("Name") in g.point_data and base else v)
    return g


def read_pvtu(path):
    """All pieces of a .pvtu (or a single .vtu) as one Grid."""
    if path.endswith(".vtu"):
        return read_vtu(path)
    root = ET.parse(path).getroot()
    folder = os.path.dirname(path)
    out = Grid()
    for piece in root.iter("Piece"):
        g = read_vtu(os.path.join(folder, piece.get("Source")))
        base = len(out.points)
        out.points = np.vstack([out.points, g.points])
        out.cells += [c + base for c in g.cells]
        for name, v in g.point_data.items():
            out.point_data[name] = np.concatenate([out.point_data[name], v]) if base else v
    if not out.cells:
        raise VtuError(f"{path}: no pieces")
    return out


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 1
    g = read_pvtu(argv[1])
    print(f"{len(g.points)} points, {len(g.cells)} cells")
    for name, v in g.point_data.items():
        print(f"  {name:16s} {v.shape}  [{np.min(v):.4g}, {np.max(v):.4g}]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
