"""Checks the ParaView output of falling_cable (include/aancf/io/vtk.hpp): runs the program with
--vtk-every, then parses OUT/vtk/cable.pvd and every .vtp it names with the standard library's XML
parser and fails unless

- the collection lists FRAMES files at strictly increasing times 0, DT, 2 DT, ... (to 1e-9 s),
- each .vtp is a PolyData piece whose declared point count matches its coordinates, s and curvature
  arrays, whose single line visits every point in order, whose vertices (the element nodes) are valid
  point indices including the first and last point, and whose first point is the clamped root (0, 0).

usage: check_vtk.py PROGRAM OUT FRAMES DT [program options...]
"""
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET


def fail(message):
    print("check_vtk.py: " + message, file=sys.stderr)
    sys.exit(1)


def numbers(element, kind=float):
    return [kind(v) for v in (element.text or "").split()]


def main(argv):
    program, out, frames, dt = argv[1], argv[2], int(argv[3]), float(argv[4])
    shutil.rmtree(out, ignore_errors=True)
    run = subprocess.run([program, *argv[5:], "--vtk-every", repr(dt), "--out", out], capture_output=True, text=True)
    if run.returncode != 0:
        fail("falling_cable failed (%d): %s" % (run.returncode, run.stderr))
    collection = ET.parse(os.path.join(out, "vtk", "cable.pvd")).getroot()
    datasets = collection.findall("./Collection/DataSet")
    if len(datasets) != frames:
        fail("cable.pvd lists %d files, expected %d" % (len(datasets), frames))
    for k, dataset in enumerate(datasets):
        t = float(dataset.get("timestep"))
        if abs(t - k * dt) > 1e-9:
            fail("frame %d is at t = %r, expected %r" % (k, t, k * dt))
        piece = ET.parse(os.path.join(out, "vtk", dataset.get("file"))).getroot().find("./PolyData/Piece")
        n = int(piece.get("NumberOfPoints"))
        points = numbers(piece.find("./Points/DataArray"))
        if len(points) != 3 * n:
            fail("%s: %d coordinates for %d points" % (dataset.get("file"), len(points), n))
        arrays = {a.get("Name"): numbers(a) for a in piece.findall("./PointData/DataArray")}
        for name in ("s", "curvature"):
            if len(arrays.get(name, [])) != n or not all(math.isfinite(v) for v in arrays[name]):
                fail("%s: point data %s is missing, of the wrong length or not finite" % (dataset.get("file"), name))
        if any(b <= a for a, b in zip(arrays["s"], arrays["s"][1:])):
            fail("%s: s is not strictly increasing along the line" % dataset.get("file"))
        line = {a.get("Name"): numbers(a, int) for a in piece.findall("./Lines/DataArray")}
        if line.get("connectivity") != list(range(n)) or line.get("offsets") != [n]:
            fail("%s: the line does not visit the %d points in order" % (dataset.get("file"), n))
        verts = {a.get("Name"): numbers(a, int) for a in piece.findall("./Verts/DataArray")}
        nodes = verts.get("connectivity", [])
        if len(nodes) != int(piece.get("NumberOfVerts")) or verts.get("offsets") != list(range(1, len(nodes) + 1)):
            fail("%s: vertex arrays are inconsistent" % dataset.get("file"))
        if not nodes or nodes[0] != 0 or nodes[-1] != n - 1 or any(not 0 <= v < n for v in nodes):
            fail("%s: element nodes %s are not valid point indices from the root to the tip" % (dataset.get("file"), nodes))
        if max(abs(points[0]), abs(points[1])) > 1e-9:
            fail("%s: the first point (%g, %g) is not the clamped root" % (dataset.get("file"), points[0], points[1]))
    print("check_vtk.py: %d frames are consistent" % frames)


if __name__ == "__main__":
    main(sys.argv)
