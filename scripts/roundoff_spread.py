"""The round-off spread of the values the fast suite pins (tests/baselines/measured.json):
each scene run N times with gravity changed by k 1e-12 of itself (k = 0 .. N-1), which
changes nothing but the last digits, so the runs differ as two builds or two compilers
would.  Prints one JSON line per run; measured.json's "samples" are these values.

    python scripts/roundoff_spread.py lock_200x20 [static_stratified water_column] [--n 8] [--jobs 2]
"""
from __future__ import annotations

import argparse
import json
import math
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from pysph_wrap import Case, run, summary
from pysph_wrap.analysis import front_speed, hydrostatic_deviation_window

ROOT = Path(__file__).resolve().parent.parent


def perturbed(case, k: int):
    """The case with gravity changed by k 1e-12 of itself."""
    case["scene"]["gravity"] = case["scene"].get("gravity", 9.81) * (1.0 + k * 1e-12)
    return case


def lock_200x20(out: Path, k: int) -> dict:
    # tests/test_runs.py::test_coarse_lock_exchange_froude_number_default_formulation
    case = perturbed(Case.lock_exchange(s=0.91, nx=200, t_end=4.5, stop_at_wall=True, snapshot_dt=1.5), k)
    res = run(case, out, quiet=True, threads=1, overwrite=True)
    fs = front_speed(res)
    return {"F_H": fs["U"] / math.sqrt(res.meta["g_prime"] * res.meta["fluid_depth"])}


def static_stratified(out: Path, k: int) -> dict:
    # tests/test_user_path.py::test_static_stratified_as_shipped_does_what_its_header_says
    case = perturbed(Case.read(ROOT / "cases" / "static_stratified.nml"), k)
    res = run(case, out, quiet=True, threads=1, overwrite=True)
    s = summary(res)
    w = hydrostatic_deviation_window(res, res.snapshot_times()[-1], 4.0, gravity=res.meta["gravity"])
    return {"interface_rms_max_dp": s["interface_rms_max_dp"], "wrong_side_final": s["interface_wrong_side_final"],
            "pressure_window": w["median_cells"], "peak_speed_over_sqrt_gH": s["peak_speed_over_sqrt_gH"]}


def water_column(out: Path, k: int) -> dict:
    # tests/test_user_path.py::test_water_column_as_shipped_does_what_its_header_says
    case = perturbed(Case.read(ROOT / "cases" / "water_column.nml"), k)
    res = run(case, out, quiet=True, threads=1, overwrite=True)
    s = summary(res)
    return {"peak_speed_over_sqrt_gH": s["peak_speed_over_sqrt_gH"], "hydrostatic_cells": s["hydrostatic_cells"]}


SCENES = {"lock_200x20": lock_200x20, "static_stratified": static_stratified, "water_column": water_column}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="+", choices=sorted(SCENES))
    ap.add_argument("--n", type=int, default=8, help="runs per scene (k = 0 .. n-1)")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once, one thread each")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as td:
        jobs = [(name, k) for name in a.scenes for k in range(a.n)]

        def one(job):
            name, k = job
            row = {"scene": name, "gravity_k_1e-12": k, **SCENES[name](Path(td) / f"{name}_{k}", k)}
            print(json.dumps(row), flush=True)
            return row

        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            list(pool.map(one, jobs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
