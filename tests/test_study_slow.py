"""The paper's study at full size (slow: not in the default suite).

    .venv/bin/pytest -m slow                      # everything below, about 45 minutes on 2 cores (2026-12-22)
    SPH2D_STUDY_DIR=DIR .venv/bin/pytest -m slow  # keep (and reuse) the runs in DIR

`validate` at 300x30 (six runs, about 8 minutes with 2 threads) must reproduce the
committed report (docs/validation/results.json) within the spread that summation
order alone gives (measured, docs/validation-status.md: up to 0.027 in F_H, 1 % in
the D/H = 0.5 front positions), pass the target it passes (current depth), and
miss the targets it misses; those are strict xfails, so the day one passes the
suite says so.  `convergence` and `stability` are checked against what
docs/convergence/report.md and docs/stability/report.md state.
"""
import json
import os
from pathlib import Path

import numpy as np
import pytest

from conftest import measured

from pysph_wrap.reference import FR_H_HAERTEL_FREE_SLIP, FR_H_HAERTEL_NO_SLIP, PHI_MAX_LOSS, SHIN_D05_FRONT

DOCS = Path(__file__).resolve().parent.parent / "docs"
#: the paper's preset's committed validation report (validate, 300x30, t* = 8)
PAPER_REPORT = json.loads((DOCS / "validation" / "results.json").read_text())
F_SPREAD = 0.03     # F_H / F_D: above the 0.027 that summation order alone moved them
#: the paper's preset at 300x30 against its committed report: two builds of other summation
#: order differed by up to 0.032 in F (above F_SPREAD; tests/baselines/measured.json)
PAPER_SPREAD = measured("paper_300x30_build_spread")
FRONT_SPREAD = 0.03  # relative, D/H = 0.5 front positions (summation order: < 1 %)

pytestmark = pytest.mark.slow


def _study_dir(tmp_path_factory, name):
    base = os.environ.get("SPH2D_STUDY_DIR")
    return Path(base) / name if base else tmp_path_factory.mktemp(name)


@pytest.fixture(scope="module")
def validation(tmp_path_factory):
    from pysph_wrap.study import validate
    out = _study_dir(tmp_path_factory, "validation")
    validate(out, nx=300, threads=2, t_end_star=8, quiet=True)
    return json.loads((out / "results.json").read_text())


def test_validate_reproduces_the_committed_report(validation):
    # the committed report is this build's (2026-12-22, nineteenth session); a build of another
    # summation order moves the preset's F by round-off grown by the flow: the build of 2026-12-15
    # against this one, up to 0.032 (D/H = 0.35 F_D), measured.json "paper_300x30_build_spread",
    # whose F_band (1.5 times that) is the band here
    ref = PAPER_REPORT
    band = PAPER_SPREAD["F_band"]
    assert set(validation) == set(ref)
    for name, r in ref.items():
        got = validation[name]
        assert abs(got["F_H"] - r["F_H"]) < band, (name, got["F_H"], r["F_H"])
        assert abs(got["F_D"] - r["F_D"]) < band, (name, got["F_D"], r["F_D"])
    for key in ("front_2.55", "front_4.95"):
        got, want = validation["partial_50_s091"][key], ref["partial_50_s091"][key]
        assert abs(got - want) < FRONT_SPREAD * want, (key, got, want)


def test_validate_against_the_papers_own_sph(validation):
    # independent of this code's reports: the paper's SPH at the same resolution and formulation
    # (fig. 3: 0.164 m/s, current depth 0.092 m at t* = 5.7); measured 0.1591 m/s (-3.0 %) and
    # 0.0950 m (+3.2 %) in the committed report (the build of 2026-12-15: 0.1642 m/s, 0.0963 m);
    # bands: the front speed within the measured summation-order spread of F_H (0.027 of 0.39:
    # 7 %), the depth within twice the build of 2026-12-15's difference (4.7 %)
    from pysph_wrap.reference import PAPER_CURRENT_DEPTH, PAPER_FRONT_SPEED
    full = validation["full_s091"]
    assert abs(full["U"] / PAPER_FRONT_SPEED[1.0] - 1.0) < 0.07, full["U"]
    assert abs(full["depth"] / PAPER_CURRENT_DEPTH[1.0] - 1.0) < 0.10, full["depth"]


def test_current_depth_within_benjamin_bounds(validation):
    # the target that is met: h/H between the maximum-loss 0.347 and 0.5 (full depth, s = 0.91),
    # and at its committed value (0.0950 m) within 10 % (two builds: 0.0963 / 0.0950 m;
    # Benjamin's bounds alone would pass 0.069-0.100 m)
    full = validation["full_s091"]
    assert PHI_MAX_LOSS <= full["depth_over_H"] <= 0.5
    assert abs(full["depth"] / PAPER_REPORT["full_s091"]["depth"] - 1.0) < 0.10, full["depth"]


# The three targets this formulation misses at 300x30 are asserted at their measured values
# (the committed report, within the summation-order spread) and as misses: a change either way
# is seen, and a crash, a NaN or a zero cannot pass as an expected failure.

def test_target_full_depth_froude_number_is_missed_by_its_measured_amount(validation):
    # committed 0.379 (the build of 2026-12-15: 0.391), 21 % below the DNS's 0.477; converges with
    # resolution (0.440 at 1000x100, docs/convergence/report.md)
    f = validation["full_s091"]["F_H"]
    assert abs(f - PAPER_REPORT["full_s091"]["F_H"]) < PAPER_SPREAD["F_band"], f
    assert f < 0.9 * FR_H_HAERTEL_FREE_SLIP


def test_target_partial_depth_fronts_are_missed_by_their_measured_amount(validation):
    # committed 0.134 / 0.264 m at t* = 2.55 / 4.95 (both builds) against Shin's 0.220 / 0.400 m
    # (the deficit is 6 dp/D at every lock depth: 15 rows across D here)
    for ts, x in SHIN_D05_FRONT:
        got = validation["partial_50_s091"][f"front_{ts}"]
        want = PAPER_REPORT["partial_50_s091"][f"front_{ts}"]
        assert abs(got / want - 1.0) < FRONT_SPREAD, (ts, got, want)
        assert got < 0.95 * x


def test_target_pressure_hydrostatic_is_missed_on_one_snapshot(validation):
    # one snapshot's particle median 4.1 % (3.2 % with the build of 2026-12-15: the acoustic
    # breathing after the gate); the mean field is within 1 % (next test).  Missed (above 2 %),
    # and at its committed value within 1.5 times the two builds' difference (0.0092, measured.json)
    pm = validation["full_s091"]["pressure_median"]
    assert 0.02 < pm, pm
    assert abs(pm - PAPER_REPORT["full_s091"]["pressure_median"]) < PAPER_SPREAD["pressure_median_band"], pm


def test_pressure_mean_field_hydrostatic(validation):
    # what the diagnosis rests on: averaged over +-0.25 s, the 4 dp cell means are within 1 %
    for name, r in validation.items():
        assert r["pressure_window_cells"] < 0.01, (name, r["pressure_window_cells"])


@pytest.fixture(scope="module")
def validation_default(tmp_path_factory):
    # the default formulation's validation set (docs/validation/sph2d): each run to the end wall
    from pysph_wrap.study import validate
    out = _study_dir(tmp_path_factory, "validation_default")
    validate(out, nx=300, threads=2, quiet=True, formulation="sph2d")
    return json.loads((out / "results.json").read_text())


#: the default's spread across builds that differ only in summation order, at 300x30
#: (tests/baselines/measured.json "default_300x30_build_spread")
DEFAULT_SPREAD = measured("default_300x30_build_spread")
#: the committed reports the slow checks compare with
DEFAULT_REPORT = json.loads((DOCS / "validation" / "sph2d" / "results.json").read_text())


def test_validate_default_formulation_reproduces_its_report(validation_default):
    ref = DEFAULT_REPORT
    assert set(validation_default) == set(ref)
    for name, r in ref.items():
        got = validation_default[name]
        assert got["status"] == "done", (name, got["status"])
        assert abs(got["F_D"] - r["F_D"]) < DEFAULT_SPREAD["F_band"], (name, got["F_D"], r["F_D"])
    for key in ("front_2.55", "front_4.95"):
        got, want = validation_default["partial_50_s091"][key], ref["partial_50_s091"][key]
        assert abs(got / want - 1.0) < DEFAULT_SPREAD["front_rel_band"], (key, got, want)


def _judge(committed, low, high, got, band):
    """Issue 13's verdict on a re-run value: where the committed value is clear of the
    target band [low, high] by more than ``band`` (what summation order alone moves it),
    the re-run must land on the same side; nearer an edge than that, only its value is
    checked (by the caller), since a build of other summation order may fall either side."""
    if low + band < committed < high - band:
        assert low < got < high, ("met, now missed", got, low, high)
    elif committed < low - band or committed > high + band:
        assert not (low < got < high), ("missed, now met", got, low, high)


def test_default_full_depth_froude_number_against_the_dns(validation_default):
    # against the DNS (independent of this code): the committed F_H 0.465 / 0.475 / 0.453 for
    # s = 0.91 / 0.95 / 0.976 (-2.5 / -0.4 / -5.0 % against 0.477; 2026-12-21, seventeenth session:
    # the dummy gate the default, released as laid out; with the force gate 0.464 / 0.488 / 0.469,
    # docs/formulation.md; without the split 0.455 / 0.465 / 0.432, docs/validation/sph2d_no_split;
    # the ninth session's diffusion as printed gave 0.463 / 0.465 / 0.460 from a heavy column it had
    # flattened, docs/formulation.md): issue 13's 5 % met at all three, each nearer the target's
    # edge than the two builds' spread (F_band 0.042), so _judge checks the values only; faster
    # than the paper's preset at s = 0.91 (its committed 0.379) by more than the spread
    lo, hi = 0.95 * FR_H_HAERTEL_FREE_SLIP, 1.05 * FR_H_HAERTEL_FREE_SLIP
    for name in ("full_s091", "full_s095", "full_s0976"):
        f = validation_default[name]["F_H"]
        assert abs(f - DEFAULT_REPORT[name]["F_H"]) < DEFAULT_SPREAD["F_band"], (name, f)
        _judge(DEFAULT_REPORT[name]["F_H"], lo, hi, f, DEFAULT_SPREAD["F_band"])
    assert validation_default["full_s091"]["F_H"] > PAPER_REPORT["full_s091"]["F_H"] + DEFAULT_SPREAD["F_band"]
    assert PHI_MAX_LOSS <= validation_default["full_s091"]["depth_over_H"] <= 0.5


def test_default_partial_depth_against_shin(validation_default):
    # against Shin et al. (independent), issue 13's 10 %: F_D met at D/H = 0.7, 0.5 and 1/3
    # (committed 0.553 / 0.627 / 0.640, -3.0 / +2.5 / -0.8 % against the theory at the lock's depth
    # as built); the D/H = 0.5 front met at t* = 4.95 (0.4105 m against 0.400, +2.6 %) and at
    # t* = 2.55 (0.2005 m against 0.220, -8.9 %; two more round-off samples 0.2005 / 0.2005 m;
    # 2026-12-21, seventeenth session, the dummy gate the default; docs/validation/sph2d; with the
    # force gate 0.197 m, -10.3 %).  The baseline build's values and the bands: measured.json
    # "default_300x30_build_spread"; within the spread of an edge _judge checks the values only
    from pysph_wrap.reference import shin_froude_d
    for d in (0.7, 0.5, 0.35):
        name = f"partial_{int(100 * d)}_s091"
        f = validation_default[name]["F_D"]
        assert abs(f - DEFAULT_REPORT[name]["F_D"]) < DEFAULT_SPREAD["F_band"], (d, f)
        ref = shin_froude_d(validation_default[name]["d_over_h"])   # as built: 1/3 for the 0.35 lock at 300x30
        _judge(DEFAULT_REPORT[name]["F_D"], 0.9 * ref, 1.1 * ref, f, DEFAULT_SPREAD["F_band"])
    for ts, x in SHIN_D05_FRONT:
        got = validation_default["partial_50_s091"][f"front_{ts}"]
        want = DEFAULT_REPORT["partial_50_s091"][f"front_{ts}"]
        band = DEFAULT_SPREAD["front_rel_band"]
        assert abs(got / want - 1.0) < band, (ts, got)
        _judge(want / x, 0.9, 1.1, got / x, band)


def test_convergence_full_depth_speeds_up_with_resolution(tmp_path_factory):
    # docs/convergence/report.md's first table (this build, 2026-12-22): s = 0.91, F_H at 200x20 /
    # 300x30 / 400x40, each within the preset's build spread (the build of 2026-12-15 gave
    # 0.326 / 0.391 / 0.395, the report's next section: +0.010 / -0.012 / -0.009); coarser is
    # slower by more than the largest difference two builds were measured to give one run (0.032)
    from pysph_wrap.study import convergence, report_table
    out = _study_dir(tmp_path_factory, "convergence")
    convergence(out, nx=(200, 300, 400), pairs=("s091",), threads=2, t_end_star=8, quiet=True)
    text = (out / "report.md").read_text()
    paper = lambda path: {int(r["resolution"].split("x")[0]): float(r["F_H"]) for r in report_table(path)
                          if r["s"] == "0.910" and r["formulation"] == "paper"}
    f, ref = paper(out / "report.md"), paper(DOCS / "convergence" / "report.md")
    assert set(f) == {200, 300, 400} <= set(ref)
    for n in f:
        assert abs(f[n] - ref[n]) < PAPER_SPREAD["F_band"], (n, f[n], ref[n])
    assert f[200] < f[300] - PAPER_SPREAD["largest_F_difference"], f
    assert "first order, F_inf" in text


def test_convergence_default_formulation_reaches_the_dns(tmp_path_factory):
    # docs/convergence/sph2d/report.md (2026-12-21, seventeenth session: the dummy gate the
    # default), s = 0.91, 200x20 to 600x60; re-run here to 400x40 (600x60 takes about 5 minutes
    # more): each within the spread of its committed value, and within 5 % of the DNS
    from pysph_wrap.study import convergence, report_table
    out = _study_dir(tmp_path_factory, "convergence_default")
    convergence(out, nx=(200, 300, 400), pairs=("s091",), forms=("sph2d",), threads=1, t_end_star=8,
                quiet=True)
    ref = {r["resolution"]: float(r["F_H"]) for r in report_table(DOCS / "convergence" / "sph2d" / "report.md")}
    f = {r["resolution"]: float(r["F_H"]) for r in report_table(out / "report.md") if r["formulation"] == "sph2d"}
    assert set(f) == {"200x20", "300x30", "400x40"} <= set(ref)
    for k in f:
        assert abs(f[k] - ref[k]) < F_SPREAD, (k, f[k], ref[k])
    # committed 0.443 / 0.464 / 0.476 / 0.475 at 200x20 / 300x30 / 400x40 / 600x60 (the force gate
    # 0.464 / 0.463 / 0.473 / 0.475, flat: its gap's push cancelled the deficit at 200x20): the
    # first-order fit F_inf 0.497 (+4.3 %), k = 2.1, the fit with the order free p = 2.5, F_inf 0.479
    # (+0.4 %); through the means of 17 round-off runs at 200x20-800x80 first order F_inf 0.490, k = 1.79,
    # p = 1.6, F_inf 0.482 (measured.json default_convergence_roundoff): issue 13's "k <= 1.5, or the
    # order above one, F_inf within 3 %" met on the fitted order (docs/formulation.md, "The dummy
    # gate is the locks' default").  Each re-run within the spread
    # of its committed value; the 5 % verdict judged where the committed value is clear of an edge
    # by more than that spread (_judge: 0.443 at 200x20 is 0.010 below 0.453, inside F_SPREAD)
    lo, hi = 0.95 * FR_H_HAERTEL_FREE_SLIP, 1.05 * FR_H_HAERTEL_FREE_SLIP
    for k in f:
        _judge(ref[k], lo, hi, f[k], F_SPREAD)


def _report_rows(path):
    """Rows of a committed stability report's table, by (s, formulation, resolution)."""
    from pysph_wrap.study import report_table
    return {(r["s"], r["formulation"], r["resolution"]): r for r in report_table(path)}


#: what a re-run of the static tank may differ from its committed report by: what summation
#: order alone changed (the baseline build against the committed x86-64-v3 runs; the
#: largest displacement of a tank that holds moved by up to 36 %, tests/baselines/measured.json
#: "stability_build_spread"; the 3 dp onset of an overturning tank by 0.61 s between the builds of
#: 2026-12-15 and 2026-12-22); the x86-64-v3 build re-runs its own report bit for bit
_SPREAD = measured("stability_build_spread")
ONSET_SPREAD = _SPREAD["onset_band_s"]        # s, the 3 dp onset of a tank that overturns
LARGEST_SPREAD = _SPREAD["largest_rel_band"]  # relative, the largest RMS displacement of one that holds


def _check_stability_rows(out, ref_rows, names):
    """Every committed row re-run: the same verdict (3 dp reached or not), the 3 dp onset
    within ONSET_SPREAD, the largest displacement of a tank that holds within LARGEST_SPREAD,
    and the wrong-side fraction of one that overturns above 5 %."""
    from pysph_wrap.io import load
    from pysph_wrap.study import interface_displacement
    checked = 0
    for (s, form, resol), r in ref_rows.items():
        name = names(s, form, resol)
        res = load(out / "runs" / name)
        dp = res.meta["dp"]
        t, d, wrong = interface_displacement(res, dp)
        over = np.nonzero(d > 3 * dp)[0]
        if r["3 dp"].startswith("none"):
            assert len(over) == 0, (name, "overturns now", t[over[0]])
            assert abs(d.max() / dp / float(r["largest (dp)"]) - 1.0) < LARGEST_SPREAD, (name, d.max() / dp, r)
        else:
            assert len(over) > 0, (name, "no longer overturns", d.max() / dp)
            assert abs(t[over[0]] - float(r["3 dp"])) < ONSET_SPREAD, (name, t[over[0]], r["3 dp"])
            assert wrong[-1] > 0.05, (name, wrong[-1])
        checked += 1
    return checked


_PAIR = {"0.976": "s0976", "0.950": "s095", "0.910": "s091"}


def test_stability_static_tank(tmp_path_factory):
    # docs/stability/report.md (this build, 2026-12-22), all 12 rows (three density ratios, 60x30
    # and 90x45, the paper's forms and the volume-weighted ones): s = 0.91 holds (largest
    # 1.13-1.53 dp), s = 0.95 and 0.976 overturn at 90x45 from t = 2.0-2.9 s, and s = 0.976 with
    # multiphase at 60x30
    from pysph_wrap.study import stability
    out = _study_dir(tmp_path_factory, "stability")
    stability(out, nx=(60, 90), pairs=("s0976", "s095", "s091"), forms=("paper", "multiphase"), threads=2, quiet=True)
    ref = _report_rows(DOCS / "stability" / "report.md")
    assert len(ref) == 12
    names = lambda s, form, resol: f"{_PAIR[s]}_{resol.split('x')[0]}" + ("" if form == "paper" else f"_{form}")
    assert _check_stability_rows(out, ref, names) == 12


def test_stability_default_formulation_holds_the_tank(tmp_path_factory):
    # docs/stability/sph2d (30 s, s = 0.976 / 0.95 / 0.91 at 60x30 and 90x45): every tank holds,
    # nothing on the wrong side; and issue 13's target itself: within 1 dp RMS
    from pysph_wrap.io import load
    from pysph_wrap.study import interface_displacement, stability
    out = _study_dir(tmp_path_factory, "stability_default")
    stability(out, nx=(60, 90), pairs=("s0976", "s095", "s091"), forms=("sph2d",), t_end=30.0, threads=2,
              quiet=True)
    ref = _report_rows(DOCS / "stability" / "sph2d" / "report.md")
    assert len(ref) == 6
    names = lambda s, form, resol: f"{_PAIR[s]}_{resol.split('x')[0]}_sph2d"
    assert _check_stability_rows(out, ref, names) == 6
    for (s, _, resol) in ref:
        res = load(out / "runs" / names(s, "sph2d", resol))
        t, d, wrong = interface_displacement(res, res.meta["dp"])
        assert t[-1] > 29.9 and d.max() < res.meta["dp"] and wrong[-1] < 0.002, (s, resol, d.max())


@pytest.mark.parametrize("name", ["lock_exchange", "lock_exchange_partial", "dam_break", "lock_exchange_slope"])
def test_shipped_case_as_shipped(tmp_path_factory, name):
    # each case file as shipped runs to the end its header names, and its numbers are the header's
    from pysph_wrap import run
    from pysph_wrap.analysis import summary
    case = Path(__file__).resolve().parent.parent / "cases" / f"{name}.nml"
    res = run(case, _study_dir(tmp_path_factory, f"case_{name}") / "out", quiet=True, threads=2, overwrite=True)
    s = summary(res)
    assert s["status"] == "done" and s["stop_reason"] in ("t_end", "front_at_wall"), s
    if name == "lock_exchange":          # the default formulation at 300x30: validate --formulation
        # sph2d's s = 0.91 run, the header's source (docs/validation/sph2d: 0.1954 m/s, 2026-12-21,
        # seventeenth session, the dummy gate the default; 0.1951 m/s with the force gate, 0.1912 m/s
        # without the split; the paper's preset gives the paper's 0.164)
        want = json.loads((DOCS / "validation" / "sph2d" / "results.json").read_text())["full_s091"]["U"]
        assert abs(s["front_speed"] / want - 1.0) < 0.03, (s["front_speed"], want)
    if name == "dam_break":              # header: Z(T = 3) +8.2 %, dZ/dT +5.3 % against Martin & Moyce
        assert abs(s["surge_Z_at_T3"] / s["surge_Z_at_T3_reference"] - 1.0) < 0.10, s
    if name == "lock_exchange_slope":    # header: 0.172 m/s over 1H-4H, at the wall at t = 3.77 s
        assert abs(s["front_speed"] / 0.172 - 1.0) < 0.05, s


def test_no_slip_bed_against_the_dns(tmp_path_factory):
    # issue 13: with a no-slip bed, F_H within 5 % of Haertel et al.'s 0.406 (Re_H = 3162).
    # Measured (docs/no_slip/results.json, scripts/no_slip_study.py --samples 3, 300x30, nu matched
    # to the DNS's Re_H; 2026-12-21, eighteenth session: the no-slip dummies' ghost velocity per
    # pair, wall_ghost_velocity = 'morris', the viscosity on all pairs at the wall): no slip
    # 0.414 +- 0.0001 (+2.0 %; nine samples of both builds of the pair loops 0.415 +- 0.0017,
    # measured.json "no_slip_300x30_F_H", whose 4 sd band, 0.0068, the re-run must fall in and the
    # target is judged with: the mean is 0.011 clear of the edge 0.426), free slip 0.463 +- 0.0013
    # (-2.9 %; no wall viscosity, so the runs of before bit for bit): the switch slows the current
    # by 10.5 %, the DNS's no-slip bed by 15 %.  With Adami et al.'s mirrored ghost velocity, the
    # default before, 0.431 (+6.3 %, missed; docs/no_slip/results_adami_ghost.json); with the force
    # gate 0.431 / 0.478 (results_force_gate.json); with the viscosity on approaching pairs, half
    # eq. 8's nu in shear, 0.455 (results_approaching.json).  One run each here
    import subprocess
    import sys
    out = _study_dir(tmp_path_factory, "no_slip")
    script = Path(__file__).resolve().parent.parent / "scripts" / "no_slip_study.py"
    subprocess.run([sys.executable, str(script), "--out", str(out)], check=True, capture_output=True)
    got = json.loads((out / "results.json").read_text())
    ref = json.loads((DOCS / "no_slip" / "results.json").read_text())
    spread = measured("no_slip_300x30_F_H")
    bands = {"free_slip": DEFAULT_SPREAD["F_band"], "no_slip": spread["band"]}
    for name, pairs in (("free_slip", "approaching"), ("no_slip", "all")):
        assert got[name]["status"] == "done", (name, got)
        assert got[name]["viscosity_pairs"] == pairs, (name, got[name]["viscosity_pairs"])
    assert abs(got["free_slip"]["F_H"] - ref["free_slip"]["F_H"]) < bands["free_slip"], got["free_slip"]
    assert abs(got["no_slip"]["F_H"] - spread["value"]) < bands["no_slip"], (got["no_slip"], spread["value"])
    assert got["no_slip"]["F_H"] < got["free_slip"]["F_H"] - 0.03     # the bed slows it (by 0.049 measured)
    _judge(spread["value"], 0.95 * FR_H_HAERTEL_NO_SLIP, 1.05 * FR_H_HAERTEL_NO_SLIP, got["no_slip"]["F_H"],
           bands["no_slip"])


def test_ingredient_chart_reproduces_its_report(tmp_path_factory):
    # docs/ingredients (scripts/ingredient_chart.py): the full-depth s = 0.91 lock at 200x20 along
    # the ladder paper -> +walls -> +density -> +h2 -> +hydrostatic -> +xsph-off -> +split -> the
    # default (the dummy gate), run again: each rung's F within
    # F_SPREAD of the committed one, and what the report concludes from them still true: the
    # walls and h = 2 dp each raise F by more than F_SPREAD, the default ends nearer the DNS
    import importlib.util
    import math
    root = Path(__file__).resolve().parent.parent
    spec = importlib.util.spec_from_file_location("ingredient_chart", root / "scripts" / "ingredient_chart.py")
    chart = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(chart)
    from pysph_wrap.study import INGREDIENTS, measure, run_all
    ref = {r["form"]: r["F"] for r in json.loads((DOCS / "ingredients" / "results.json").read_text())
           if r["scene"] == "full_s091" and r["nx"] == 200}
    if "+hydrostatic" not in ref:
        # (the committed chart, 2026-12-20 eighth session, predates the hydrostatic EOS: its
        # 'sph2d' rung is the default before it, and the '+hydrostatic' rung is missing)
        pytest.skip("docs/ingredients predates the hydrostatic EOS: regenerate it with scripts/ingredient_chart.py")
    out = _study_dir(tmp_path_factory, "ingredients")
    jobs = [j for j in chart.plan([200], 2500) if j[1] == "full_s091"]
    done = run_all([(name, case, out / name) for name, _, _, _, case in jobs], 1, quiet=True)
    got = {form: measure(done[name])["F_H"] for name, _, form, _, _ in jobs}
    assert set(got) == set(ref) == set(INGREDIENTS)
    for form in INGREDIENTS:
        assert math.isfinite(got[form]) and abs(got[form] - ref[form]) < F_SPREAD, (form, got[form], ref[form])
    assert got["+walls"] - got["paper"] > F_SPREAD and got["+h2"] - got["+density"] > F_SPREAD, got
    assert abs(got["sph2d"] - FR_H_HAERTEL_FREE_SLIP) < abs(got["paper"] - FR_H_HAERTEL_FREE_SLIP), got


def test_closed_channel_reproduces_its_report(tmp_path_factory):
    # scripts/closed_channel_study.py's full-depth runs with the split (300x30, s = 0.91 / 0.95 /
    # 0.976; about 2 minutes with 2 threads) against docs/closed_channel/results.json, and against
    # the DNS (independent of this code): issue 13's 5 % (committed +3.2 / +1.0 / +1.1 %).  The
    # band: the split's round-off spread at 200x20 is 0.0002 (tests/test_closed_channel.py); two
    # builds of the first lid code, which differ in round-off only, gave 0.477 / 0.482 at s = 0.976
    # (docs/formulation.md), so 0.01
    import sys
    sys.path.insert(0, str(DOCS.parent / "scripts"))
    from closed_channel_study import one
    out = _study_dir(tmp_path_factory, "closed_channel")
    ref = {r["s"]: r for r in json.loads((DOCS / "closed_channel" / "results.json").read_text())["rows"]
           if r["pressure_split"] and r["nx"] == 300}
    for s in (0.91, 0.95, 0.976):
        got = one(out, s, 300, True, 2)
        assert abs(got["F_H"] - ref[s]["F_H"]) < 0.01, (s, got["F_H"], ref[s]["F_H"])
        assert abs(got["F_H"] / FR_H_HAERTEL_FREE_SLIP - 1.0) < 0.05, (s, got["F_H"])
        assert abs(got["F_light"] - got["F_H"]) < 0.03, (s, got["F_H"], got["F_light"])


def test_default_without_the_split_reproduces_its_report(tmp_path_factory):
    # the default without the pressure split (study formulation 'sph2d-no-split', the default until
    # 2026-12-21, docs/validation/sph2d_no_split), s = 0.976 at 300x30 as validate runs it (about 1.5
    # minutes): the committed 0.432, within the spread its two builds showed (measured.json
    # "default_300x30_build_spread", measured on it); and the ablation's point against the DNS:
    # issue 13's 5 %, which the default meets with the split (docs/validation/sph2d), missed
    # without it: the committed run and its four round-off samples (0.419-0.443, measured.json
    # "default_300x30_roundoff") all below 0.95 x 0.477 = 0.453
    from pysph_wrap.study import _case, measure, run_or_reuse, validation_runs
    out = _study_dir(tmp_path_factory, "no_split_free_surface")
    pair, d = validation_runs()["full_s0976"]
    res = run_or_reuse(_case(pair, d, 300, 12.0, None, "sph2d-no-split"), out / "full_s0976", threads=2)
    got = measure(res)["F_H"]
    want = json.loads((DOCS / "validation" / "sph2d_no_split" / "results.json").read_text())["full_s0976"]["F_H"]
    band = measured("default_300x30_build_spread")["force_gate"]["before_split"]["F_band"]
    assert abs(got - want) < band, (got, want)
    assert got < 0.95 * FR_H_HAERTEL_FREE_SLIP, got
