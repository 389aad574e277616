"""The regression net: checks tight enough to see a 2 % change, each tied to a
measured spread.

* A viscous sentinel lock exchange (alpha = 0.05: a laminar current whose front
  speed the two builds of the pair loops, which differ in round-off, give to 5
  digits) against values pinned in tests/baselines/pinned.json, measured once
  and never re-saved: fitted front speed, front position and kinetic energy
  within 2 %.  (The inviscid coarse lock's front speed differs by 3-5 % between
  the two builds, too much for a 2 % check: tests/test_runs.py keeps its wider,
  measured baseline.)
* The energy budget: kinetic energy never exceeds the potential energy released
  so far by more than a stated bound (no spurious source of energy).
* The live neighbour and wall lists against brute force, every step, through
  settling, the gate's removal and the run (&run check_list_every), and a list
  made stale on purpose (inject_stale_list_step) is caught.
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from pysph_wrap import Case, SPHError, run
from pysph_wrap.analysis import front_speed

PINNED = json.loads((Path(__file__).resolve().parent / "baselines" / "pinned.json").read_text())
CASES = Path(__file__).resolve().parent.parent / "cases"


def sentinel_case(gravity=9.81):
    # the paper's preset: its answers are pinned from before the default changed (issue 13)
    case = Case.lock_exchange(s=0.91, nx=160, t_end=3.5, stop_at_wall=True, formulation="paper")
    case["numerics"].update({"settle_steps": 1000, "alpha": 0.05})
    case["scene"]["gravity"] = gravity
    return case


@pytest.fixture(scope="module")
def sentinel(tmp_path_factory):
    return run(sentinel_case(), tmp_path_factory.mktemp("sentinel") / "out", quiet=True, threads=2)


def _observables(res):
    ref = PINNED["viscous_sentinel"]
    s = res.series
    return {"front_speed_m_s": front_speed(res, window_h=tuple(ref["front_speed_window_h"]))["U"],
            "front_heavy_m_at_3.5s": float(np.interp(3.5, s["t"], s["front_heavy"])),
            "kinetic_J_per_m_at_3.5s": float(np.interp(3.5, s["t"], s["ke_1"] + s["ke_2"]))}


def test_sentinel_matches_the_pinned_values_within_2_percent(sentinel):
    ref = PINNED["viscous_sentinel"]
    obs = _observables(sentinel)
    for key, value in obs.items():
        assert value == pytest.approx(ref[key], rel=ref["tolerance"]), (key, value, ref[key])


def test_the_sentinel_sees_a_change_of_a_few_per_cent(tmp_path):
    # the same scene with gravity 5 % lower (g' and the driving pressure 5 % lower): measured
    # -3.8 % in the front speed, outside the 2 % band, so a change of that size cannot pass
    ref = PINNED["viscous_sentinel"]
    weaker = run(sentinel_case(gravity=0.95 * 9.81), tmp_path / "weaker", quiet=True, threads=2)
    u = _observables(weaker)["front_speed_m_s"]
    assert u / ref["front_speed_m_s"] - 1.0 == pytest.approx(-0.038, abs=0.01)


def _budget(res):
    s = res.series
    ke = s["ke_1"] + s["ke_2"]
    pe = s["pe_1"] + s["pe_2"]
    released = pe[0] - pe
    return float(np.max(ke - released)), float(released[-1])


def test_energy_budget_of_the_sentinel(sentinel):
    # KE + PE may exceed its start only by the elastic energy the weakly compressible fluid
    # gives back (measured: at most 0.11 J/m against 17.8 J/m released by t = 3.5 s, 0.6 %);
    # bound 3 % of the released energy
    excess, released = _budget(sentinel)
    assert released > 10.0
    assert excess < 0.03 * released, (excess, released)


@pytest.mark.parametrize("formulation, gate, least_released, bound",
                         [("paper", "force", 10.0, 0.06), ("sph2d", "dummy", 3.0, 0.03)])
def test_energy_budget_of_the_inviscid_lock(tmp_path, formulation, gate, least_released, bound):
    # 160x16 to t = 3.5 s.  The paper's preset: measured excess 0.47 J/m against 16.4 J/m
    # released (2.9 %: its acoustic breathing), bound 6 %.  The default's scheme (the hydrostatic
    # EOS) with the dummy gate: 0.068 J/m against 4.08 J/m (1.7 %, 2026-12-21), bound 3 % as the
    # sentinel's: KE follows the potential energy released from the start.  The diffusion's form
    # decides it (same scene, density_diffusion_form): as printed 0.005 / 3.89 J/m (0.14 %, the
    # bound was 1 % then), with the hydrostatic correction alone 0.34 / 2.96 J/m (11 %: fails),
    # with it and the weights where the kernel is cut (the default) 1.7 %; why the correction
    # alone gives energy back is not established (docs/formulation.md).  With the force gate (the
    # default's until the seventeenth session) the excess is 1.05 J/m against 8.46 J/m (12 %): the
    # gate's 4.4 dp gap collapsing at release (KE 2.2 J/m at t = 0.04 s against 1.2 J/m released)
    # and the column's breathing in the released energy; a defect of the gate model, not of the
    # scheme (docs/formulation.md, "The dummy gate is the locks' default").  The gate is given
    # here, so the test holds its scene whatever the default
    case = Case.lock_exchange(s=0.91, nx=160, t_end=3.5, stop_at_wall=True, formulation=formulation)
    case["numerics"].update({"settle_steps": 1000, "gate_model": gate})
    res = run(case, tmp_path / "lock", quiet=True, threads=2)
    excess, released = _budget(res)
    assert released > least_released
    assert excess < bound * released, (excess, released)


def _checked(case, out):
    case["run"]["check_list_every"] = 1
    return run(case, out, quiet=True, threads=2)


def test_live_lists_match_brute_force_through_settling_gate_and_run(tmp_path):
    # every step of the settling, the gate's removal and the run: no pair within the kernel's
    # support is missing from the Verlet list or the wall list
    # (t_end 0.8 s: with the hydrostatic EOS's lower sound speed the steps are 3.3x longer)
    lock = Case.lock_exchange(s=0.91, H=0.06, L=0.6, nx=60, t_end=0.8, stop_at_wall=False)
    lock["numerics"]["settle_steps"] = 100
    res = _checked(lock, tmp_path / "lock")
    assert res.meta["list_checks"] == res.meta["settle_steps"] + res.meta["steps"] > 300
    dam = Case.read(CASES / "dam_break.nml")
    dam["scene"]["dp"] = 0.01
    dam["numerics"]["settle_steps"] = 200
    dam["run"].update({"t_end": 0.3, "stop_at_wall": False})
    res = _checked(dam, tmp_path / "dam")                     # fast motion: the list is rebuilt often
    assert res.meta["list_checks"] == res.meta["settle_steps"] + res.meta["steps"] > 800
    assert res.series["front_heavy"].max() > 0.3


def test_a_stale_list_is_caught(tmp_path):
    dam = Case.read(CASES / "dam_break.nml")
    dam["scene"]["dp"] = 0.01
    dam["numerics"]["settle_steps"] = 200
    dam["run"].update({"t_end": 0.3, "stop_at_wall": False, "inject_stale_list_step": 250})
    # (with dummy walls the wall list, denser near the bed, is usually the first to miss a pair)
    with pytest.raises(SPHError, match="the neighbour list misses ([1-9][0-9]* fluid pairs|0 fluid pairs and "
                                       "the wall list [1-9][0-9]* wall pairs)"):
        _checked(dam, tmp_path / "stale")
