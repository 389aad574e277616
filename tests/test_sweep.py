"""Sweeps on Dask: the product of --set values, one run directory and one task each, a
table and a chart; the same results as the sweep run serially; a worker killed mid-sweep
loses nothing (its task is retried and resumes from the run's checkpoint)."""
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from pysph_wrap import Case, SPHError, run
from pysph_wrap.sweep import parse_set, sweep

SETS = ["numerics.c_factor=8,10", "numerics.xsph_eps=0.4,0.5"]


def _base():
    c = Case.lock_exchange(s=0.91, nx=100, t_end=0.8, stop_at_wall=False, snapshot_dt=0.2)
    c["numerics"]["settle_steps"] = 1000
    c["run"]["checkpoint_every"] = 20
    return c


def _same(a, b):
    """Two run directories with the same answers: series and every snapshot, byte for byte."""
    assert (a / "series.csv").read_bytes() == (b / "series.csv").read_bytes(), a.name
    sa, sb = sorted(a.glob("snap_*.bin")), sorted(b.glob("snap_*.bin"))
    assert [p.name for p in sa] == [p.name for p in sb] and len(sa) >= 4
    for p, q in zip(sa, sb):
        assert p.read_bytes() == q.read_bytes(), (a.name, p.name)


def test_parse_set():
    assert parse_set("numerics.c_factor=5,10") == ("numerics", "c_factor", [5, 10])
    assert parse_set("numerics.xsph=.true.,.false.") == ("numerics", "xsph", [True, False])
    assert parse_set("numerics.sph_form=paper,multiphase")[2] == ["paper", "multiphase"]
    for bad in ("c_factor=5", "numeric.c_factor=5", "numerics.c_factor="):
        with pytest.raises(SPHError):
            parse_set(bad)


def test_sweep_through_the_cli_on_a_local_cluster_equals_the_serial_sweep(tmp_path):
    path = _base().write(tmp_path / "base.nml")
    r = subprocess.run([sys.executable, "-m", "pysph_wrap", "sweep", str(path), "--set", SETS[0], "--set", SETS[1],
                        "--out", str(tmp_path / "dask"), "--threads", "1"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "| c_factor8_xsph_eps0.4 |" in r.stdout and "run/s" in r.stderr      # the table, the progress bar
    for f in ("sweep.csv", "sweep.md", "sweep.png", "sweep.json"):
        assert (tmp_path / "dask" / f).exists()
    sweep(path, SETS, tmp_path / "serial", scheduler="serial", threads=1, progress=False)
    rows = json.loads((tmp_path / "dask" / "sweep.json").read_text())
    assert len(rows) == 4 and all(row["status"] == "done" for row in rows)
    for row in rows:
        _same(tmp_path / "dask" / "runs" / row["run"], tmp_path / "serial" / "runs" / row["run"])
    # a second call reuses the finished runs
    before = {p: p.stat().st_mtime_ns for p in (tmp_path / "serial" / "runs").glob("*/series.csv")}
    sweep(path, SETS, tmp_path / "serial", scheduler="serial", threads=1, progress=False)
    assert before == {p: p.stat().st_mtime_ns for p in (tmp_path / "serial" / "runs").glob("*/series.csv")}


def test_a_worker_killed_mid_sweep_loses_nothing(tmp_path):
    from dask.distributed import Client, LocalCluster
    base = _base()
    out = tmp_path / "dask"
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    done, killed = [], []
    try:
        pids = client.run(os.getpid)
        th = threading.Thread(target=lambda: done.append(
            sweep(base, SETS, out, scheduler=cluster.scheduler_address, threads=1, progress=False)))
        th.start()
        t0 = time.time()
        while not killed and time.time() - t0 < 120:
            # a worker whose run has written a checkpoint of its run phase: kill it (SIGKILL)
            for worker, keys in client.processing().items():
                for key in keys:
                    run_dir = out / "runs" / str(key).removeprefix("sph2d-")
                    if (run_dir / "checkpoint.bin").exists() and (run_dir / "series.csv").exists() \
                            and "\n1," in (run_dir / "series.csv").read_text():
                        os.kill(pids[worker], signal.SIGKILL)
                        killed.append(run_dir.name)
                        break
                if killed:
                    break
            time.sleep(0.02)
        th.join(timeout=600)
    finally:
        client.close()
        cluster.close()
    print("killed the worker running", killed)
    assert killed and done, (killed, done)
    rows = json.loads((out / "sweep.json").read_text())
    assert all(row["status"] == "done" for row in rows), rows
    meta = json.loads((out / "runs" / killed[0] / "meta.json").read_text())
    assert meta["resumed_from"], meta["resumed_from"]           # the retried task resumed its run
    sweep(base, SETS, tmp_path / "serial", scheduler="serial", threads=1, progress=False)
    for row in rows:
        _same(out / "runs" / row["run"], tmp_path / "serial" / "runs" / row["run"])


def test_the_extension_releases_the_gil_while_it_runs(tmp_path):
    # a Dask worker runs a case in-process; while it does, the worker's other threads must
    # run (its heartbeats: a worker whose run held the GIL was restarted by the scheduler
    # after 5-10 minutes, and the run begun again).  Here a thread ticks every 10 ms while
    # another runs the case: with the GIL held it would tick about once.  100x10 runs about 1 s
    # on the 2-core VM (60x6 had run 0.6-0.8 s until the extension inlined its kernel, 2026-12-22,
    # then 0.31-0.37 s, at the edge of the 0.3 s this needs)
    case = Case.lock_exchange(s=0.91, nx=100, t_end=2.0, stop_at_wall=False)
    case["numerics"]["settle_steps"] = 500
    worker = threading.Thread(target=lambda: run(case, tmp_path / "o", quiet=True, threads=1,
                                                 method="extension"))
    worker.start()
    time.sleep(0.1)
    ticks, t0 = 0, time.perf_counter()
    while worker.is_alive():
        time.sleep(0.01)
        ticks += 1
    elapsed = time.perf_counter() - t0
    assert elapsed > 0.3, elapsed                      # the run lasted long enough to tell
    assert ticks > 0.3 * elapsed / 0.01, (ticks, elapsed)
