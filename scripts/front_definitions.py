"""The D/H = 0.5 fronts at t* = 2.55 and 4.95 (Shin et al. 2004: 0.220 and 0.400 m from the
gate) on both of the front's definitions, in runs already made: the solver's third-foremost
particle (series.csv front_heavy, what `validate` reports) and the mid-density contour at the
bed (analysis.contour_front), each interpolated linearly in time to t* (the contour between the
two snapshots either side).  Issue 13 asks for both, and where they disagree.

    python scripts/front_definitions.py RUN [RUN ...]

RUN: a partial-depth run directory (e.g. validate's runs/partial_50_s091).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from pysph_wrap import load
from pysph_wrap.analysis import contour_front
from pysph_wrap.reference import SHIN_D05_FRONT
from pysph_wrap.study import _front_at


def fronts(res) -> list[dict]:
    """[{t_star, reference, particle, contour}] at each of SHIN_D05_FRONT's times (m from the gate)."""
    ts = res.meta["time_scale"]
    times = np.asarray(res.snapshot_times())
    out = []
    for t_star, ref in SHIN_D05_FRONT:
        t = float(t_star) * ts
        k1 = int(np.searchsorted(times, t))
        if k1 == 0 or k1 >= len(times):
            raise SystemExit(f"no snapshots either side of t* = {t_star} (t = {t:.3f} s)")
        k0 = k1 - 1
        c0, c1 = (contour_front(res, res.snapshot(k)) for k in (k0, k1))
        out.append({"t_star": t_star, "reference": ref,
                    "particle": _front_at(res, t_star),
                    "contour": c0 + (c1 - c0) * (t - times[k0]) / (times[k1] - times[k0])})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path)
    a = ap.parse_args(argv)
    for run_dir in a.runs:
        for f in fronts(load(run_dir)):
            ref = f["reference"]
            print(f"{run_dir}: t* = {f['t_star']}: third-foremost particle {f['particle']:.4f} m "
                  f"({100 * (f['particle'] / ref - 1):+.1f} %), mid-density contour {f['contour']:.4f} m "
                  f"({100 * (f['contour'] / ref - 1):+.1f} %) against {ref} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
