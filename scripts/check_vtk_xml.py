#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checks VTK XML files as a reader would see them: well-formed XML (Python's own parser), and
for a RectilinearGrid (.vtr) or PolyData (.vtp) every data array as long as the cells, points
and coordinates it belongs to, every value a finite number, the polygons' point indices valid.

    python3 scripts/check_vtk_xml.py FILE...      # exit status 1 and one line per problem
"""
import math
import sys
import xml.etree.ElementTree as ET


def values(array):
    return [float(x) for x in (array.text or "").split()]


def check_arrays(path, parent, count, what, problems):
    if parent is None:
        return
    for a in parent.findall("DataArray"):
        v = values(a)
        n = count * int(a.get("NumberOfComponents", "1"))
        if len(v) != n:
            problems.append(f"{path}: {what} array {a.get('Name')}: {len(v)} values, expected {n}")
        if any(not math.isfinite(x) for x in v):
            problems.append(f"{path}: {what} array {a.get('Name')}: a value that is not finite")


def check(path):
    problems = []
    root = ET.parse(path).getroot()
    kind = root.get("type")
    if root.tag != "VTKFile" or kind not in ("RectilinearGrid", "PolyData"):
        return [f"{path}: not a VTK XML RectilinearGrid or PolyData file"]
    piece = root.find(f"{kind}/Piece")
    if piece is None:
        return [f"{path}: no Piece"]
    if kind == "RectilinearGrid":
        e = [int(x) for x in piece.get("Extent").split()]
        nodes = [e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1]
        cells = (nodes[0] - 1) * (nodes[1] - 1) * (nodes[2] - 1)
        coords = piece.find("Coordinates").findall("DataArray")
        if len(coords) != 3:
            problems.append(f"{path}: {len(coords)} coordinate arrays, expected 3")
        for a, n in zip(coords, nodes):
            v = values(a)
            if len(v) != n or any(b <= a_ for a_, b in zip(v, v[1:])):
                problems.append(f"{path}: coordinates {a.get('Name')}: not {n} rising values")
        check_arrays(path, piece.find("CellData"), cells, "cell", problems)
    else:
        points = int(piece.get("NumberOfPoints"))
        polys = int(piece.get("NumberOfPolys"))
        check_arrays(path, piece.find("Points"), points, "point", problems)
        arrays = {a.get("Name"): values(a) for a in piece.find("Polys").findall("DataArray")}
        offsets, conn = arrays.get("offsets", []), arrays.get("connectivity", [])
        if len(offsets) != polys or (offsets and offsets[-1] != len(conn)):
            problems.append(f"{path}: offsets do not match {polys} polygons")
        if any(c < 0 or c >= points for c in conn):
            problems.append(f"{path}: a polygon names a point that is not there")
        check_arrays(path, piece.find("CellData"), polys, "cell", problems)
    return problems


if __name__ == "__main__":
    found = []
    for f in sys.argv[1:]:
        try:
            found += check(f)
        except (ET.ParseError, OSError, ValueError, AttributeError) as e:
            found.append(f"{f}: {e}")
    for p in found:
        print(p)
    sys.exit(1 if found else 0)
