"""Particle pairing and clumping in a run: where the particle configuration and
the solver's density part ways.

    python docs/validation/pairing_diagnosis.py RUN_DIR T1 T2 ...          # per snapshot
    python docs/validation/pairing_diagnosis.py RUN_DIR --track T0 T1 ...  # where the particles
                                                                           # paired low at T0 were before

Per snapshot: the kernel sum sum_j m_j W_ij (the summation density of the
particle configuration, with the solver's kernel and neighbour search through the
f2py extension) over the particle's own density rho_i (integrated by the
continuity equation and the Shepard filter): about 1 in the interior of an
ordered fluid, well above 1 where particles crowd together without the density
(and so the pressure) noticing; and the pairs closer than 0.3 dp.  Needs the
installed package (for pysph_wrap._sph2d).  Made the s = 0.976 600x60 diagnosis of
docs/validation-status.md.
"""
import sys

import numpy as np

from pysph_wrap import _sph2d as api
from pysph_wrap.io import load

CLOSE = 0.3   # a pair closer than CLOSE dp counts as paired


def _lists(s):
    box = np.array([s.x.min() - 0.1, s.y.min() - 0.1, s.x.max() + 0.1, s.y.max() + 0.1])
    count, nbr, stat = api.neighbour_lists(s.x, s.y, s.h, box, 160)
    if stat != 0:
        raise SystemExit(f"neighbour_lists: stat {stat}")
    return count, nbr


def kernel_sum_ratio(s):
    """sum_j m_j W_ij (self included) / rho_i per particle."""
    count, nbr = _lists(s)
    out = np.empty(len(s.x))
    for i in range(len(s.x)):
        js = nbr[:count[i], i] - 1
        q = np.hypot(s.x[i] - s.x[js], s.y[i] - s.y[js]) / s.h[i]
        w, _ = api.kernel_values(np.append(q, 0.0), s.h[i])        # the list leaves i itself out
        out[i] = np.sum(np.append(s.mass[js], s.mass[i]) * w) / s.rho[i]
    return out


def paired(s, dp):
    """Ids of the particles with a neighbour closer than CLOSE dp."""
    count, nbr = _lists(s)
    ids = set()
    for i in range(len(s.x)):
        js = nbr[:count[i], i] - 1
        js = js[js != i]
        d = np.hypot(s.x[i] - s.x[js], s.y[i] - s.y[js])
        if (d < CLOSE * dp).any():
            ids.add(int(s.id[i]))
    return ids


def main(argv):
    run = load(argv[0])
    dp = run.meta["dp"]
    times = run.snapshot_times()
    snap_at = lambda t: run.snapshot(int(np.argmin(abs(times - t))))   # noqa: E731
    if argv[1] == "--track":
        s = snap_at(float(argv[2]))
        low = {int(i) for i, y in zip(s.id, s.y) if y < 6 * dp}
        ids = sorted(paired(s, dp) & low)
        print(f"t = {s.t:.2f} s: {len(ids)} paired particles below 6 dp")
        for t in map(float, argv[3:]):
            q = snap_at(t)
            pos = {int(i): k for k, i in enumerate(q.id)}
            ys = np.array([q.y[pos[i]] / dp for i in ids])
            xs = np.array([q.x[pos[i]] for i in ids])
            now = paired(q, dp)
            print(f"  t = {q.t:.2f} s: y/dp median {np.median(ys):.1f} ({ys.min():.1f}-{ys.max():.1f}), "
                  f"x {xs.min():.3f}-{xs.max():.3f} m, paired then: {sum(i in now for i in ids)}")
        return
    for t in map(float, argv[1:]):
        s = snap_at(t)
        r = kernel_sum_ratio(s)
        inner = (s.y > 3 * dp) & (s.y < s.y.max() - 5 * dp) & (s.x > s.x.min() + 3 * dp) & (s.x < s.x.max() - 3 * dp)
        top = np.argsort(r)[::-1][:3]
        ids = paired(s, dp)
        pos = np.array([k for k, i in enumerate(s.id) if int(i) in ids], dtype=int)
        print(f"t = {s.t:.2f} s: kernel sum / rho: interior median {np.median(r[inner]):.4f}, 99.9th percentile "
              f"{np.percentile(r, 99.9):.3f}, largest {r[top[0]]:.2f} at x = {s.x[top[0]]:.3f} m, y = "
              f"{s.y[top[0]] / dp:.1f} dp; paired particles {len(pos)}"
              + (f" (median y {np.median(s.y[pos]) / dp:.1f} dp, within 0.2 m of an end wall "
                 f"{np.mean((s.x[pos] < s.x.min() + 0.2) | (s.x[pos] > s.x.max() - 0.2)):.2f})" if len(pos) else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
