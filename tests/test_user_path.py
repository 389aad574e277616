"""The user's path through the CLI and the Python API, as the docs describe it:
every shipped case (coarsened) through run, summary (text and --json) and plot;
summaries that fit the scene; failed and interrupted runs; the front fit's
caveats; stop_at_wall; resume from a Case; figures; messages."""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import measured
from pysph_wrap import Case, SPHError, check, find_executable, load, run
from pysph_wrap.analysis import hydrostatic_deviation_window, summary

ROOT = Path(__file__).resolve().parent.parent
CASES = sorted((ROOT / "cases").glob("*.nml"))


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "pysph_wrap", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=600)


def coarse(path, tmp_path):
    """A shipped case at 2.5 x its spacing (block edges stay on the lattice), 300 settling steps, 0.25 s."""
    c = Case.read(path)
    c["scene"]["dp"] = float(c["scene"]["dp"]) * 2.5
    c["numerics"]["settle_steps"] = 300
    c["run"].pop("t_end_star", None)
    c["run"].update({"t_end": 0.25, "snapshot_dt": 0.125})
    return c.write(tmp_path / f"{path.stem}.nml")


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_every_shipped_case_through_run_summary_and_plot(tmp_path, path):
    case = coarse(path, tmp_path)
    out = tmp_path / "out"
    r = cli("run", case, "--out", out, "--threads", "2")
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr + r.stdout
    kind = load(out).meta["scene_kind"]
    s = cli("summary", out)
    assert s.returncode == 0 and "Traceback" not in s.stderr, s.stderr
    j = json.loads(cli("summary", out, "--json").stdout)
    assert j["scene_kind"] == kind and j["status"] == "done"
    if kind == "lock_exchange":
        assert j["front_speed"] is not None and "fit_window_reached" in j and "Froude F_H" in s.stdout
    elif kind == "dam_break":
        assert j["surge_Z_final"] > 1.0 and "surge front" in s.stdout and j["froude_H"] is None
    else:
        assert j["peak_speed_over_sqrt_gH"] is not None and j["froude_H"] is None and "Froude" not in s.stdout
        if kind == "stratified_tank":
            assert "interface_rms_max_dp" in j
    p = cli("plot", out)
    assert p.returncode == 0, p.stderr
    assert (out / "snapshot.png").exists()
    assert (out / "fronts.png").exists() == (kind in ("lock_exchange", "dam_break"))


def _lock(tmp_path, **run_keys):
    c = Case.lock_exchange(s=0.91, nx=100, t_end=2.0, stop_at_wall=False, snapshot_dt=0.5)
    c["numerics"]["settle_steps"] = 1000
    c["run"].update(run_keys)
    return c


def test_a_failed_run_is_summarised_and_its_last_good_state_plotted(tmp_path):
    case = _lock(tmp_path)
    case["phases"]["nu"] = [1.0, 1.0]
    path = case.write(tmp_path / "case.nml")
    out = tmp_path / "out"
    r = cli("run", path, "--out", out, "--threads", "2")
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "times water's" in check(path)[0]                     # nu = 1 m^2/s is warned about
    s = cli("summary", out)
    assert s.returncode == 0 and "failed" in s.stdout and "run failed at" in s.stdout and "last_good.bin" in s.stdout
    assert "last dt" not in s.stdout
    p = cli("plot", out)
    assert p.returncode == 0 and (out / "last_good.png").exists(), p.stderr


def test_an_interrupted_run_says_how_to_resume_and_resumes_from_a_case(tmp_path):
    case = _lock(tmp_path, checkpoint_every=50, t_end=1.0)
    path = case.write(tmp_path / "case.nml")
    out = tmp_path / "out"
    proc = subprocess.Popen([find_executable(), str(path), str(out), "--threads", "1", "--quiet"],
                            stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not (out / "checkpoint.bin").exists() and time.time() - t0 < 60:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=60)
    assert proc.returncode == 4
    s = cli("summary", out)
    assert "interrupted" in s.stdout and "--resume" in s.stdout and "()" not in s.stdout.splitlines()[0]
    # resume through the API with the Case re-read from its file (re-serialised by f90nml)
    res = run(Case.read(path), out, resume=True, quiet=True, threads=2)
    assert res.meta["status"] == "done"
    assert res.meta["threads_history"] == [1, 2]
    whole = run(case, tmp_path / "whole", quiet=True, threads=2)
    assert (out / "series.csv").read_bytes() == (tmp_path / "whole" / "series.csv").read_bytes()


def test_the_front_fit_says_when_its_window_was_not_reached(tmp_path):
    res = run(_lock(tmp_path, t_end=1.0), tmp_path / "short", quiet=True, threads=2)
    s = summary(res)
    assert s["fit_window_reached"] is False and s["fit_note"], s
    txt = cli("summary", res.path).stdout
    assert "caution" in txt


def test_lock_depth_is_the_laid_out_depth_and_off_lattice_blocks_are_warned(tmp_path):
    # D = 0.07 m at dp = 2/140: 4.9 rows, laid out as 5 (0.0714 m)
    c = Case.lock_exchange(s=0.91, nx=140, d_over_h=0.35, t_end=0.001, stop_at_wall=False)
    c["numerics"]["settle_steps"] = 0
    c["scene"]["block_y1"] = [0.07] + list(c["scene"]["block_y1"][1:])
    c["scene"]["block_y0"] = [0.0, 0.07] + list(c["scene"]["block_y0"][2:])
    warns = check(c)
    assert any("block 1 is" in w and "laid out as 70 x 5 particles" in w for w in warns), warns
    res = run(c, tmp_path / "d", quiet=True, threads=1)
    assert res.meta["lock_depth"] == pytest.approx(5 * 2.0 / 140, rel=1e-12)


def test_lid_is_refused_with_force_walls_or_over_an_air_gap(tmp_path):
    check(Case.lock_exchange(s=0.91, nx=60, t_end=0.1, lid=True))   # dummy walls, the fluid filling the tank
    c = Case.lock_exchange(s=0.91, nx=60, t_end=0.1, lid=True, formulation="paper")
    with pytest.raises(SPHError, match="lid = .true. needs the dummy walls"):
        check(c)
    c = Case.lock_exchange(s=0.91, nx=60, t_end=0.1, lid=True)
    c["scene"]["tank_height"] = 0.25
    with pytest.raises(SPHError, match="lid = .true. needs the fluid to fill the tank"):
        check(c)


def test_stop_at_wall_ends_a_full_depth_lock(tmp_path):
    # 100x10, s = 0.91: the fronts stall 0.11-0.13 m short of the walls, within 0.6 H + 2h
    c = Case.lock_exchange(s=0.91, nx=100, t_end=30.0, stop_at_wall=True, snapshot_dt=5.0)
    c["numerics"]["settle_steps"] = 1000
    res = run(c, tmp_path / "w", quiet=True, threads=2)
    m = res.meta
    assert m["stop_reason"] == "front_at_wall" and m["t_final"] < 15.0, (m["stop_reason"], m["t_final"])
    gap = m["wall_gap"]
    assert gap == pytest.approx(0.6 * 0.2 + 2 * m["h0"], rel=1e-12)
    reach = max(res.series["front_heavy"][-1], res.series["front_light"][-1])
    assert reach >= (m["tank_length"] - m["gate_x"]) - gap - 1e-12


def test_figures(tmp_path):
    res = run(_lock(tmp_path, t_end=1.0), tmp_path / "f", quiet=True, threads=2)
    assert cli("plot", res.path, "--t", "0.5", "--field", "p").returncode == 0
    assert (res.path / "snapshot_t0.5.png").exists()
    bad = cli("plot", res.path, "--t", "99")
    assert bad.returncode == 1 and "outside the snapshots" in bad.stderr and "Traceback" not in bad.stderr
    # --overwrite leaves no figure of the run it replaces
    run(_lock(tmp_path, t_end=0.5), res.path, quiet=True, threads=2, overwrite=True)
    assert not (res.path / "snapshot_t0.5.png").exists()
    from pysph_wrap.plots import phase_names
    water = run(Case.water_column(H=0.1, L=0.2, nx=20, t_end=0.05), tmp_path / "wc", quiet=True, threads=1)
    assert phase_names(water) == ["water"] and phase_names(res) == ["heavy", "light"]


def test_python_api_messages(tmp_path):
    c = Case.lock_exchange(s=0.91, nx=60, t_end=0.1)
    assert "&scene" in str(c) and "tank_length" in str(c) and "Case(" in repr(c)
    with pytest.raises(SPHError, match="unknown namelist group 'numeric'.*numerics"):
        c.with_values(numeric={"alpha": 0.1})
    typo = c.with_values(numerics={"alpah": 0.1})
    with pytest.raises(SPHError) as e:
        check(typo)
    assert "<the Case built in Python>" in str(e.value) and "/tmp" not in str(e.value)
    with pytest.raises(SPHError, match=r'unknown key "cfl" \(it belongs in &numerics\)'):
        check(c.with_values(run={"cfl": 0.5}))
    assert any("time scales" in w for w in check(c.with_values(run={"t_end": 1000.0})))
    r = subprocess.run([find_executable(), "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("sph2d 0.1.0")


def test_water_column_as_shipped_does_what_its_header_says(tmp_path):
    # header: at rest (peak speed 0.00031 sqrt(gH), the same to 10 digits in 4 runs that differ
    # in round-off only, 2026-12-20; 0.0043 with h = 1.5 dp and XSPH before the default changed),
    # hydrostatic (4 dp cells within 0.10 %), nothing leaves the tank; the band is two-sided, a
    # factor of about 2 either way (the paper's preset moved at 0.13, issue 13's target is 0.01)
    res = run(ROOT / "cases" / "water_column.nml", tmp_path / "wc", quiet=True, threads=2)
    s = summary(res)
    assert 0.00015 < s["peak_speed_over_sqrt_gH"] < 0.0007, s["peak_speed_over_sqrt_gH"]
    assert s["hydrostatic_cells"] < 0.004, s["hydrostatic_cells"]
    last = res.snapshot(len(res.snapshot_paths) - 1)
    assert last.x.min() > 0 and last.x.max() < res.meta["tank_length"] and last.y.min() > 0


def test_static_stratified_as_shipped_does_what_its_header_says(tmp_path):
    # header (default formulation, h = 2 dp, no XSPH, the hydrostatic EOS, the density diffusion
    # without its hydrostatic part and off where the kernel is cut, 1,000 settling steps, the
    # pressure split; 3 runs that differ in round-off only, 2026-12-21, fifteenth session, the same
    # to 11 digits): the interface holds at s = 0.91 (RMS 2.2e-4 dp, none on the wrong side), the
    # pressure field averaged over the last +-4 s (9 snapshots) 0.020 % off hydrostatic (4 dp cells;
    # measured.json; without the split 0.045 %), peak speed 0.0028 sqrt(gH); the bands are
    # two-sided, about a factor of 2 either way (the diffusion as printed,
    # the ninth session's default: 5.2e-4 dp, 1.25 %, 0.0045 sqrt(gH); eq. 12 as printed before
    # that: 6e-5 dp, 0.050 %, 0.00066 sqrt(gH); h = 1.5 dp and XSPH before that:
    # 0.39-0.46 dp, 0.08-0.17 %, 0.014-0.021 sqrt(gH)).
    # The paper's preset: 1.05 dp, 0.6 % on the wrong side, 0.7 % (last snapshot), 0.11
    res = run(ROOT / "cases" / "static_stratified.nml", tmp_path / "ss", quiet=True, threads=2)
    s = summary(res)
    assert 1e-4 < s["interface_rms_max_dp"] < 4.5e-4, s["interface_rms_max_dp"]
    assert s["interface_wrong_side_final"] < 0.002, s["interface_wrong_side_final"]
    t_last = res.snapshot_times()[-1]
    window = hydrostatic_deviation_window(res, t_last, 4.0, gravity=res.meta["gravity"])
    assert window["snapshots"] == 9, window
    ref = measured("static_stratified_pressure_window")
    assert window["median_cells"] == pytest.approx(ref["value"], abs=ref["band"]), window
    assert 0.0014 < s["peak_speed_over_sqrt_gH"] < 0.006, s["peak_speed_over_sqrt_gH"]


@pytest.mark.parametrize("method", ["exe", "extension"])
def test_extending_a_finished_run_is_bit_identical_to_one_longer_run(tmp_path, method):
    def lock(t_end):
        c = Case.lock_exchange(s=0.91, nx=60, t_end=t_end, stop_at_wall=False, snapshot_dt=0.1)
        c["numerics"]["settle_steps"] = 100
        return c
    out, whole = tmp_path / "ext", tmp_path / "whole"
    run(lock(0.25), out, quiet=True, threads=2, method=method)
    assert (out / "extend.bin").exists()
    with pytest.raises(SPHError, match="the end time is already past"):
        run(lock(0.25), out, quiet=True, extend=True, method=method)
    with pytest.raises(SPHError, match=r"&numerics alpha differs"):
        run(lock(0.5).with_values(numerics={"alpha": 0.1}), out, quiet=True, extend=True, method=method)
    ext = run(lock(0.5), out, quiet=True, threads=1, extend=True, method=method)
    ref = run(lock(0.5), whole, quiet=True, threads=2, method=method)
    assert ext.meta["status"] == "done" and ext.meta["t_final"] == pytest.approx(0.5)
    assert (out / "series.csv").read_bytes() == (whole / "series.csv").read_bytes()
    assert [p.name for p in ext.snapshot_paths] == [p.name for p in ref.snapshot_paths]
    for a, b in zip(ext.snapshot_paths, ref.snapshot_paths):
        assert a.read_bytes() == b.read_bytes(), a.name
    assert Case.read(out / "case.nml").values() == lock(0.5).values()


def test_commands_and_the_api_work_from_the_repository_root(tmp_path):
    # from the root the source folder pysph_wrap/ shadows the installed package, which alone
    # holds the compiled extension: the package looks for it there too
    r = cli("check", "cases/lock_exchange.nml", cwd=ROOT)
    assert r.returncode == 0 and "ok" in r.stdout, r.stderr
    script = ("from pysph_wrap import Case, check, run\n"
              "c = Case.lock_exchange(s=0.91, H=0.06, L=0.6, nx=60, t_end=0.005)\n"
              "c['numerics']['settle_steps'] = 5\n"
              "check(c)\n"
              f"print(run(c, {str(tmp_path / 'ext')!r}, method='extension', quiet=True).meta['status'])\n")
    p = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and p.stdout.strip().endswith("done"), p.stderr
    e = cli("run", "cases/water_column.nml", "--out", tmp_path / "wc", "--method", "extension", cwd=ROOT)
    assert e.returncode == 0 and "not built" not in e.stderr, e.stderr
