#!/usr/bin/python3
"""Independent check of fiberdem's VTK output (stdlib only: xml.etree, struct).

Runs `fiberdem run` on small scenes written here, then reads every .pvd and
.vtp it wrote with its own parser of the VTK XML PolyData format (inline
ASCII, or raw appended binary with UInt32/UInt64 block headers) and checks
them against hand-computed values and the run's own CSV files:

  floor ASCII|BINARY   one straight fiber settled on a flat floor: the floor's
                       contact forces in contacts_*.vtp sum to the fiber's
                       weight rho V g (V: sphero-cylinder, L tip to tip), and
                       so does the floor's normal force in walls_*.vtp; the
                       fiber polyline matches nodes.csv; the pvd index has no
                       duplicate time (the last snapshot is written once).
  bridge BINARY        a fiber resting across two parallel fibers on the floor
                       inside a cylinder: the two fiber-fiber contacts carry
                       the upper fiber's weight, the floor carries all three,
                       and every fiber-fiber contact of every snapshot equals
                       the contact_forces.csv row of that time (type, F_n,
                       F_t, static).
Usage: vtk_check.py FIBERDEM WORKDIR CASE [FORMAT]
"""
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

RHO, YOUNGS, R, L, NODES, G = 1157.5, 6.35e6, 1.2e-3, 0.06, 11, 9.81
# Settled state after 0.4 s with drag 50 1/s (velocities decay as e^-10) and
# contact damping: measured within 4e-6 of the static weight (2026-12-22);
# 1e-4 leaves room for a changed integrator, not for a wrong force (a
# missing contact or a force on the wrong element is > 10 %).
EQUILIBRIUM_RTOL = 1e-4
# contact_forces.csv is written with 6 significant digits, the .vtp with 9.
CSV_RTOL = 2e-5
# ASCII .vtp has 9 significant digits, nodes.csv 17.
ASCII_RTOL = 1e-8

FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


def close(a, b, rtol, atol=0.0):
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + atol


def fiber_weight():
    volume = math.pi * R * R * (L - 2 * R) + 4.0 / 3.0 * math.pi * R ** 3
    return RHO * volume * G


# ---------------------------------------------------------------- reader

TYPES = {"Float64": "d", "Float32": "f", "Int64": "q", "Int32": "i", "UInt8": "B",
         "UInt32": "I", "UInt64": "Q", "Int8": "b"}


def read_vtp(path):
    """Returns {"piece": attrs, "PointData"/"CellData": {name: (ncomp, values)},
    "Points": values, "cells": {kind: (connectivity, offsets)}}."""
    raw = open(path, "rb").read()
    at = raw.find(b"<AppendedData")
    blob = None
    if at >= 0:
        head = raw[:at] + b"</VTKFile>"
        m = re.match(rb'<AppendedData\s+encoding="(\w+)"\s*>\s*_', raw[at:])
        if not m or m.group(1) != b"raw":
            raise ValueError(f"{path}: only raw appended data is read here")
        blob = raw[at + m.end():]
    else:
        head = raw
    root = ET.fromstring(head)
    assert root.tag == "VTKFile" and root.get("type") == "PolyData", path
    order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    hdr = "Q" if root.get("header_type", "UInt32") == "UInt64" else "I"
    pieces = root.findall("PolyData/Piece")
    assert len(pieces) == 1, f"{path}: one piece expected"
    piece = pieces[0]

    def values(da):
        fmt = TYPES[da.get("type")]
        if da.get("format") == "ascii":
            text = (da.text or "").split()
            conv = float if fmt in "fd" else int
            return [conv(t) for t in text]
        if da.get("format") != "appended":
            raise ValueError(f"{path}: format {da.get('format')} not read here")
        off = int(da.get("offset"))
        (nbytes,) = struct.unpack_from(order + hdr, blob, off)
        start = off + struct.calcsize(hdr)
        size = struct.calcsize(fmt)
        assert nbytes % size == 0, f"{path}: {da.get('Name')}: {nbytes} bytes"
        return list(struct.unpack_from(f"{order}{nbytes // size}{fmt}", blob, start))

    out = {"piece": dict(piece.attrib), "PointData": {}, "CellData": {}, "cells": {}}
    for sec in ("PointData", "CellData"):
        for da in piece.findall(sec + "/DataArray"):
            out[sec][da.get("Name")] = (int(da.get("NumberOfComponents", "1")), values(da))
    out["Points"] = values(piece.find("Points/DataArray"))
    for kind in ("Verts", "Lines", "Strips", "Polys"):
        el = piece.find(kind)
        if el is None:
            continue
        arrays = {da.get("Name"): values(da) for da in el.findall("DataArray")}
        out["cells"][kind] = (arrays["connectivity"], arrays["offsets"])
    return out


def check_structure(path, d):
    """Counts and connectivity consistent with the Piece attributes."""
    p = d["piece"]
    npts = int(p["NumberOfPoints"])
    ok = len(d["Points"]) == 3 * npts
    ncells = 0
    for kind, (conn, offs) in d["cells"].items():
        n = int(p.get("NumberOf" + kind, "0"))
        ncells += n
        ok &= len(offs) == n
        ok &= all(b > a for a, b in zip([0] + offs, offs))
        ok &= (offs[-1] if offs else 0) == len(conn)
        ok &= all(0 <= c < npts for c in conn)
    for name, (nc, v) in d["PointData"].items():
        ok &= len(v) == nc * npts
    for name, (nc, v) in d["CellData"].items():
        ok &= len(v) == nc * ncells
    check(ok, f"{os.path.basename(path)}: counts, offsets and connectivity consistent")
    return npts, ncells


def read_pvd(path):
    root = ET.parse(path).getroot()
    return [(float(ds.get("timestep")), ds.get("file")) for ds in root.iter("DataSet")]


def check_series(out, stem, expected_times):
    entries = read_pvd(os.path.join(out, stem + ".pvd"))
    times = [t for t, _ in entries]
    check(all(b > a for a, b in zip(times, times[1:])),
          f"{stem}.pvd: times strictly increasing (no snapshot written twice): {times}")
    check(len(times) == len(expected_times) and all(close(a, b, 1e-9, 1e-12) for a, b in zip(times, expected_times)),
          f"{stem}.pvd: {len(times)} snapshots at the expected times ({len(expected_times)})")
    files = sorted(f for f in os.listdir(out) if re.fullmatch(stem + r"_\d{6}\.vtp", f))
    check(files == sorted(f for _, f in entries), f"{stem}.pvd lists every {stem}_*.vtp once")
    return entries


# ---------------------------------------------------------------- scenes

def scene(fmt, fibers, cylinder, extra_output=""):
    s = f"""title = "vtk check"
[simulation]
dt = 1.0e-5
duration = 0.4
gravity = [0, 0, -9.81]
global_damping = 50.0

[output]
interval = 0.05
vtk_interval = 0.05
vtk_format = "{fmt}"
vtk_contacts = true
{extra_output}
[[materials]]
name = "cord"
density = {RHO}
youngs = {YOUNGS}
poisson = 0.3
bond_damping = 0.0335
contact_damping = 0.016

[contact]
fiber_fiber = true
mu_ff = 1.4
mu_fw = 0.6

[[walls]]
name = "floor"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
youngs = 3.2e9
"""
    if cylinder:
        s += """
[[walls]]
name = "container"
type = "cylinder"
point = [0, 0, 0]
axis = [0, 0, 1]
radius = 0.04
youngs = 3.2e9
"""
    for start, direction in fibers:
        s += f"""
[[fibers]]
material = "cord"
start = [{start[0]!r}, {start[1]!r}, {start[2]!r}]
direction = [{direction[0]}, {direction[1]}, {direction[2]}]
length = {L}
radius = {R}
nodes = {NODES}
"""
    return s


def run(exe, work, name, text):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    path = os.path.join(d, "scene.toml")
    open(path, "w").write(text)
    out = os.path.join(d, "out")
    r = subprocess.run([exe, "run", path, "--out", out, "--threads", "1"], capture_output=True, text=True)
    print(r.stdout.strip())
    check(r.returncode == 0, f"{name}: fiberdem run exit code {r.returncode} ({r.stderr.strip()[-300:]})")
    if r.returncode != 0:
        sys.exit(1)
    return out


def vec(arr, i):
    return arr[3 * i: 3 * i + 3]


def last(out, stem):
    entries = read_pvd(os.path.join(out, stem + ".pvd"))
    path = os.path.join(out, entries[-1][1])
    d = read_vtp(path)
    check_structure(path, d)
    return d


EXPECTED_TIMES = [0.05 * k for k in range(9)]  # 0 ... 0.4 s, the end exactly on a due step


def case_floor(exe, work, fmt):
    out = run(exe, work, "floor_" + fmt, scene(fmt, [((-L / 2, 0.0, R + 5e-5), (1, 0, 0))], cylinder=False))
    for stem in ("fibers", "walls", "contacts"):
        for _, f in check_series(out, stem, EXPECTED_TIMES):
            check_structure(os.path.join(out, f), read_vtp(os.path.join(out, f)))
    # Fibers: one polyline through the 11 nodes, at nodes.csv's positions.
    fib = last(out, "fibers")
    conn, offs = fib["cells"]["Lines"]
    check(conn == list(range(NODES)) and offs == [NODES], "fibers: one polyline 0..10")
    check(all(close(r, R, 1e-12) for r in fib["PointData"]["radius"][1]), "fibers: radius point data = r")
    rows = [l.split(",") for l in open(os.path.join(out, "nodes.csv")).read().split("\n")[1:] if l]
    tol = ASCII_RTOL if fmt == "ascii" else 1e-15
    check(all(close(float(rw[2 + c]), fib["Points"][3 * i + c], tol, 1e-12)
              for i, rw in enumerate(rows) for c in range(3)), "fibers: points = nodes.csv (final state)")
    # Walls: the floor as one square (no cylinder in this scene) at z = 0.
    walls = last(out, "walls")
    check(int(walls["piece"]["NumberOfPolys"]) == 1 and int(walls["piece"]["NumberOfPoints"]) == 4,
          "walls: the floor is one quad")
    check(all(abs(walls["Points"][3 * i + 2]) < 1e-15 for i in range(4)), "walls: floor quad at z = 0")
    w = fiber_weight()
    fn_floor = walls["CellData"]["normal_force_N"][1][0]
    check(close(fn_floor, w, EQUILIBRIUM_RTOL), f"walls: floor normal force {fn_floor:.8g} N = weight {w:.8g} N")
    # Contacts: every one on the floor; their vertical forces sum to the weight.
    c = last(out, "contacts")
    n = int(c["piece"]["NumberOfPoints"])
    pd = c["PointData"]
    check(n >= 2 and all(x == 0 for x in pd["wall"][1]), f"contacts: {n} floor contacts")
    fz = sum(vec(pd["force_N"][1], i)[2] for i in range(n))
    check(close(fz, w, EQUILIBRIUM_RTOL), f"contacts: sum of F_z {fz:.8g} N = weight {w:.8g} N")
    fn = sum(pd["normal_force_N"][1])
    check(close(fn, w, EQUILIBRIUM_RTOL), f"contacts: sum of F_n {fn:.8g} N = weight {w:.8g} N")
    check(all(vec(pd["normal"][1], i) == [0.0, 0.0, 1.0] for i in range(n)), "contacts: floor normal +z")


def case_bridge(exe, work, fmt):
    # Two fibers along x on the floor at y = -/+15 mm, one along y across them.
    fibers = [((-L / 2, -0.015, R + 5e-5), (1, 0, 0)), ((-L / 2, 0.015, R + 5e-5), (1, 0, 0)),
              ((0.0, -L / 2, 3 * R + 1e-4), (0, 1, 0))]
    extra = "force_sample_interval = 0.05\nforce_sample_phi_min = 0.0\nforce_sample_phi_max = 1.0\n"
    out = run(exe, work, "bridge_" + fmt, scene(fmt, fibers, cylinder=True, extra_output=extra))
    entries = check_series(out, "contacts", EXPECTED_TIMES)
    check_series(out, "walls", EXPECTED_TIMES)
    walls = last(out, "walls")
    polys = int(walls["piece"]["NumberOfPolys"])
    check(polys == 1 + 48, f"walls: floor disc + 48 cylinder quads ({polys})")
    floor_pts = walls["cells"]["Polys"][1][0]
    check(all(close(math.hypot(walls["Points"][3 * i], walls["Points"][3 * i + 1]), 0.04, ASCII_RTOL)
              for i in range(floor_pts)), "walls: floor disc has the container's radius")
    w = fiber_weight()
    c = last(out, "contacts")
    pd = c["PointData"]
    n = int(c["piece"]["NumberOfPoints"])
    ff = [i for i in range(n) if pd["wall"][1][i] < 0]
    floor = [i for i in range(n) if pd["wall"][1][i] == 0]
    check(len(ff) == 2, f"contacts: two fiber-fiber contacts ({len(ff)})")
    check(all(pd["type"][1][i] == 3 for i in ff), "contacts: fiber-fiber contacts are cylinder_skewed (3)")
    fz_ff = sum(abs(vec(pd["force_N"][1], i)[2]) for i in ff)
    check(close(fz_ff, w, EQUILIBRIUM_RTOL), f"contacts: fiber-fiber |F_z| sum {fz_ff:.8g} N = upper fiber's weight {w:.8g} N")
    fz_floor = sum(vec(pd["force_N"][1], i)[2] for i in floor)
    check(close(fz_floor, 3 * w, EQUILIBRIUM_RTOL), f"contacts: floor F_z sum {fz_floor:.8g} N = 3 weights {3 * w:.8g} N")
    for i in ff:
        f, nrm = vec(pd["force_N"][1], i), vec(pd["normal"][1], i)
        along = sum(a * b for a, b in zip(f, nrm))
        check(close(along, pd["normal_force_N"][1][i], 1e-6), f"contacts: force . normal = F_n ({along:.6g})")
    # Every snapshot's fiber-fiber contacts = contact_forces.csv at that time.
    rows = {}
    for line in open(os.path.join(out, "contact_forces.csv")).read().split("\n")[1:]:
        if line:
            t, _, typ, fn, ft, st = line.split(",")
            rows.setdefault(float(t), []).append((int(typ), float(fn), float(ft), int(st)))
    matched = 0
    for t, f in entries:
        key = [k for k in rows if close(k, t, 1e-5)]
        if not key:
            continue
        d = read_vtp(os.path.join(out, f))
        p = d["PointData"]
        mine = sorted((p["type"][1][i], p["normal_force_N"][1][i], p["tangential_force_N"][1][i], p["sticking"][1][i])
                      for i in range(int(d["piece"]["NumberOfPoints"])) if p["wall"][1][i] < 0)
        theirs = sorted(rows[key[0]])
        same = len(mine) == len(theirs) and all(
            a[0] == b[0] and a[3] == b[3] and close(a[1], b[1], CSV_RTOL, 1e-12) and close(a[2], b[2], CSV_RTOL, 1e-12)
            for a, b in zip(mine, theirs))
        check(same, f"contacts at t = {t:g}: {len(mine)} fiber-fiber contacts = contact_forces.csv")
        matched += 1
    check(matched >= 7, f"{matched} snapshots compared with contact_forces.csv")


def main():
    exe, work, case = sys.argv[1], sys.argv[2], sys.argv[3]
    fmt = sys.argv[4] if len(sys.argv) > 4 else "ascii"
    os.makedirs(work, exist_ok=True)
    {"floor": case_floor, "bridge": case_bridge}[case](exe, work, fmt)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
