"""Faults during a run: checkpoints, SIGTERM/SIGKILL and resume (bit-identical),
clean failures, damaged output detected."""
import json
import random
import signal
import subprocess
import time

import numpy as np
import pytest

from pysph_wrap import Case, SPHError, find_executable, load, run
from pysph_wrap.io import read_snapshot

FIELDS = ("x", "y", "u", "v", "rho", "p", "h", "mass", "phase", "id")


def small_case(tmp_path, **numerics):
    case = Case.lock_exchange(s=0.91, H=0.1, L=1.0, nx=100, t_end=0.3)
    case["numerics"]["settle_steps"] = 1000
    case["numerics"].update(numerics)
    case["run"]["checkpoint_every"] = 40
    case["run"]["snapshot_dt"] = 0.05
    return case.write(tmp_path / "case.nml")


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    path = small_case(d)
    t0 = time.time()
    subprocess.run([find_executable(), str(path), str(d / "out"), "--threads", "1", "--quiet"], check=True)
    return path, d / "out", time.time() - t0


def assert_same_run(a_dir, b_dir):
    a, b = load(a_dir), load(b_dir)
    assert len(a.snapshot_paths) == len(b.snapshot_paths)
    for k in range(len(a.snapshot_paths)):
        sa, sb = a.snapshot(k), b.snapshot(k)
        for f in FIELDS:
            assert np.array_equal(getattr(sa, f), getattr(sb, f)), (k, f)
    # the time series: no duplicated or missing rows, byte for byte
    assert (a_dir / "series.csv").read_bytes() == (b_dir / "series.csv").read_bytes()


def _checkpoint_step(path):
    """The total step (settling + run) a checkpoint holds (its layout: fortran/io/sph_checkpoint.f90)."""
    raw = path.read_bytes()
    tlen = int(np.frombuffer(raw, "<i8", 1, 24)[0])
    step, settle = np.frombuffer(raw, "<i8", 2, 32 + tlen)
    return int(step + settle)


@pytest.mark.parametrize("seed, phase", [(1, "settling"), (2, "run"), (3, "run")])
def test_sigkill_at_a_random_moment_then_resume_is_bit_identical(reference, tmp_path, seed, phase):
    path, ref_dir, ref_time = reference
    exe = find_executable()
    out = tmp_path / "out"
    rng = random.Random(seed)
    p = subprocess.Popen([exe, str(path), str(out), "--threads", "1", "--quiet"])
    while not (out / "checkpoint.bin").exists():   # a kill before the first checkpoint leaves nothing to resume
        time.sleep(0.01)
    settle = json.loads((ref_dir / "meta.json").read_text())["settle_steps"]
    if phase == "run":                               # a checkpoint of the run phase (after the gate)
        while p.poll() is None:
            try:
                if _checkpoint_step(out / "checkpoint.bin") > settle:
                    break
            except (OSError, ValueError):           # (being replaced: read it again)
                pass
            time.sleep(0.002)
        time.sleep(rng.uniform(0.0, 0.05) * ref_time)
    else:
        time.sleep(rng.uniform(0.0, 0.3) * ref_time)
    p.send_signal(signal.SIGKILL)
    assert p.wait() == -signal.SIGKILL
    first = _checkpoint_step(out / "checkpoint.bin")
    assert first > 0
    assert (first > settle) == (phase == "run"), (first, settle)
    # resume (with another thread count: results do not depend on it), killed once more, resumed
    p = subprocess.Popen([exe, str(path), str(out), "--threads", "2", "--quiet", "--resume"])
    time.sleep(rng.uniform(0.05, 0.2) * ref_time)
    p.send_signal(signal.SIGKILL)
    p.wait()
    # (it may have finished first, or been killed after writing its last output)
    if json.loads((out / "meta.json").read_text())["status"] != "done":
        r = subprocess.run([exe, str(path), str(out), "--threads", "1", "--quiet", "--resume"],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    meta = json.loads((out / "meta.json").read_text())
    assert meta["status"] == "done"
    assert not (out / "checkpoint.bin").exists()
    # it continued from the checkpoint it was killed after (a restart from scratch would not say so)
    assert meta["resumed_from"] and meta["resumed_from"][0] == first, (meta["resumed_from"], first)
    assert_same_run(ref_dir, out)


def test_sigterm_writes_a_checkpoint_and_says_how_to_resume(reference, tmp_path):
    path, ref_dir, ref_time = reference
    exe = find_executable()
    out = tmp_path / "out"
    p = subprocess.Popen([exe, str(path), str(out), "--threads", "1", "--quiet"], stderr=subprocess.PIPE, text=True)
    time.sleep(0.5 * ref_time)
    p.send_signal(signal.SIGTERM)
    err = p.stderr.read()
    assert p.wait() == 4
    assert "interrupted by signal 15" in err and "--resume" in err
    assert (out / "checkpoint.bin").exists()
    assert json.loads((out / "meta.json").read_text())["status"] == "interrupted"
    res = run(path, out, quiet=True, resume=True, method="extension", to_hdf5=False)
    assert res.meta["status"] == "done"
    assert_same_run(ref_dir, out)


def test_resume_errors(reference, tmp_path):
    path, ref_dir, _ = reference
    with pytest.raises(SPHError, match="the run is complete"):
        run(path, ref_dir, quiet=True, resume=True, to_hdf5=False)   # finished: nothing to resume
    with pytest.raises(SPHError, match="no run to resume"):
        run(path, tmp_path / "empty", quiet=True, resume=True, to_hdf5=False)
    out = tmp_path / "out"
    p = subprocess.Popen([find_executable(), str(path), str(out), "--threads", "1", "--quiet"])
    while not (out / "checkpoint.bin").exists():
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    other = tmp_path / "other.nml"
    other.write_text(path.read_text().replace("0.91", "0.95").replace("910.0", "950.0"))
    with pytest.raises(SPHError, match="another case"):
        run(other, out, quiet=True, resume=True, to_hdf5=False)
    (out / "checkpoint.bin").write_bytes((out / "checkpoint.bin").read_bytes()[:1000])
    with pytest.raises(SPHError, match="cannot read the checkpoint"):
        run(path, out, quiet=True, resume=True, to_hdf5=False)


def test_blow_up_stops_with_a_message_naming_the_particle(tmp_path):
    # a sound speed of 0.3 m/s: with the force gate the hydrostatic compression leaves the sane
    # density band at settling step 2; with the default's dummy gate the step diverges at settling
    # step 14 (positions not finite), which the message says as such, with the density, instead of
    # "left the tank at (NaN, NaN)" (measured 2026-12-21)
    path = small_case(tmp_path, sound_speed=0.3)
    r = subprocess.run([find_executable(), str(path), str(tmp_path / "out"), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "run failed at settling step" in r.stderr and "particle" in r.stderr and "phase" in r.stderr
    assert "rho/rho0" in r.stderr
    meta = json.loads((tmp_path / "out" / "meta.json").read_text())
    assert meta["status"] == "failed" and "rho/rho0" in meta["message"]
    assert (tmp_path / "out" / "series.csv").exists()


def test_truncated_snapshot_is_reported(reference, tmp_path):
    _, ref_dir, _ = reference
    snap = sorted(ref_dir.glob("snap_*.bin"))[1].read_bytes()
    bad = tmp_path / "snap_000000.bin"
    bad.write_bytes(snap[: len(snap) // 2])
    with pytest.raises(SPHError, match="truncated"):
        read_snapshot(bad)
    bad.write_bytes(b"not a snapshot at all")
    with pytest.raises(SPHError, match="not an sph2d snapshot"):
        read_snapshot(bad)


@pytest.mark.parametrize("step", [500, 1100])      # during settling and during the run
def test_planted_nan_stops_the_run_and_keeps_the_last_good_state(tmp_path, step):
    path = small_case(tmp_path)
    path.write_text(path.read_text().replace("&run", f"&run\n    inject_nan_step = {step}", 1))
    out = tmp_path / "out"
    r = subprocess.run([find_executable(), str(path), str(out), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    stage = "settling step" if step <= 1000 else "step"
    assert f"run failed at {stage} " in r.stderr and "particle" in r.stderr and "phase" in r.stderr
    assert "NaN" in r.stderr and "last_good.bin" in r.stderr
    res = load(out)
    good = res.last_good
    assert good is not None and np.all(np.isfinite(good.u)) and np.all(np.isfinite(good.x))
    assert res.meta["status"] == "failed" and "NaN" in res.meta["message"]
    rows = res.series if step > 1000 else res.settle_series
    assert len(rows["step"]) > 0 and np.all(np.isfinite(rows["ke_per_mass"]))


def test_full_disk_gives_a_clear_error_and_keeps_earlier_output(tmp_path):
    import os
    mnt = tmp_path / "tiny"
    mnt.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(mnt)],
                                           capture_output=True).returncode != 0:
        pytest.skip("needs root and tmpfs mounts to make a small full disk")
    try:
        case = Case.lock_exchange(s=0.91, H=0.1, L=1.0, nx=100, t_end=0.3)   # 78 kB snapshots
        case["numerics"]["settle_steps"] = 100
        case["run"]["snapshot_dt"] = 0.02
        path = case.write(tmp_path / "case.nml")
        r = subprocess.run([find_executable(), str(path), str(mnt / "out"), "--quiet"], capture_output=True, text=True)
        assert r.returncode == 3, r.stderr
        assert "disk full?" in r.stderr and "the earlier output is intact" in r.stderr
        res = load(mnt / "out")                       # meta.json is still valid JSON
        assert len(res.snapshot_paths) >= 1
        for k in range(len(res.snapshot_paths)):      # every snapshot in place is whole
            res.snapshot(k)
        assert not list((mnt / "out").glob("*.tmp"))
    finally:
        subprocess.run(["umount", str(mnt)])


def test_particle_thrown_out_of_the_tank_is_named(tmp_path):
    path = small_case(tmp_path)
    path.write_text(path.read_text().replace("&run", "&run\n    inject_escape_step = 1050", 1))
    r = subprocess.run([find_executable(), str(path), str(tmp_path / "out"), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "run failed at step 51" in r.stderr and "left the tank" in r.stderr and "(phase " in r.stderr
    assert (tmp_path / "out" / "last_good.bin").exists()


def test_partial_series_row_is_reported(tmp_path):
    from pysph_wrap.io import read_series
    p = tmp_path / "series.csv"
    p.write_text("stage,step,t\n1,10,0.1\n1,2")
    with pytest.warns(UserWarning, match="incomplete row"):
        s = read_series(p)
    assert list(s["step"]) == [10.0]


def test_cli_prints_errors_without_a_traceback(tmp_path):
    import sys
    bad = tmp_path / "bad.nml"
    bad.write_text("&scene\n dpp = 1\n/\n")
    # (run from tmp_path: from the checkout, python -m would import the source folder, not the install)
    r = subprocess.run([sys.executable, "-m", "pysph_wrap", "check", str(bad)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert 'unknown key "dpp" (did you mean "dp"?)' in r.stderr
    r = subprocess.run([sys.executable, "-m", "pysph_wrap", "run", str(bad), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 1 and "Traceback" not in r.stderr and "error: " in r.stderr


def test_a_run_killed_while_its_dummy_gate_stands_resumes_bit_identically(tmp_path):
    # the dummy gate (gate_model = 'dummy') changes the neighbour list while it stands (no fluid
    # pairs across it): a run killed during settling rebuilds that list on resume, so the resumed
    # run must be the uninterrupted one bit for bit
    exe = find_executable()
    (tmp_path / "ref").mkdir()
    path = small_case(tmp_path / "ref", gate_model="dummy")
    subprocess.run([exe, str(path), str(tmp_path / "ref" / "out"), "--threads", "1", "--quiet"], check=True)
    settle = json.loads((tmp_path / "ref" / "out" / "meta.json").read_text())["settle_steps"]
    out = tmp_path / "out"
    p = subprocess.Popen([exe, str(path), str(out), "--threads", "1", "--quiet"])
    while p.poll() is None:                          # a checkpoint of the settling, past its first
        try:
            if (out / "checkpoint.bin").exists() and 200 <= _checkpoint_step(out / "checkpoint.bin") < settle:
                break
        except (OSError, ValueError):
            pass
        time.sleep(0.002)
    p.send_signal(signal.SIGKILL)
    p.wait()
    first = _checkpoint_step(out / "checkpoint.bin")
    assert 0 < first < settle, (first, settle)
    r = subprocess.run([exe, str(path), str(out), "--threads", "2", "--quiet", "--resume"], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    meta = json.loads((out / "meta.json").read_text())
    assert meta["status"] == "done" and meta["resumed_from"][0] == first and meta["gate_model"] == "dummy"
    assert_same_run(tmp_path / "ref" / "out", out)
