"""Kernel sum over density, sum_j m_j W(r_ij, h_ij) / rho_i (self included, fluid only), in
each snapshot of a run: the clumping diagnostic of docs/validation-status.md and issue 13
(at most 1.1 everywhere; paired particles push it above).  W(q, h) = W(q, 1) / h^2 in 2D,
so the solver's own kernel (the extension's kernel_values) is called once per snapshot.

With --step-change: instead, how much one step's move changes the fluid kernel sum by volume,
Gamma_i = sum_j V_j W(r_ij, h_ij) (self included), the input of the density diffusion's weight
(diffusion_weight in fortran/physics/sph_forces_body.inc, which its weights take a pass late):
Gamma at the snapshot's positions against Gamma at x - u dt, dt the run's last step.  The
weight's slope is 1/0.1, so it changes by at most ten times that.

    python scripts/kernel_sum.py RUN_DIR [--every N] [--step-change]
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from pysph_wrap import SPHError
from pysph_wrap.io import load


def kernel_sum_over_rho(snap, api) -> np.ndarray:
    """sum_j m_j W(r_ij, h_ij) / rho_i for every fluid particle of one snapshot."""
    return kernel_sum(snap, api, snap.x, snap.y, snap.mass) / snap.rho


def kernel_sum(snap, api, x, y, weight) -> np.ndarray:
    """sum_j weight_j W(r_ij, h_ij), self included, for every fluid particle of one snapshot
    placed at (x, y)."""
    x, y, h = (np.ascontiguousarray(a) for a in (x, y, snap.h))
    pad = 4.0 * h.max()
    box = np.array([x.min() - pad, y.min() - pad, x.max() + pad, y.max() + pad])
    count, nbr, stat = api.neighbour_lists(x, y, h, box, 150)
    if stat != 0:
        raise SPHError(f"neighbour search failed (stat {stat}: more than 150 neighbours?)")
    i = np.repeat(np.arange(len(x)), count)
    j = nbr.T[np.arange(nbr.shape[0])[None, :] < count[:, None]] - 1
    keep = j != i
    i, j = i[keep], j[keep]
    hij = 0.5 * (h[i] + h[j])
    w = api.kernel_values(np.ascontiguousarray(np.hypot(x[i] - x[j], y[i] - y[j]) / hij), 1.0)[0] / hij ** 2
    total = np.bincount(i, weights=weight[j] * w, minlength=len(x))
    return total + weight * api.kernel_values(np.array([0.0]), 1.0)[0][0] / h ** 2


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--every", type=int, default=1, help="every N-th snapshot (default 1)")
    ap.add_argument("--step-change", action="store_true",
                    help="one step's change of the kernel sum by volume instead (see above)")
    a = ap.parse_args(argv)
    if a.every < 1:
        ap.error("--every must be at least 1")
    from pysph_wrap import _sph2d as api
    try:
        run = load(a.run_dir)
        worst = (0.0, 0.0)
        for k in range(0, len(run.snapshot_paths), a.every):
            s = run.snapshot(k)
            if a.step_change:
                dt = run.meta["dt_last"]
                vol = s.mass / s.rho
                moved = kernel_sum(s, api, s.x - s.u * dt, s.y - s.v * dt, vol)
                change = np.abs(kernel_sum(s, api, s.x, s.y, vol) - moved)
                worst = max(worst, (float(change.max()), s.t))
                print(f"t = {s.t:.2f} s: one step's (dt = {dt:.3g} s) change of the kernel sum by volume: max "
                      f"{change.max():.2e}, 99.9th percentile {np.percentile(change, 99.9):.2e}", flush=True)
                continue
            ratio = kernel_sum_over_rho(s, api)
            worst = max(worst, (float(ratio.max()), s.t))
            print(f"t = {s.t:.2f} s: kernel sum / rho max {ratio.max():.3f}, 99.9th percentile "
                  f"{np.percentile(ratio, 99.9):.3f}, min {ratio.min():.3f}", flush=True)
    except SPHError as e:
        print(f"kernel_sum: {e}", file=sys.stderr)
        return 1
    print(f"largest: {worst[0]:.2e} at t = {worst[1]:.2f} s" if a.step_change else
          f"largest: {worst[0]:.3f} at t = {worst[1]:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
