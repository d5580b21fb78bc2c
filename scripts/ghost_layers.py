#!/usr/bin/python3
"""Ghost-layer counts of a fiber bed for the DEM decomposition note (docs/scaling.md).

Reads a run's nodes.csv (fiber,node,x,y,z; consecutive nodes of a fiber are
joined by an element) and counts, for candidate cut planes through the bed,
the nodes one side must send the other each step:

  - ownership by position: a node belongs to the side its position is on;
  - a side needs the other side's nodes of every element that comes within
    the ghost width d of the plane (the plane-distance bound a slab
    criterion would use; it is conservative against the exact
    segment-segment distance).

Two widths: d = r_c (contact cutoff: axis distance 2r plus the Verlet skin;
enough when each pair is evaluated once, by the owner of one element, and
forces go back), and d = l_b + r_c (each rank evaluates every pair and bond
that loads one of its nodes, so a node's whole neighbourhood of elements
and their partners is local: no force goes back).

Prints one line per plane and per width (ghost nodes summed over both
directions, the cut area, ghost nodes per m^2 per direction), then the
element density, and, with --ranks, the counts for the decompositions
2 (x = 0), 4 (x = 0, y = 0) and 8 (x = 0, y = 0, z = mid-height) measured on
the bed itself. --json writes everything for the table in docs/scaling.md.

  /usr/bin/python3 scripts/ghost_layers.py out/bench/bed_densify/nodes.csv \
      --radius 0.0012 --container-radius 0.040 --ranks
"""
import argparse
import json
import math
import sys

import numpy as np


def read_nodes(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    for k in ("fiber", "node", "x", "y", "z"):
        if k not in data.dtype.names:
            sys.exit(f"{path}: no column '{k}' (expected fiber,node,x,y,z)")
    order = np.lexsort((data["node"], data["fiber"]))
    data = data[order]
    pos = np.column_stack([data["x"], data["y"], data["z"]])
    fiber = data["fiber"].astype(np.int64)
    # Element k joins node k and k+1 of the same fiber.
    same = fiber[1:] == fiber[:-1]
    a = np.nonzero(same)[0]
    return pos, a, a + 1


def ghosts_across(pos, e0, e1, normal, offset, d):
    """Nodes sent across the plane n.x = offset, both directions, for width d."""
    s = pos @ normal - offset
    s0, s1 = s[e0], s[e1]
    sent = np.zeros(len(pos), dtype=bool)
    # To the + side: - nodes of elements reaching above -d.
    near_minus = np.maximum(s0, s1) > -d
    for idx, si in ((e0, s0), (e1, s1)):
        sel = near_minus & (si < 0)
        sent[idx[sel]] = True
    # To the - side: + nodes of elements reaching below +d.
    near_plus = np.minimum(s0, s1) < d
    for idx, si in ((e0, s0), (e1, s1)):
        sel = near_plus & (si >= 0)
        sent[idx[sel]] = True
    return int(sent.sum())


def ghosts_for_boxes(pos, e0, e1, owner, d_planes):
    """Per rank, the number of foreign nodes it needs: nodes of elements whose
    ranks-coordinates are within d of its box (boxes from axis-aligned cuts)."""
    nranks = owner.max() + 1
    need = np.zeros(nranks, dtype=np.int64)
    lo, hi = d_planes
    for r in range(nranks):
        # Elements within d of box r: per axis, the segment's interval
        # overlaps the box interval widened by d.
        ok = np.ones(len(e0), dtype=bool)
        for ax in range(3):
            a, b = pos[e0, ax], pos[e1, ax]
            emin, emax = np.minimum(a, b), np.maximum(a, b)
            ok &= (emax > lo[r][ax]) & (emin < hi[r][ax])
        nodes = np.unique(np.concatenate([e0[ok], e1[ok]]))
        need[r] = int((owner[nodes] != r).sum())
    return need


# Bytes per ghost node per step: position, velocity and angular velocity as
# doubles (what a contact and a bond evaluation read of a node); the ids go
# only when the ghost list is rebuilt.
BYTES_PER_GHOST_NODE = 9 * 8


def grid_of(p):
    """p = 2^k ranks as a px x py x pz grid, splitting the longest side first."""
    dims = [1, 1, 1]
    while dims[0] * dims[1] * dims[2] < p:
        i = dims.index(min(dims))
        dims[i] *= 2
    return dims


def model(out, nodes_per_element):
    """Ghost nodes per rank for a cube-shaped bed of this density, cut into a
    grid of boxes; a box sends each neighbour the nodes within the effective
    width w = sigma / n of their common face (edges and corners included by
    widening the box on every side that has a neighbour)."""
    n_node = out["elements_per_m3"] * nodes_per_element
    print(f"\nmodel: cube-shaped beds at this density ({n_node:.4g} nodes/m^3), "
          f"{BYTES_PER_GHOST_NODE} B per ghost node per step")
    out["model"] = []
    for wname in ("r_c", "l_b + r_c"):
        sig = [p["per_m2_per_side"] for p in out["planes"] if p["width"] == wname]
        w = float(np.mean(sig)) / n_node
        print(f"width {wname}: effective slab width w = sigma / n = {w * 1e3:.2f} mm "
              f"(sigma = {np.mean(sig):.4g} ghost nodes per m^2 per side, mean of the planes)")
        print(f"{'elements':>10} {'ranks':>6} {'own nodes':>10} {'ghost nodes':>12} {'ghost/own':>9} "
              f"{'kB/step/rank':>13} {'MB/step total':>14}")
        for n_el in (5.5e3, 5.5e4, 5.5e5, 5.5e6, 5.5e7):
            L = (n_el / out["elements_per_m3"]) ** (1 / 3)
            for p in (2, 4, 8, 16, 32, 64, 128, 256):
                dims = grid_of(p)
                a = [L / d for d in dims]
                ghosts = []
                for i in range(dims[0]):
                    for j in range(dims[1]):
                        for k in range(dims[2]):
                            ext = 1.0
                            for ax, idx in enumerate((i, j, k)):
                                nb = (idx > 0) + (idx < dims[ax] - 1)
                                ext *= a[ax] + nb * w
                            ghosts.append(n_node * (ext - a[0] * a[1] * a[2]))
                g = float(np.mean(ghosts))
                own = n_el * nodes_per_element / p
                per_rank = g * BYTES_PER_GHOST_NODE
                total = sum(ghosts) * BYTES_PER_GHOST_NODE
                out["model"].append({"width": wname, "elements": n_el, "ranks": p, "grid": dims,
                                     "own_nodes": own, "ghost_nodes_mean": g,
                                     "bytes_per_step_per_rank": per_rank, "bytes_per_step_total": total})
                print(f"{n_el:10.3g} {p:6d} {own:10.4g} {g:12.4g} {g / own:9.3f} "
                      f"{per_rank / 1e3:13.4g} {total / 1e6:14.4g}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("nodes_csv")
    ap.add_argument("--radius", type=float, required=True, help="fiber radius r (m)")
    ap.add_argument("--skin", type=float, default=None, help="Verlet skin (m); default 0.375 r as the engine")
    ap.add_argument("--container-radius", type=float, required=True, help="cylinder radius R (m)")
    ap.add_argument("--ranks", action="store_true", help="also the 2-, 4- and 8-rank decompositions")
    ap.add_argument("--model", action="store_true",
                    help="print the model of the ghost traffic for larger beds and 2-256 ranks")
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args()

    pos, e0, e1 = read_nodes(a.nodes_csv)
    r = a.radius
    skin = 0.375 * r if a.skin is None else a.skin
    lb = float(np.median(np.linalg.norm(pos[e1] - pos[e0], axis=1)))
    rc = 2 * r + skin
    R = a.container_radius
    z = pos[:, 2]
    height = float(np.percentile(z, 98) + r)  # as the engine's bed height
    volume = math.pi * R * R * height
    out = {
        "file": a.nodes_csv, "nodes": int(len(pos)), "elements": int(len(e0)), "l_b_m": lb,
        "r_m": r, "skin_m": skin, "r_c_m": rc, "bed_height_m": height,
        "elements_per_m3": len(e0) / volume, "planes": [],
    }
    print(f"{a.nodes_csv}: {len(pos)} nodes, {len(e0)} elements, l_b = {lb * 1e3:.3f} mm, "
          f"r_c = 2r + skin = {rc * 1e3:.3f} mm, bed height {height * 1e3:.1f} mm, "
          f"{len(e0) / volume:.4g} elements/m^3")
    planes = []
    for c in (-0.5, 0.0, 0.5):
        planes.append((f"x = {c:+.1f} R", np.array([1.0, 0, 0]), c * R,
                       2 * math.sqrt(R * R - (c * R) ** 2) * height))
        planes.append((f"y = {c:+.1f} R", np.array([0, 1.0, 0]), c * R,
                       2 * math.sqrt(R * R - (c * R) ** 2) * height))
    for f in (0.25, 0.5, 0.75):
        planes.append((f"z = {f:.2f} H", np.array([0, 0, 1.0]), f * height, math.pi * R * R))
    print(f"{'plane':>12} {'width':>14} {'ghost nodes':>12} {'area m^2':>10} {'per m^2 per side':>17}")
    for name, n, off, area in planes:
        for wname, d in (("r_c", rc), ("l_b + r_c", lb + rc)):
            g = ghosts_across(pos, e0, e1, n, off, d)
            per = g / 2 / area
            out["planes"].append({"plane": name, "width": wname, "d_m": d, "ghost_nodes": g,
                                  "area_m2": area, "per_m2_per_side": per})
            print(f"{name:>12} {wname:>14} {g:12d} {area:10.3e} {per:17.4g}")
    if a.ranks:
        inf = 1e9
        zmid = 0.5 * height
        out["decompositions"] = []
        for nr, cuts in ((2, ("x",)), (4, ("x", "y")), (8, ("x", "y", "z"))):
            # Owner by position: bits of (x >= 0, y >= 0, z >= zmid).
            owner = np.zeros(len(pos), dtype=np.int64)
            thr = {"x": 0.0, "y": 0.0, "z": zmid}
            axis = {"x": 0, "y": 1, "z": 2}
            for bit, cax in enumerate(cuts):
                owner |= (pos[:, axis[cax]] >= thr[cax]).astype(np.int64) << bit
            for wname, d in (("r_c", rc), ("l_b + r_c", lb + rc)):
                lo, hi = [], []
                for rk in range(nr):
                    l, h = [-inf] * 3, [inf] * 3
                    for bit, cax in enumerate(cuts):
                        ax = axis[cax]
                        if (rk >> bit) & 1:
                            l[ax] = thr[cax] - d
                        else:
                            h[ax] = thr[cax] + d
                    lo.append(l)
                    hi.append(h)
                need = ghosts_for_boxes(pos, e0, e1, owner, (lo, hi))
                out["decompositions"].append({"ranks": nr, "width": wname, "ghost_nodes_per_rank": need.tolist()})
                print(f"{nr} ranks, width {wname}: ghost nodes per rank {need.tolist()} "
                      f"(mean {need.mean():.0f} = {need.mean() / (len(pos) / nr):.2f} of a rank's own nodes)")
    if a.model:
        model(out, len(pos) / len(e0))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
