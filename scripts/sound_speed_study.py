"""The default formulation against the sound speed (issue 13): for each c_factor
(c / sqrt(2 g H)), the full-depth lock exchange at s = 0.91 to t = 4.5 s at each
resolution (F_H from the 1H-4H fit, also with g' from the mean densities after
settling, and how much each column is compressed) and the static stratified tank
(cases/static_stratified.nml: largest RMS interface displacement, the pressure
field averaged over the last +-4 s against hydrostatic, peak speed).  One run each,
2 threads; the table of docs/formulation.md ("Sound speed with the default").

    python scripts/sound_speed_study.py [--nx 200 300] [--c-factors 10 5 3] [--settle-steps N ...]
                                        [--no-tank] [--out DIR]
"""
from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

import numpy as np

from pysph_wrap import Case, run, summary
from pysph_wrap.analysis import front_speed, hydrostatic_deviation_window

ROOT = Path(__file__).resolve().parent.parent


def lock(nx: int, c_factor: float, out: Path, threads: int, settle_steps: int | None = None) -> dict:
    case = Case.lock_exchange(s=0.91, nx=nx, t_end=4.5, stop_at_wall=True, snapshot_dt=0.5)
    case["numerics"]["c_factor"] = c_factor
    if settle_steps is not None:
        case["numerics"]["settle_steps"] = settle_steps
    res = run(case, out, quiet=True, threads=threads, overwrite=True)
    m = res.meta
    h, g = m["fluid_depth"], m["gravity"]
    first = res.snapshot(0)
    rho0 = dict(enumerate(m["rho0"], start=1))
    comp = {k: float(np.mean(first.rho[first.phase == k]) / rho0[k]) for k in (1, 2)}
    heavy, light = rho0[1] * comp[1], rho0[2] * comp[2]
    u = front_speed(res)["U"]
    return {"nx": nx, "c_factor": c_factor, "settle_steps": m["settle_steps"], "steps": m["steps"],
            "wall_settle_s": m["wall_seconds_settle"], "wall_run_s": m["wall_seconds_run"],
            "F_H": u / math.sqrt(m["g_prime"] * h),
            "F_H_compressed_gprime": u / math.sqrt(g * (heavy - light) / heavy * h),
            "mean_rho_over_rho0": comp}


def tank(c_factor: float, out: Path, threads: int) -> dict:
    case = Case.read(ROOT / "cases" / "static_stratified.nml")
    case["numerics"]["c_factor"] = c_factor
    res = run(case, out, quiet=True, threads=threads, overwrite=True)
    s = summary(res)
    w = hydrostatic_deviation_window(res, res.snapshot_times()[-1], 4.0, gravity=res.meta["gravity"])
    return {"c_factor": c_factor, "steps": res.meta["steps"], "interface_rms_max_dp": s["interface_rms_max_dp"],
            "wrong_side_final": s["interface_wrong_side_final"], "pressure_window_cells": w["median_cells"],
            "peak_speed_over_sqrt_gH": s["peak_speed_over_sqrt_gH"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, nargs="+", default=[200, 300])
    ap.add_argument("--c-factors", type=float, nargs="+", default=[10.0, 5.0, 3.0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--settle-steps", type=int, nargs="+", default=[None],
                    help="settling steps of the lock exchange (default: the key table's)")
    ap.add_argument("--no-tank", action="store_true", help="only the lock exchange")
    ap.add_argument("--out", default=None, help="keep the runs here (default: a temporary folder)")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as td:
        base = Path(a.out or td)
        rows = []
        for cf in a.c_factors:
            for nx in a.nx:
                for st in a.settle_steps:
                    r = lock(nx, cf, base / f"lock_{nx}_c{cf:g}_s{st}", a.threads, st)
                    print(json.dumps(r), flush=True)
                    rows.append(r)
            if a.no_tank:
                continue
            r = tank(cf, base / f"tank_c{cf:g}", a.threads)
            print(json.dumps(r), flush=True)
            rows.append(r)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
