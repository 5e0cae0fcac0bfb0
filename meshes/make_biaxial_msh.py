#!/usr/bin/env python3
"""Writes biaxial.msh (gmsh 2.2 ASCII) equivalent to biaxial.geo, for machines without gmsh.

Interior nodes are displaced by a fixed pseudo-random amount (seeded) so the mesh is not a
tensor-product grid; boundary nodes stay on the rectangle. Usage: make_biaxial_msh.py [out]
"""
import random
import sys

W, H, NX, NY = 1.0, 2.0, 8, 16
rng = random.Random(4)
out = sys.argv[1] if len(sys.argv) > 1 else "biaxial.msh"
hx, hy = W / NX, H / NY


def node_id(i, j):
    return j * (NX + 1) + i + 1


nodes = []
for j in range(NY + 1):
    for i in range(NX + 1):
        x, y = i * hx, j * hy
        if 0 < i < NX and 0 < j < NY:
            x += 0.2 * hx * (2 * rng.random() - 1)
            y += 0.2 * hy * (2 * rng.random() - 1)
        nodes.append((node_id(i, j), x, y))

elements = []
# Boundary lines: physical tags bottom 3, right 2, top 4, left 1 (informative only).
for i in range(NX):
    elements.append((1, 3, [node_id(i, 0), node_id(i + 1, 0)]))
    elements.append((1, 4, [node_id(i + 1, NY), node_id(i, NY)]))
for j in range(NY):
    elements.append((1, 2, [node_id(NX, j), node_id(NX, j + 1)]))
    elements.append((1, 1, [node_id(0, j + 1), node_id(0, j)]))
for j in range(NY):
    for i in range(NX):  # counter-clockwise quadrilaterals
        elements.append((3, 1, [node_id(i, j), node_id(i + 1, j), node_id(i + 1, j + 1),
                                node_id(i, j + 1)]))

with open(out, "w") as f:
    f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(nodes))
    for n, x, y in nodes:
        f.write("%d %.12g %.12g 0\n" % (n, x, y))
    f.write("$EndNodes\n$Elements\n%d\n" % len(elements))
    for k, (etype, tag, conn) in enumerate(elements, 1):
        f.write("%d %d 2 %d %d %s\n" % (k, etype, tag, tag, " ".join(map(str, conn))))
    f.write("$EndElements\n")
