# Contacts and walls as numpy records (issue 20): a fiber resting on a floor
# (its contacts carry its weight), a crossing of two fibers against Eq. 21 in
# closed form, and the records against the files `fiberdem run` writes for
# the same scene (contact_forces.csv, timeseries.csv).
import math
import subprocess

import numpy as np
import pytest

import fiberdem
from conftest import falling_fiber

G = 9.81
# contact_forces.csv and timeseries.csv print 6 and 10 significant digits:
# a value read back differs from the double by at most half a unit in the
# last printed digit, relative 5e-6 and 5e-10 (a little headroom).
CSV_RTOL = 6e-6
TIMESERIES_RTOL = 6e-10
# Round-off of one split of a force into normal and tangential parts.
SPLIT_RTOL = 1e-12


def sphero_cylinder_mass(length, radius, density):
    """Paper's fiber: a cylinder between two hemispheres, L tip to tip."""
    return density * (math.pi * radius ** 2 * (length - 2 * radius) + 4.0 / 3.0 * math.pi * radius ** 3)


def cup(duration=0.02):
    """Three crossed fibers in a cup (floor, cylinder their ends touch) under a
    piston moving down at 50 mm/s: every wall kind and fiber-fiber contacts.
    The run ends on its duration, before the piston's program (a run that
    ends on motion_done skips its observers at the last step, in the CLI as
    in Simulation.run)."""
    r = 1.2e-3

    def fib(z, d):
        return {"start": [-8e-3 * d[0], -8e-3 * d[1], z], "direction": d, "length": 0.016,
                "radius": r, "nodes": 5}

    return {
        "title": "python test: three fibers in a cup under a piston",
        "simulation": {"dt": 2e-6, "duration": duration, "gravity": [0.0, 0.0, -G]},
        "output": {"vtk": False, "interval": 1e-3, "force_sample_interval": 1e-3,
                   "force_sample_phi_min": 0.0, "force_sample_phi_max": 1.0},
        "materials": [{"name": "fiber", "contact_damping": 0.3, "bond_damping": 0.03}],
        "contact": {"tangential_model": "mindlin", "mu_ff": 0.5, "mu_fw": 0.3},
        "fibers": [fib(1.25e-3, [1.0, 0.0, 0.0]), fib(3.7e-3, [0.0, 1.0, 0.0]),
                   fib(6.15e-3, [0.8, 0.6, 0.0])],
        "walls": [
            {"name": "floor", "type": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]},
            {"name": "cup", "type": "cylinder", "point": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
             "radius": 7.97e-3},
            {"name": "piston", "type": "plane", "point": [0.0, 0.0, 7.6e-3], "normal": [0.0, 0.0, -1.0],
             "motion": [{"velocity": -0.05, "duration": 2 * duration}]},
        ],
    }


def test_contact_dtype_and_type_table():
    names = ("a", "b", "wall", "fiber_a", "fiber_b", "type", "static", "point", "normal", "normal_force",
             "tangential_force", "fn", "ft", "overlap")
    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(falling_fiber()))
    c = sim.contacts()
    assert c.dtype.names == names and len(c) == 0  # in the air at t = 0
    assert c.dtype["point"].shape == (3,) and c.dtype["type"] == np.uint8 and c.dtype["static"] == np.bool_
    assert fiberdem.CONTACT_TYPES == ("hemisphere_hemisphere", "hemisphere_cylinder", "cylinder_parallel",
                                      "cylinder_skewed", "wall_parallel", "wall_end")
    # A scene without contacts or walls has no records.
    bare = falling_fiber()
    del bare["walls"], bare["contact"]
    s2 = fiberdem.Simulation(fiberdem.Scene.from_dict(bare))
    assert len(s2.contacts()) == 0 and len(s2.walls()) == 0


def test_a_fiber_resting_on_a_floor_is_carried_by_its_contacts():
    d = falling_fiber(duration=1.0, bond_damping=0.05)
    d["simulation"]["global_damping"] = 300.0  # -c m v: zero at rest, so the equilibrium is the undamped one
    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(d))
    sim.step(20000)  # 0.04 s: landed and settled (the residual decays to ~1e-11 of the weight)
    f = d["fibers"][0]
    weight = sphero_cylinder_mass(f["length"], f["radius"], 1157.5) * G
    c = sim.contacts()
    assert len(c) == 4 and np.all(c["b"] == -1) and np.all(c["wall"] == 0)
    assert [fiberdem.CONTACT_TYPES[t] for t in c["type"]] == ["wall_parallel"] * 4
    assert c["a"].tolist() == [0, 1, 2, 3] and np.all(c["fiber_a"] == 0) and np.all(c["fiber_b"] == -1)
    np.testing.assert_array_equal(c["normal"], np.tile([0.0, 0.0, 1.0], (4, 1)))
    # Statics: the floor's normal forces carry the weight (1e-6 relative) ...
    assert c["normal_force"][:, 2].sum() == pytest.approx(weight, rel=1e-6)
    assert c["fn"].sum() == pytest.approx(weight, rel=1e-6)
    # ... the friction (locked in at landing, +-1e-4 of the weight) sums to
    # nothing along the floor, and the contacts hold (static).
    assert np.abs(c["tangential_force"].sum(axis=0)).max() < 1e-9 * weight
    assert np.all(c["static"])
    assert np.all(c["overlap"] > 0) and np.all(np.abs(c["point"][:, 2]) < 1e-6)
    # The wall record sums the same forces (the floor's force is minus theirs).
    floor = sim.wall("floor")
    assert floor["kind"] == "plane" and floor["contacts"] == 4
    np.testing.assert_allclose(floor["force"], -(c["normal_force"] + c["tangential_force"]).sum(axis=0),
                               rtol=SPLIT_RTOL, atol=1e-15)
    assert floor["normal_force"] == pytest.approx(weight, rel=1e-6)


@pytest.mark.parametrize("theta_deg", [90.0, 45.0, 20.0])
def test_a_crossing_of_two_fibers_has_the_force_of_eq21(theta_deg):
    # Two fibers, every node fixed, crossing in the middle of an element of
    # each at the acute angle theta, overlapping by delta: Eq. 21 (upper
    # branch, theta >= 0.1 pi) with Eq. 19's F_min, in closed form.
    r, youngs, nu, kappa, alpha = 1.2e-3, 6.35e6, 0.3, 2.5, 0.974
    delta = 0.04 * r
    L, nodes = 0.03, 4  # elements of 7.6 mm; the middle of the fiber is the middle of element 1
    th = math.radians(theta_deg)
    d_b = [math.cos(th), math.sin(th), 0.0]
    z_b = 2 * r - delta
    fixed = [{"fiber": f, "node": n} for f in (0, 1) for n in range(nodes)]
    d = {
        "simulation": {"dt": 1e-6, "duration": 1e-5},
        "output": {"vtk": False},
        "materials": [{"name": "m", "youngs": youngs, "poisson": nu}],
        "contact": {"kappa": kappa, "alpha": alpha},
        "fibers": [
            {"start": [-L / 2, 0.0, 0.0], "direction": [1.0, 0.0, 0.0], "length": L, "radius": r, "nodes": nodes},
            {"start": [-L / 2 * d_b[0], -L / 2 * d_b[1], z_b], "direction": d_b, "length": L, "radius": r,
             "nodes": nodes},
        ],
        "fixed": fixed,
    }
    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(d))
    sim.step(3)
    c = sim.contacts()
    assert len(c) == 1
    rec = c[0]
    assert fiberdem.CONTACT_TYPES[rec["type"]] == "cylinder_skewed"
    assert (rec["a"], rec["b"], rec["fiber_a"], rec["fiber_b"], rec["wall"]) == (1, 4, 0, 1, -1)
    e_star = youngs / (1 - nu ** 2)
    f_min = 2.0 / 3.0 * kappa * math.sqrt(r) * alpha ** -1.5 * e_star * delta ** 1.5  # Eq. 19
    f_n = (2.0 - 5.0 / (2.0 * math.pi) * (th - 0.1 * math.pi)) * f_min          # Eq. 21
    assert rec["fn"] == pytest.approx(f_n, rel=1e-12)  # measured 4e-15
    assert rec["overlap"] == pytest.approx(delta, rel=1e-9)
    # The normal points from b (above) to a, the point is the middle of the overlap.
    np.testing.assert_allclose(rec["normal"], [0.0, 0.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(rec["point"], [0.0, 0.0, z_b / 2], atol=1e-12)
    np.testing.assert_allclose(rec["normal_force"], [0.0, 0.0, -f_n], rtol=1e-9, atol=1e-12 * f_n)
    # At rest: no friction; a static contact.
    assert rec["ft"] == 0.0 and np.all(rec["tangential_force"] == 0.0) and rec["static"]


def test_contacts_equal_the_cli_contact_forces_csv(tmp_path, exe):
    d = cup()
    toml_file = tmp_path / "cup.toml"
    toml_file.write_text(fiberdem.Scene.from_dict(d).to_toml())
    out = tmp_path / "cli"
    subprocess.run([exe, "run", str(toml_file), "--out", str(out), "--threads", "1"], check=True,
                   capture_output=True)
    cf = fiberdem.read_output(out)["contact_forces"]
    every = 500  # force_sample_interval / dt
    rows = {"time_s": [], "solid_fraction": [], "type": [], "normal_force_N": [], "tangential_force_N": [],
            "static": []}
    checked = {"split": 0, "walls": 0}

    def sample(s):
        if s.step_count == 0:
            return  # the CLI samples after steps only
        c = s.contacts()
        pairs = c[c["b"] >= 0]
        n = len(pairs)
        phi = s.observables()["solid_fraction"]
        rows["time_s"] += [s.time] * n
        rows["solid_fraction"] += [phi] * n
        rows["type"] += pairs["type"].tolist()
        rows["normal_force_N"] += pairs["fn"].tolist()
        rows["tangential_force_N"] += pairs["ft"].tolist()
        rows["static"] += pairs["static"].astype(int).tolist()
        # Each record's vectors are its force split along its normal (the
        # pair geometry was found again: no NaN fallback).
        assert np.isfinite(c["point"]).all() and np.isfinite(c["normal"]).all()
        np.testing.assert_allclose(np.linalg.norm(c["normal"], axis=1), 1.0, rtol=1e-12)
        active = c[c["fn"] > 0]
        np.testing.assert_allclose(np.linalg.norm(active["normal_force"], axis=1), active["fn"], rtol=SPLIT_RTOL)
        np.testing.assert_allclose(np.linalg.norm(c["tangential_force"], axis=1), c["ft"], rtol=1e-9,
                                   atol=1e-12 * max(1e-9, c["fn"].max()))
        np.testing.assert_allclose(np.einsum("ij,ij->i", c["normal"], c["tangential_force"]), 0.0,
                                   atol=1e-12 * max(1e-9, c["fn"].max()))
        checked["split"] += len(c)
        # Each wall's force is minus the sum of its contacts' forces.
        w = s.walls()
        for k in range(len(w)):
            mine = c[c["wall"] == k]
            np.testing.assert_allclose(w["force"][k], -(mine["normal_force"] + mine["tangential_force"]).sum(axis=0),
                                       rtol=1e-12, atol=1e-15)
            assert w["contacts"][k] == len(mine)
        checked["walls"] += len(w)

    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(d))
    sim.run(observers=[(every, sample)])
    assert sim.step_count == 10000
    assert len(cf["time_s"]) == len(rows["time_s"]) > 40  # every sample: 20 steps of output, 2-9 pairs each
    for key in ("type", "static"):
        assert cf[key].astype(int).tolist() == rows[key], key
    for key in ("time_s", "solid_fraction", "normal_force_N", "tangential_force_N"):
        np.testing.assert_allclose(cf[key], rows[key], rtol=CSV_RTOL, atol=0, err_msg=key)
    assert checked["split"] > 100 and checked["walls"] == 60
    # All contact kinds occurred: pairs, the floor, the cup and the piston.
    final = sim.contacts()
    assert set(final["wall"].tolist()) == {-1, 0, 1, 2}


def test_walls_equal_the_cli_timeseries(tmp_path, exe):
    d = cup()
    toml_file = tmp_path / "cup.toml"
    toml_file.write_text(fiberdem.Scene.from_dict(d).to_toml())
    out = tmp_path / "cli"
    subprocess.run([exe, "run", str(toml_file), "--out", str(out), "--threads", "1"], check=True,
                   capture_output=True)
    ts = fiberdem.read_output(out)["timeseries"]
    got = {}

    def sample(s):
        got[s.step_count] = s.walls()

    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(d))
    sim.run(observers=[(500, sample)])
    steps = sorted(got)
    assert len(ts["time_s"]) == len(steps) == 21  # t = 0, every 1 ms, the end
    w0 = got[0]
    assert w0["name"].tolist() == ["floor", "cup", "piston"]
    assert w0["kind"].tolist() == ["plane", "cylinder", "plane"]
    assert w0["radius"][1] == 7.97e-3
    np.testing.assert_array_equal(w0["normal"][2], [0.0, 0.0, -1.0])
    # The piston moves at its programmed velocity until the program ends.
    for n in steps:
        np.testing.assert_array_equal(got[n]["velocity"][2], [0.0, 0.0, -0.05])
        np.testing.assert_array_equal(got[n]["velocity"][:2], 0.0)  # walls without a program stand still
    assert got[steps[-1]]["motion_segment"].tolist() == [-1, -1, 0]
    assert not got[steps[-1]]["motion_finished"].any()
    for name in ("floor", "cup", "piston"):
        k = w0["name"].tolist().index(name)
        for comp, axis in (("fx", 0), ("fy", 1), ("fz", 2)):
            np.testing.assert_allclose(ts[f"{name}_{comp}_N"], [got[n]["force"][k][axis] for n in steps],
                                       rtol=TIMESERIES_RTOL, atol=1e-15, err_msg=f"{name}_{comp}_N")
        if w0["kind"][k] == "plane":
            np.testing.assert_allclose(ts[f"{name}_position_m"], [got[n]["position"][k] for n in steps],
                                       rtol=TIMESERIES_RTOL, atol=0)
            np.testing.assert_allclose(ts[f"{name}_force_N"], [got[n]["normal_force"][k] for n in steps],
                                       rtol=TIMESERIES_RTOL, atol=1e-15)
    # The container's radial force: sigma_rr times the wetted wall area.
    area = 2 * math.pi * 7.97e-3 * ts["wetted_height_m"]
    np.testing.assert_allclose(ts["wall_sigma_rr_Pa"] * area, [got[n]["normal_force"][1] for n in steps],
                               rtol=1e-9, atol=1e-15)
    # The piston is pressed at the end (F_p > 0) and the floor carries more than the weight then.
    assert got[steps[-1]]["normal_force"][2] > 1.0
    assert sim.wall("piston")["position"] == pytest.approx(7.6e-3 - 0.05 * 0.02, rel=1e-9)


def test_records_after_a_resume_need_a_step(tmp_path):
    scene = fiberdem.Scene.from_dict(cup(duration=0.01))
    a = fiberdem.Simulation(scene)
    a.step(3000)
    a.save(tmp_path / "cp.bin")
    b = fiberdem.Simulation.resume(scene, tmp_path / "cp.bin")
    with pytest.raises(RuntimeError, match="take a step first"):
        b.contacts()
    with pytest.raises(RuntimeError, match="take a step first"):
        b.walls()
    a.step(1)
    b.step(1)
    ca, cb = a.contacts(), b.contacts()
    assert len(ca) > 5 and ca.tobytes() == cb.tobytes()  # the same records, bit for bit
    assert a.walls().tobytes() == b.walls().tobytes()
    with pytest.raises(KeyError, match="no wall named 'lid'"):
        a.wall("lid")
