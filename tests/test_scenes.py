"""Scenes beyond the level lock: the free-surface dam break against Martin &
Moyce (1952), walls as line segments, a tilted tank (bed_slope), and what
meta.json says of a scene for the analysis."""
import math
from pathlib import Path

import numpy as np
import pytest

from pysph_wrap import Case, load, run
from pysph_wrap.analysis import dam_break_comparison, lock_depth, surge_front
from conftest import measured

CASES = Path(__file__).resolve().parent.parent / "cases"


@pytest.fixture(scope="module")
def dam_break(tmp_path_factory):
    return run(CASES / "dam_break.nml", tmp_path_factory.mktemp("db") / "out", quiet=True, threads=2)


def test_dam_break_meta_says_what_the_analysis_needs(dam_break):
    m = dam_break.meta
    assert m["scene_kind"] == "dam_break" and m["lock_depth"] == pytest.approx(0.2, abs=1e-12)
    assert (m["front_heavy_dir"], m["front_light_dir"], m["front_rank"]) == (1, 0, 3)
    assert m["gravity_vector"] == [0.0, -9.81]
    assert m["gate_model"] == "dummy"      # the default with the dummy walls: released as laid out


def test_dam_break_surge_front_against_martin_moyce(dam_break):
    # measured (2026-12-20), the default formulation (dummy walls, MLS, h = 2 dp, no XSPH) with
    # the case's dummy gate: Z(T = 3) = 3.942, +8.2 % against Martin & Moyce's a = 2.25 in column
    # (3.642; their a = 1.125 in column: 3.790), dZ/dT over T = 2-4 1.503 against 1.427 (+5.3 %);
    # the force gate gave 3.837 / 1.485 from a column held 2 dp back, the paper's preset 3.884 /
    # 1.419.  Two checks: the physics within 10 % of the experiment, and the code against its
    # own measured value within 1 %.  At T = 0 the front stands at Z = 0.975, the column as
    # laid out (dp/2 inside the gate; measured.json "Z_at_T0_why")
    c = dam_break_comparison(dam_break)
    assert abs(c["Z_error"]) < 0.10 and abs(c["slope_error"]) < 0.10, c
    ref = measured("dam_break")
    assert c["Z"] == pytest.approx(ref["Z_at_T3"], rel=ref["rel_band"]), c
    assert c["slope"] == pytest.approx(ref["slope_T2_4"], rel=ref["rel_band"]), c
    T, Z, a = surge_front(dam_break)
    assert a == pytest.approx(0.1) and Z[0] == pytest.approx(ref["Z_at_T0"], abs=ref["Z_at_T0_band"])
    assert np.all(np.diff(Z) > -0.02)


def _small_dam_break(**scene):
    c = Case.read(CASES / "dam_break.nml")
    c["scene"].update({"dp": 0.01, **scene})
    c["numerics"]["settle_steps"] = 500
    c["run"].update({"t_end": 0.35, "snapshot_dt": 0.05, "stop_at_wall": False})
    return c


def test_a_wall_segment_stops_the_surge(tmp_path):
    # a full-height wall across the tank at x = 0.4: no particle passes it, while without it the
    # surge is past 0.5 m by t = 0.35 s
    free = run(_small_dam_break(), tmp_path / "free", quiet=True, threads=2)
    wall = run(_small_dam_break(wall_x0=[0.4], wall_y0=[0.0], wall_x1=[0.4], wall_y1=[0.3]), tmp_path / "wall",
               quiet=True, threads=2)
    assert wall.meta["wall_segments"] == 1
    assert wall.meta["n_boundary"] > free.meta["n_boundary"] + 30     # 0.3 m at dp/beta = 0.0033 m
    assert free.series["front_heavy"].max() + 0.1 > 0.5
    for k in range(len(wall.snapshot_paths)):
        assert wall.snapshot(k).x.max() < 0.4
    snap = wall.snapshot(len(wall.snapshot_paths) - 1)
    assert np.sum(np.abs(snap.xb - 0.4) < 1e-9) >= 90


def test_a_tilted_tank_sends_the_heavy_current_down_the_slope(tmp_path):
    res = {}
    for slope in (0.0, 3.0):
        c = Case.lock_exchange(s=0.91, nx=100, t_end=2.0, stop_at_wall=False, snapshot_dt=1.0)
        c["numerics"]["settle_steps"] = 2000
        c["scene"].update({"bed_slope": slope, "tank_height": 0.3})
        res[slope] = run(c, tmp_path / f"s{slope:g}", quiet=True, threads=2)
    g = res[3.0].meta["gravity_vector"]
    th = math.radians(3.0)
    assert g[0] == pytest.approx(9.81 * math.sin(th), rel=1e-12) and g[1] == pytest.approx(-9.81 * math.cos(th), rel=1e-12)
    # measured at t = 2 s (100x10): 0.412 m down the slope against 0.213 m on the level bed
    x = {s: float(np.interp(2.0, r.series["t"], r.series["front_heavy"])) for s, r in res.items()}
    assert 1.5 < x[3.0] / x[0.0] < 2.5, x
    assert lock_depth(res[3.0]) == pytest.approx(0.2, abs=1e-12)


def test_partial_lock_meta_gives_the_lock_depth(tmp_path):
    c = Case.lock_exchange(s=0.91, d_over_h=0.5, nx=60, t_end=0.002, stop_at_wall=False)
    c["numerics"]["settle_steps"] = 0
    r = run(c, tmp_path / "p", quiet=True, threads=1)
    assert r.meta["scene_kind"] == "lock_exchange"
    assert r.meta["lock_depth"] == pytest.approx(0.1, abs=1e-12)
    assert (r.meta["front_heavy_dir"], r.meta["front_light_dir"]) == (1, 0)   # light fluid behind the gate: no light front


def test_the_wall_guard_puts_back_particles_that_cross_the_dummy_bed(tmp_path):
    # h = 2 dp near s = 1 (docs/formulation.md "The smoothing length"): after the gate goes,
    # heavy particles cross the dummy bed.  Measured on this 100x10 lock (s = 0.976, 10,000
    # settling steps, 2 s) with XSPH on: without the guard up to 3 fluid particles under the
    # bed, in 31 of 41 snapshots; with wall_guard none in any snapshot, and the count in
    # meta.json.  With XSPH off (the default) fewer cross (4 of 41 snapshots, 2026-12-20): too
    # few to show the guard at work, so XSPH is asked for here; and eq. 12 as printed, the scene
    # as measured (with the hydrostatic EOS, 2026-12-20, the unguarded run fails at settling step
    # 6,128: a light particle thrown under the bed, rho/rho0 0.49; guarded it runs), and the force
    # gate: released as laid out (the dummy gate, the default since 2026-12-21) no particle crosses
    # the bed in this scene unguarded (none in 41 snapshots, seventeenth session), as none did in
    # the s = 0.976 600x60 lock (docs/formulation.md, "The dummy gate is the locks' default")
    c = Case.lock_exchange(s=0.976, nx=100, t_end=2.0, stop_at_wall=False, snapshot_dt=0.05)
    c["numerics"].update({"h_factor": 2.0, "xsph": True, "settle_steps": 10000, "eos_reference": "rest",
                          "gate_model": "force"})
    top, length = c["scene"]["tank_height"], c["scene"]["tank_length"]

    def lock(guard):
        return run(c.with_values(numerics={"wall_guard": guard}), tmp_path / f"guard_{guard}", quiet=True, threads=2)

    def outside(res):
        # fluid particles past the bed, or past a side wall below its top, in each snapshot
        out = []
        for k in range(len(res.snapshot_paths)):
            s = res.snapshot(k)
            out.append(int(np.sum((s.y < 0.0) | ((s.y < top) & ((s.x < 0.0) | (s.x > length))))))
        return out

    free, guarded = lock(False), lock(True)
    assert free.meta["wall_crossings"] == 0
    assert sum(1 for v in outside(free) if v) >= 10, outside(free)
    assert max(outside(guarded)) == 0
    assert guarded.meta["wall_crossings"] > 0


def test_the_dummy_gate_holds_each_fluid_as_laid_out(tmp_path):
    # a 100x10 lock after 500 settling steps: with gate_model = 'dummy' the fluid on either side
    # of the gate stands about dp/2 from it at t = 0, as against dummy walls (measured 0.33 dp
    # both sides here, 0.47 in the 2 m tank after 1,000 steps); the force gate, whose reach is
    # about h, holds both 1.8-1.9 dp off (h = 2 dp; 2.2 dp in the 2 m tank) and the two fluids
    # meet through a 4 dp gap.  The dummy gate's layers: 2 sides x nl x the wall's rows, gone at t = 0
    gaps = {}
    for gate in ("force", "dummy"):
        c = Case.lock_exchange(s=0.91, H=0.1, L=1.0, nx=100, t_end=0.01, stop_at_wall=False)
        c["numerics"].update({"settle_steps": 500, "gate_model": gate})
        res = run(c, tmp_path / gate, quiet=True, threads=2)
        s, m = res.snapshot(0), res.meta
        left, right = s.x[s.x < m["gate_x"]], s.x[s.x > m["gate_x"]]
        gaps[gate] = ((m["gate_x"] - left.max()) / m["dp"], (right.min() - m["gate_x"]) / m["dp"])
        assert m["gate_model"] == gate and not np.any((np.abs(s.xb - m["gate_x"]) < 5 * m["dp"]) & (s.yb > 0.0))
    assert all(0.2 < g < 0.7 for g in gaps["dummy"]), gaps
    assert all(g > 1.5 for g in gaps["force"]), gaps


@pytest.mark.parametrize("what, numerics, gate, pairs", [
    ("the default, free slip", {}, "dummy", "approaching"),
    ("the default, a no-slip wall", {"wall_viscosity": True}, "dummy", "all"),
    ("the paper's preset (force walls), a no-slip wall", {"formulation": "paper", "wall_viscosity": True},
     "force", "approaching"),
    ("force walls asked for", {"wall_model": "force"}, "force", "approaching"),
    ("the force gate asked for, dummy walls", {"gate_model": "force"}, "force", "approaching"),
    ("'auto' given for both", {"gate_model": "auto", "viscosity_pairs": "auto"}, "dummy", "approaching"),
    ("all pairs asked for, free slip", {"viscosity_pairs": "all"}, "dummy", "all"),
    ("approaching pairs asked for, no slip", {"viscosity_pairs": "approaching", "wall_viscosity": True},
     "dummy", "approaching"),
])
def test_the_auto_keys_follow_the_scene(tmp_path, what, numerics, gate, pairs):
    # the two keys whose default 'auto' the scene decides (read_config in fortran/io/sph_namelist.f90),
    # as meta.json says the run took them.  gate_model: dummy layers with the dummy walls, so the
    # fluids are released as laid out; the force line with the force walls (the paper's preset, bit
    # for bit as before) (docs/formulation.md, "The dummy gate is the locks' default").
    # viscosity_pairs: eqs. 6-7 on all pairs at a no-slip wall (their shear viscosity is then the
    # scene's physics), on approaching pairs (the paper's numerical viscosity) otherwise; the
    # paper's preset keeps approaching pairs ("The viscosity's pairs follow the scene")
    c = Case.lock_exchange(s=0.91, nx=40, t_end=0.01, stop_at_wall=False)
    c["numerics"]["settle_steps"] = 5
    c["numerics"].update(numerics)
    res = run(c, tmp_path / "short", quiet=True, threads=1)
    assert (res.meta["gate_model"], res.meta["viscosity_pairs"]) == (gate, pairs), what
