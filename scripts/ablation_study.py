"""What limits the default's front speed (issue 13): the lock exchange with one
numerics change at a time against the default, F_H (full depth) or F_D (partial
depth) from the 1H-4H fit of the third-foremost heavy particle, and the
mid-density contour's fit beside it, and the most fluid particles found under
the bed in any snapshot (they cross the wall; the fronts then follow them);
at full depth also the light front's F.
One run per variant, written as one JSON line each (and to --json).

    python scripts/ablation_study.py --nx 200 --s 0.91 [--d-over-h 1] [--t-end-star 12]
        [--settle-steps 2500] --variant default: --variant noxsph:xsph=F ...

A variant is NAME:KEY=VALUE,KEY=VALUE (&numerics keys; T/F for logicals).
"""
from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

from pysph_wrap import Case, run, summary
from pysph_wrap.analysis import front_speed
from pysph_wrap.sweep import parse_value


def parse_variant(text: str) -> tuple[str, dict]:
    name, _, rest = text.partition(":")
    keys = {}
    for item in filter(None, rest.split(",")):
        k, eq, v = item.partition("=")
        if not eq:
            raise SystemExit(f"variant {text!r}: {item!r} is not KEY=VALUE")
        keys[k.strip()] = parse_value(v.strip())
    return name, keys


def one(nx, s, d_over_h, t_end_star, settle, name, keys, out, threads) -> dict:
    # to t* = 12 or the end wall, as `validate` runs them: the 1H-4H window needs
    # t* of about 9 (t = 8 s at s = 0.976), so a fixed t_end cuts the fit short near s = 1
    case = Case.lock_exchange(s=s, d_over_h=d_over_h, nx=nx, t_end_star=t_end_star, stop_at_wall=True,
                              snapshot_dt=0.1)
    if settle is not None:
        case["numerics"]["settle_steps"] = settle
    case["numerics"].update(keys)
    res = run(case, out, quiet=True, threads=threads, overwrite=True)
    m = res.meta
    su = summary(res, contour=True)
    full = d_over_h >= 1.0
    row = {"variant": name, "keys": keys, "nx": nx, "s": s, "d_over_h": d_over_h, "steps": m["steps"],
           "status": su["status"], "t_final": su["t_final"], "wall_s": round(su["wall_seconds"], 1)}
    # fluid particles past the bed (y < 0: the lattice starts at dp/2), the most in any snapshot
    row["below_bed_max"] = max(int((snap.y[snap.phase > 0] < 0.0).sum())
                               for snap in (res.snapshot(k) for k in range(len(res.snapshot_times()))))
    if su.get("froude_H") is not None:
        row["F"] = su["froude_H"] if full else su["froude_D"]
        # the contour's Froude number is formed with H; F_D = F_H sqrt(H / D)
        row["F_contour"] = su["froude_H_contour"] * (1.0 if full else math.sqrt(1.0 / su["d_over_h"]))
        # the light front (full depth: the Boussinesq DNS has the two fronts symmetric)
        if full:
            row["F_light"] = front_speed(res, which="front_light")["U"] / math.sqrt(m["g_prime"] * m["fluid_depth"])
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, nargs="+", default=[200])
    ap.add_argument("--s", type=float, nargs="+", default=[0.91])
    ap.add_argument("--d-over-h", type=float, default=1.0)
    ap.add_argument("--t-end-star", type=float, default=12.0)
    ap.add_argument("--settle-steps", type=int, default=None)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--variant", action="append", default=None)
    ap.add_argument("--json", default=None, help="append the rows to this file")
    ap.add_argument("--out", default=None, help="keep the runs here (default: a temporary folder)")
    a = ap.parse_args(argv)
    variants = [parse_variant(v) for v in (a.variant or ["default:"])]
    with tempfile.TemporaryDirectory() as td:
        base = Path(a.out or td)
        for s in a.s:
            for nx in a.nx:
                for name, keys in variants:
                    r = one(nx, s, a.d_over_h, a.t_end_star, a.settle_steps, name, keys,
                            base / f"{name}_{nx}_s{s:g}_d{a.d_over_h:g}", a.threads)
                    line = json.dumps(r)
                    print(line, flush=True)
                    if a.json:
                        with open(a.json, "a") as f:
                            f.write(line + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
