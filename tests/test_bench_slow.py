"""The README's cost rows re-measured (slow: not in the default suite).

bench/results/solution.json and bench/results/bench.json are what `python bench/bench.py
--solution --threads 2` and `python bench/bench.py` measured on the development machine
(2 cores); these tests re-run the same measurements on this machine and check them
against those reports: the step counts (a property of the numerics, not of the machine)
to 1 %, the time to the answer within SOLUTION_SPREAD and the rates within SPEED_SPREAD,
the spread measured on this 2-core VM: the time to the answer of the paper's preset after
settling was 49.4-52.3 s in the seventeenth session's five `--solution` runs and 62.3 / 51.7 /
51.6 s in the eighteenth's three pairs (-4 / +21 % of the eight's median, 51.7 s; the default
15.5-18.0 s, -6 / +9 % of its 16.6 s; the pairs' ratio 0.27-0.36, -13 / +16 % of its 0.313), so
SOLUTION_SPREAD was 25 % (15 % before, from two sessions' 49.4 and 55.4 s; with it the test
passed once and failed once in the eighteenth session, the failure's details lost with the
killed run); the nineteenth session's three pairs (bench/results/solution_2026_12_22.json, right
after the mutation check, nothing else running) took 22.6 / 18.0 / 22.0 s (the default, +34 % of
the committed median 16.9 s at most) against 55.3 / 60.8 / 68.2 s (the preset, +32 %), ratios
0.41 / 0.30 / 0.32 (+31 % of the committed 0.313), so it is 40 %, 1.2 times the largest measured
deviation; the 2-thread rates moved by up to 25 % between
invocations of one day (the dam break 3.93e6 in the table of 2026-12-16, 4.74e6 and
4.91e6 in two later runs; within one run's three repeats down to -21 % of the median),
1-thread rates by up to 18 %.  On another kind of machine the times are not comparable,
and these tests say so rather than pass.
"""
import json
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
SOLUTION_SPREAD = 0.40
SPEED_SPREAD = 0.30

pytestmark = pytest.mark.slow


def test_time_to_the_answer_reproduces_its_report():
    import bench
    from pysph_wrap import find_executable
    import statistics
    rows = [r for r in json.loads((ROOT / "bench" / "results" / "solution.json").read_text()) if r["threads"] == 2]
    with tempfile.TemporaryDirectory() as td:
        got = {f: bench.time_to_solution(find_executable(), 2, td, formulation=f) for f in ("sph2d", "paper")}
    for f, g in got.items():
        ref = [r for r in rows if r["formulation"] == f]      # one per pair (bench --solution --repeats)
        assert all(r["steps"] == ref[0]["steps"] for r in ref), f
        assert abs(g["steps"] / ref[0]["steps"] - 1.0) < 0.01, (f, g["steps"], ref[0]["steps"])
        want = statistics.median(r["wall_run_s"] for r in ref)
        assert abs(g["wall_run_s"] / want - 1.0) < SOLUTION_SPREAD, (f, g["wall_run_s"], want)
    # the README's claim: the default is faster to the answer than the preset, by the measured ratio
    # (the median of the report's pairs)
    ratio = got["sph2d"]["wall_run_s"] / got["paper"]["wall_run_s"]
    want = statistics.median(bench.solution_ratios(rows, 2)[0])
    assert ratio < 1.0 and abs(ratio / want - 1.0) < SOLUTION_SPREAD, (ratio, want)


def test_speed_reproduces_its_report():
    import bench
    from pysph_wrap import find_executable
    ref = {(r.get("scene", "lock_exchange"), r["nx"], r["threads"]): r
           for r in json.loads((ROOT / "bench" / "results" / "bench.json").read_text())}
    exe = find_executable()
    with tempfile.TemporaryDirectory() as td:
        for scene, nx in (("lock_exchange", 300), ("lock_exchange", 500), ("dam_break", bench.DAM_BREAK_NX)):
            for th in (1, 2):
                r = ref[(scene, nx, th)]
                # at the report's smoothing length (h = 2 dp has 1.8x the pairs of 1.5 dp): the table
                # of 2026-12-16 was measured with the default of that day, h = 1.5 dp
                runs = [bench.run_once(exe, nx, th, r["steps"], td, scene=scene, h_factor=r["h_factor"])
                        for _ in range(3)]
                assert runs[0]["formulation"] == r["formulation"], (runs[0]["formulation"], r["formulation"])
                assert runs[0]["h_factor"] == r["h_factor"], (runs[0]["h_factor"], r["h_factor"])
                rates = sorted(x["rate"] for x in runs)
                assert abs(rates[1] / r["rate_median"] - 1.0) < SPEED_SPREAD, (scene, nx, th, rates, r["rate_median"])


def test_extension_runs_at_the_executables_speed():
    # the studies run their cases in-process through the f2py extension; built without
    # -fno-semantic-interposition (meson.build) it ran at 0.44-0.49x the executable's rate, the
    # fastest repeat of each 0.48-0.53x (bench/results/ab_extension_vs_exe_before.json); with it
    # 0.96-1.33x, best 0.99-1.25x (..._after.json).  The fastest of three alternating repeats of
    # each, whose ratio a busy machine moves less than the medians': at least 0.75 (the 1-thread
    # rate's measured drift, 18 %, below 1, and well above the 0.53 of the build without the flag)
    import bench
    from pysph_wrap import find_executable
    with tempfile.TemporaryDirectory() as td:
        rows = bench.compare_builds([find_executable(), bench.EXTENSION], [300], [1], 3, 200, td)
    (row,) = rows
    assert row["best_ratio_b_over_a"] > 0.75, row
