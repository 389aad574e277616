"""Observables from a run's output (no physics is recomputed here: the
front positions and energies come from the solver's time series).

Front position (solver definition, docs/output.md): distance from the gate of
the 3rd foremost particle of the phase along its direction of travel; a
second measure, from the snapshots, on the mid-density contour at the bed
(contour_front, front_speed_contour).
"""
from __future__ import annotations

import math

import numpy as np

from .errors import SPHError
from .reference import reference_froude_h


def front_speed(run, window_h=(1.0, 4.0), which="front_heavy") -> dict:
    """Front speed by a least-squares line through front position against time.

    The window is where the front is between window_h[0] H and window_h[1] H
    from the gate (H: fluid depth), clipped to 2 h short of the end wall: past
    the gate's start-up and before the wall.  Returns U (m/s), its standard
    error, the fit window (t0, t1 in s; x0, x1 in m) and the number of rows.
    """
    s = run.series
    if not s or len(s["t"]) < 3:
        raise SPHError(f"{run.path}: the time series has fewer than 3 rows")
    return _front_fit(run, s["t"], s[which], window_h, which)


def _front_fit(run, t, x, window_h, which="front_heavy") -> dict:
    """front_speed's line through the front positions x (m from the gate) at times t."""
    m = run.meta
    H = m["fluid_depth"]
    # the wall the front runs towards (its direction from meta.json: front_heavy_dir, front_light_dir)
    if f"{which}_dir" not in m:
        raise SPHError(f"{run.path}: meta.json has no {which}_dir (a run of an older sph2d): run it again")
    d = int(m[f"{which}_dir"])
    if d == 0:
        raise SPHError(f"{run.path}: the scene has no {which.replace('_', ' ')} (no gate, or no such phase behind it)")
    reach = (m["tank_length"] - m["gate_x"] if d > 0 else m["gate_x"]) - 2.0 * m["h0"]
    lo, hi = window_h[0] * H, min(window_h[1] * H, reach)
    sel = (x >= lo) & (x <= hi)
    # the documented window: the front from window_h[0] H to window_h[1] H (or the wall);
    # reached when the front got past its far end before the run ended
    reached = bool(sel.sum() >= 3 and x.max() >= hi - 1e-12)
    note = ""
    if sel.sum() < 3:
        # the run ended early: fit over the second half of what is there
        sel = t >= 0.5 * t[-1]
        note = (f"the front never reached {lo:.3g} m ({window_h[0]:g} H) from the gate (it got to "
                f"{x.max():.3g} m): fitted over the second half of the run instead; not the documented window")
    elif not reached:
        note = (f"the run ended with the front at {x.max():.3g} m, short of the window's end "
                f"{hi:.3g} m ({window_h[1]:g} H or the wall): fitted over part of the window")
    tt, xx = t[sel], x[sel]
    A = np.vstack([tt, np.ones_like(tt)]).T
    coef, res, *_ = np.linalg.lstsq(A, xx, rcond=None)
    n = len(tt)
    resid = xx - A @ coef
    sxx = np.sum((tt - tt.mean()) ** 2)
    err = math.sqrt(np.sum(resid ** 2) / max(n - 2, 1) / sxx) if sxx > 0 else float("nan")
    return {"U": float(coef[0]), "U_err": err, "t0": float(tt[0]), "t1": float(tt[-1]),
            "x0": float(xx[0]), "x1": float(xx[-1]), "rows": int(n),
            "window_m": [float(lo), float(hi)], "window_reached": reached, "note": note}


def contour_front(run, snap, level=0.5, layer=None, bin_width=None, heavy_phase=1) -> float:
    """The heavy current's front on its mid-density contour at the bed, in m from the gate.

    A second measure beside the solver's third-foremost particle (docs/output.md),
    as grid codes measure it (Fluidity's lock-exchange test: where the field
    crosses its mid value along the bottom): the particles within ``layer``
    (default 2 h0) of the bed are binned along x (``bin_width``, default h0)
    from the gate in the front's direction; in each bin the heavy fraction (the
    normalised density (rho - rho_l)/(rho_h - rho_l) of the two unmixed phases);
    the front is where that fraction last falls through ``level``, interpolated
    linearly between the two bins' centres.  One heavy particle ahead of the
    current does not move it, unlike the particle measure.  0 when no bin behind
    the gate reaches ``level`` (nothing has left the lock)."""
    m = run.meta
    d = _front_dir(run)
    h0 = m["h0"]
    layer = 2.0 * h0 if layer is None else layer
    w = h0 if bin_width is None else bin_width
    bed = snap.y < float(np.min(snap.y)) + layer
    dist = (snap.x[bed] - m["gate_x"]) * d           # along the front's travel, from the gate
    heavy = snap.phase[bed] == heavy_phase
    reach = m["tank_length"] - m["gate_x"] if d > 0 else m["gate_x"]
    nb = int(math.ceil(reach / w))
    k = np.floor(dist / w).astype(int)
    ahead = (k >= 0) & (k < nb)
    count = np.bincount(k[ahead], minlength=nb)
    nheavy = np.bincount(k[ahead], weights=heavy[ahead].astype(float), minlength=nb)
    filled = np.nonzero(count > 0)[0]
    if filled.size == 0:
        return 0.0
    frac = nheavy[filled] / count[filled]
    above = np.nonzero(frac >= level)[0]
    if above.size == 0:
        return 0.0
    i = above[-1]
    centre = (filled + 0.5) * w
    if i == filled.size - 1:
        return float(centre[i])
    f0, f1 = frac[i], frac[i + 1]
    return float(centre[i] + (f0 - level) / (f0 - f1) * (centre[i + 1] - centre[i]))


def front_speed_contour(run, window_h=(1.0, 4.0), level=0.5, **kw) -> dict:
    """front_speed with the front on the mid-density contour at the bed
    (contour_front, one position per snapshot) instead of the solver's
    third-foremost particle; the same window and fit.  Also returns
    ``particle_U``, front_speed's U, and ``relative_difference`` between the two."""
    times = np.asarray(run.snapshot_times())
    if times.size < 3:
        raise SPHError(f"{run.path}: fewer than 3 snapshots: no front speed from the contour")
    x = np.array([contour_front(run, run.snapshot(k), level=level, **kw) for k in range(times.size)])
    out = _front_fit(run, times, x, window_h)
    out["particle_U"] = front_speed(run, window_h=window_h)["U"]
    out["relative_difference"] = out["U"] / out["particle_U"] - 1.0
    return out


def lock_depth(run) -> float:
    """D: the initial depth of the heavy fluid behind the gate (the solver's meta.json)."""
    if "lock_depth" not in run.meta:
        raise SPHError(f"{run.path}: meta.json has no lock_depth (a run of an older sph2d): run it again")
    return float(run.meta["lock_depth"])


def surge_front(run) -> tuple[np.ndarray, np.ndarray, float]:
    """A dam break's surge front in Martin & Moyce's variables: T = t sqrt(2g/a),
    Z = x/a with x from the back wall and a the column's width (the gate's distance
    from the wall behind it); returns (T, Z, a)."""
    m = run.meta
    d = int(m.get("front_heavy_dir", 0))
    if d == 0:
        raise SPHError(f"{run.path}: the scene has no gate, so no surge front")
    a = m["gate_x"] if d > 0 else m["tank_length"] - m["gate_x"]
    s = run.series
    T = s["t"] * math.sqrt(2.0 * m["gravity"] / a)
    Z = (a + s["front_heavy"]) / a
    return T, Z, a


def _surge_at(T, Z, T_at, window):
    """Z at T = T_at (interpolated) and the slope dZ/dT fitted over the T window."""
    sel = (T >= window[0]) & (T <= window[1])
    return float(np.interp(T_at, T, Z)), float(np.polyfit(T[sel], Z[sel], 1)[0])


def martin_moyce_surge(T_at: float = 3.0, window=(2.0, 4.0), series: str = "n2=2, a=2.25in"):
    """Martin & Moyce's (1952) surge front as dam_break_comparison reads it: (Z at T_at, dZ/dT over window)."""
    from .reference import martin_moyce
    Tm, Zm = (np.asarray(v) for v in martin_moyce(series))
    return _surge_at(Tm, Zm, T_at, window)


def dam_break_comparison(run, T_at: float = 3.0, window=(2.0, 4.0), series: str = "n2=2, a=2.25in") -> dict:
    """The surge front against Martin & Moyce 1952 (reference.MARTIN_MOYCE_1952): Z at
    T = T_at (interpolated in both) and the slope dZ/dT fitted over the T window."""
    T, Z, a = surge_front(run)
    if T[-1] < window[1] or T_at > T[-1]:
        raise SPHError(f"{run.path}: the run ends at T = {T[-1]:.2f}, before T = {max(window[1], T_at)}")
    z, slope = _surge_at(T, Z, T_at, window)
    zm, slope_m = martin_moyce_surge(T_at, window, series)
    return {"a": a, "T_at": T_at, "Z": z, "Z_reference": zm, "Z_error": z / zm - 1.0,
            "window": list(window), "slope": slope, "slope_reference": slope_m, "slope_error": slope / slope_m - 1.0,
            "reference": series}


def summary(run, contour=False) -> dict:
    """The stable summary of a run (keys documented in the README): what every run
    has, then what fits its kind of scene (meta.json scene_kind): a lock exchange's
    front speeds and Froude numbers (with contour: also on the mid-density contour
    at the bed, front_speed_contour, which reads every snapshot), a dam break's surge
    front against Martin & Moyce, a tank at rest's peak speed, hydrostatic deviation
    and (two phases) interface displacement; and for a failed or interrupted run,
    where and why."""
    m = run.meta
    particles = int(m["n_fluid"] + m["n_boundary"])
    steps = int(m["steps"])
    wall = float(m["wall_seconds"])
    total_steps = steps + int(m["settle_steps"])
    rho = m["rho0"]
    s = min(rho) / max(rho)
    kind = m.get("scene_kind", "")
    out = {
        "title": m.get("title", ""),
        "scene_kind": kind,
        "status": m.get("status"),
        "stop_reason": m.get("stop_reason"),
        "message": m.get("message", ""),
        "particles": particles,
        "formulation": m.get("formulation"),
        "wall_model": m.get("wall_model"),
        "sph_form": m.get("sph_form"),
        "n_fluid": int(m["n_fluid"]),
        "steps": steps,
        "settle_steps": int(m["settle_steps"]),
        "t_final": m["t_final"],
        "wall_seconds": wall,
        "particle_steps_per_second": particles * total_steps / wall if wall > 0 else None,
        "threads": m["threads"],
        "sound_speed": m["sound_speed"][m["heavy_phase"] - 1],
        "dt_last": m["dt_last"],
        "density_ratio": s,
        "g_prime": m["g_prime"],
        "front_speed": None, "front_speed_err": None, "fit_window_s": None,
        "froude_H": None, "froude_D": None,
    }
    if m.get("status") in ("failed", "interrupted", "running"):
        # where and why it stopped; the scene's measures need the whole run
        out["last_good"] = (run.path / "last_good.bin").exists()
        out["checkpoint"] = (run.path / "checkpoint.bin").exists()
        return out
    if not run.series or len(run.series["t"]) < 3:
        return out
    if kind == "lock_exchange":
        out.update(_lock_summary(run, s))
        if contour:
            fc = front_speed_contour(run)
            out.update({"froude_H_contour": fc["U"] / math.sqrt(m["g_prime"] * m["fluid_depth"]),
                        "contour_relative_difference": fc["relative_difference"],
                        "contour_snapshots": fc["rows"], "contour_note": fc["note"]})
    elif kind == "dam_break":
        out.update(_dam_break_summary(run))
    elif kind in ("stratified_tank", "tank_at_rest"):
        out.update(_rest_summary(run))
    return out


def _lock_summary(run, s) -> dict:
    m = run.meta
    fs = front_speed(run)
    H = m["fluid_depth"]
    D = lock_depth(run)
    out = {"front_speed": fs["U"], "front_speed_err": fs["U_err"], "fit_window_s": [fs["t0"], fs["t1"]],
           "fit_window_m": fs["window_m"], "fit_window_reached": fs["window_reached"], "fit_note": fs["note"],
           "froude_H": fs["U"] / math.sqrt(m["g_prime"] * H), "froude_D": fs["U"] / math.sqrt(m["g_prime"] * D),
           "d_over_h": D / H, "lock_depth": D}
    ref, src = reference_froude_h(D / H)
    out["froude_H_reference"] = ref
    out["froude_H_reference_source"] = src
    from .reference import PAPER_FRONT_SPEED
    for dh, u in PAPER_FRONT_SPEED.items():
        if abs(s - 0.91) < 1e-6 and abs(D / H - dh) < 0.02:
            out["paper_front_speed"] = u   # the paper's own SPH at 300x30
    return out


def _dam_break_summary(run) -> dict:
    T, Z, a = surge_front(run)
    out = {"surge_T_final": float(T[-1]), "surge_Z_final": float(Z[-1]), "column_width": a}
    try:
        c = dam_break_comparison(run)
        out.update({"surge_Z_at_T3": c["Z"], "surge_Z_at_T3_reference": c["Z_reference"],
                    "surge_slope": c["slope"], "surge_slope_reference": c["slope_reference"],
                    "surge_reference": c["reference"]})
    except SPHError as exc:
        out["surge_note"] = str(exc)
    return out


def _rest_summary(run) -> dict:
    """A tank that should stay at rest: the largest speed in any snapshot against
    sqrt(g H), the pressure against hydrostatic (last snapshot), and with two
    phases the interface's RMS displacement and the fraction on the wrong side."""
    m = run.meta
    H, g = m["fluid_depth"], m["gravity"]
    snaps = [run.snapshot(k) for k in range(len(run.snapshot_paths))]
    peak = max(float(np.hypot(s.u, s.v).max()) for s in snaps)
    hyd = hydrostatic_deviation(snaps[-1], gravity=g)
    out = {"peak_speed": peak, "peak_speed_over_sqrt_gH": peak / math.sqrt(g * H) if g > 0 else None,
           "hydrostatic_median": hyd["median"], "hydrostatic_cells": hyd["median_cells"]}
    if m.get("scene_kind") == "stratified_tank":
        from .study import interface_displacement
        t, d, wrong = interface_displacement(run, m["dp"])
        if len(d):
            out["interface_rms_max_dp"] = float(d.max() / m["dp"])
            out["interface_wrong_side_final"] = float(wrong[-1])
    return out


def current_depth(run, snap=None, behind=(1.0, 3.0)) -> float:
    """Mean thickness (m) of the heavy current from the first to the third H behind its head.

    In each x bin of width H/4 inside the window the heavy-fluid thickness is the
    heavy particles' volume (m/rho) per unit length of the bin; the bins are
    averaged.  Only the part of the current beyond the gate counts.
    """
    m = run.meta
    snap = snap or run.snapshot(len(run.snapshot_paths) - 1)
    H, gate = m["fluid_depth"], m["gate_x"]
    heavy = snap.phase == m["heavy_phase"]
    d = _front_dir(run) * (snap.x - gate)           # distance from the gate along the heavy front's travel
    front = np.sort(d[heavy])[-3] if heavy.sum() >= 3 else 0.0
    lo, hi = max(front - behind[1] * H, 0.0), front - behind[0] * H
    if hi <= lo:
        raise SPHError(f"{run.path}: the current is shorter than {behind[0]} H: no depth to measure")
    edges = np.arange(lo, hi + 1e-12, H / 4.0)
    vol = snap.mass / snap.rho
    th = [vol[heavy & (d >= a) & (d < b)].sum() / (b - a) for a, b in zip(edges[:-1], edges[1:])]
    return float(np.mean(th))


def _head_bins(run, snap, behind):
    """The 2 dp bins from behind[0] H to behind[1] H behind the heavy nose (the
    third-foremost heavy particle, as in current_depth) that hold heavy fluid:
    (heavy mask, one particle mask per bin)."""
    m = run.meta
    H, gate, dp = m["fluid_depth"], m["gate_x"], m["dp"]
    heavy = snap.phase == m["heavy_phase"]
    d = _front_dir(run) * (snap.x - gate)
    front = np.sort(d[heavy])[-3] if heavy.sum() >= 3 else 0.0
    edges = np.arange(front - behind[1] * H, front - behind[0] * H + 1e-12, 2.0 * dp)
    sels = [(d >= a) & (d < b) for a, b in zip(edges[:-1], edges[1:])]
    return heavy, [sel for sel in sels if (sel & heavy).any()]


def _film_in(sel, heavy, y):
    """The film of one bin: its light particles lower than its lowest heavy one."""
    return sel & ~heavy & (y < y[sel & heavy].min())


def film_particles(run, snap=None, behind=(0.0, 1.0)) -> np.ndarray:
    """Mask of the light particles under the heavy head: in each bin of
    _head_bins, the light particles lower than the bin's lowest heavy particle."""
    snap = snap or run.snapshot(len(run.snapshot_paths) - 1)
    heavy, sels = _head_bins(run, snap, behind)
    film = np.zeros(len(snap.x), dtype=bool)
    for sel in sels:
        film |= _film_in(sel, heavy, snap.y)
    return film


def bottom_film(run, snap=None, behind=(0.0, 1.0)) -> dict:
    """The light fluid under the heavy current's head.

    In x bins of width 2 dp from behind[0] H to behind[1] H behind the heavy
    nose (the third-foremost heavy particle, as in current_depth), the bed
    row is the particles within 1 dp of the lowest particle of the bin.
    Returns ``coverage``: the fraction of bins whose bed row holds a light
    particle, and ``light_below``: the mean number per bin of light particles
    lower than the bin's lowest heavy particle (film_particles; a one-particle
    film gives 1), and ``bins``."""
    snap = snap or run.snapshot(len(run.snapshot_paths) - 1)
    heavy, sels = _head_bins(run, snap, behind)
    dp = run.meta["dp"]
    cov = below = 0
    for sel in sels:
        bed = sel & (snap.y < snap.y[sel].min() + dp)
        cov += bool((bed & ~heavy).any())
        below += int(_film_in(sel, heavy, snap.y).sum())
    nb = len(sels)
    return {"coverage": cov / nb if nb else float("nan"), "light_below": below / nb if nb else float("nan"),
            "bins": nb}


def _front_dir(run) -> int:
    """+1 when the heavy front travels along +x (the solver's meta.json)."""
    if "front_heavy_dir" not in run.meta:
        raise SPHError(f"{run.path}: meta.json has no front_heavy_dir (a run of an older sph2d): run it again")
    return int(run.meta["front_heavy_dir"]) or 1


def hydrostatic_signed(snap, gravity=9.81, bin_width=None) -> np.ndarray:
    """(p - p_h) / max p_h per particle, p_h as in hydrostatic_deviation (x bins of
    bin_width, default 4 dp)."""
    return _hydrostatic_signed(snap, gravity, bin_width)[0]


def _hydrostatic_signed(snap, gravity, bin_width=None):
    """(p - p_h) / max p_h per particle, and the particles' x-bin and row indices
    (square cells of side bin_width, default 4 dp); p_h as described in
    hydrostatic_deviation."""
    x, y = snap.x, snap.y
    dp = float(np.median(np.sqrt(snap.mass / snap.rho)))
    w = bin_width or 4.0 * dp
    bins = np.floor(x / w + 1e-9).astype(int)
    p_h = np.empty_like(y)
    for b in np.unique(bins):
        idx = np.nonzero(bins == b)[0]
        order = idx[np.argsort(-y[idx], kind="stable")]
        ys, rs = y[order], snap.rho[order]
        integral = np.empty_like(ys)
        integral[0] = rs[0] * 0.5 * dp
        integral[1:] = integral[0] + np.cumsum(0.5 * (rs[1:] + rs[:-1]) * (ys[:-1] - ys[1:]))
        p_h[order] = gravity * integral
    rows = np.floor(y / w + 1e-9).astype(int)
    return (snap.p - p_h) / p_h.max(), bins, rows


def _kept(snap, exclude):
    """The particles outside the x interval exclude (all if None)."""
    keep = np.ones_like(snap.x, dtype=bool)
    if exclude is not None:
        keep &= ~((snap.x > exclude[0]) & (snap.x < exclude[1]))
    return keep


def _cell_means(signed, bins, rows, keep, min_count=8):
    """{(bin, row): mean of signed} over the cells holding at least min_count kept particles."""
    out = {}
    cells = bins.astype(np.int64) * (int(rows.max()) + 1) + rows
    for c in np.unique(cells[keep]):
        sel = keep & (cells == c)
        if sel.sum() >= min_count:
            out[(int(bins[sel][0]), int(rows[sel][0]))] = float(signed[sel].mean())
    return out


def hydrostatic_deviation(snap, gravity=9.81, bin_width=None, exclude=None) -> dict:
    """Pressure against hydrostatic, for a free-surface scene (p = 0 at the surface).

    In each x bin (default width 4 dp) the particles are sorted by height and
    the hydrostatic pressure is g times the integral of the particles' density
    from the surface (the top particle plus dp/2) down to each particle
    (trapezoid rule).  Returns |p - p_h| / max p_h: its median and 95th
    percentile over the particles, leaving out an x interval if given (e.g.
    around a front); and ``median_cells``: the median over square cells of the
    bin width (those holding at least 8 kept particles) of the cell-mean
    (p - p_h) / max p_h, i.e. the deviation of the pressure field once the
    particle-to-particle noise is averaged out (the paper's fig. 8 is a field);
    ``bottom_cells``: the mean of that over the cells of the lowest row.
    """
    signed, bins, rows = _hydrostatic_signed(snap, gravity, bin_width)
    keep = _kept(snap, exclude)
    rel = np.abs(signed[keep])
    cm = _cell_means(signed, bins, rows, keep)
    bottom = [v for (b, r), v in cm.items() if r == rows.min()]
    return {"median": float(np.median(rel)), "p95": float(np.percentile(rel, 95)), "particles": int(keep.sum()),
            "median_cells": float(np.median(np.abs(list(cm.values())))) if cm else float("nan"),
            "bottom_cells": float(np.mean(bottom)) if bottom else float("nan")}


def hydrostatic_deviation_window(run, t, half_width, gravity=9.81, bin_width=None, exclude=None) -> dict:
    """The pressure field against hydrostatic averaged over the snapshots within
    t +- half_width: for each square cell (as in hydrostatic_deviation) the mean
    over those snapshots of its cell-mean (p - p_h) / max p_h, kept where the cell
    holds particles in every snapshot.  What it separates: WCSPH carries an
    acoustic field (after the gate is lifted, the whole column breathes in its
    vertical mode, period ~4H/c, decaying slowly at small alpha) on top of the
    hydrostatic one; averaging over many snapshots at random phase of it (the
    snapshots are further apart than its period) leaves the mean field.
    Returns ``median_cells`` (median over cells of |mean|), ``snapshots``, and
    ``acoustic``: the standard deviation over the snapshots of the mean pressure
    of all particles, over its mean (the size of the breathing)."""
    ts = [(k, tk) for k, tk in enumerate(run.snapshot_times()) if abs(tk - t) <= half_width]
    if not ts:
        raise SPHError(f"no snapshot within {half_width} s of t = {t} s")
    acc, means = {}, []
    for k, _ in ts:
        snap = run.snapshot(k)
        signed, bins, rows = _hydrostatic_signed(snap, gravity, bin_width)
        for c, v in _cell_means(signed, bins, rows, _kept(snap, exclude)).items():
            acc.setdefault(c, []).append(v)
        means.append(float(snap.p.mean()))
    avg = [np.mean(v) for v in acc.values() if len(v) == len(ts)]
    return {"median_cells": float(np.median(np.abs(avg))) if avg else float("nan"), "snapshots": len(ts),
            "acoustic": float(np.std(means) / np.mean(means)) if len(means) > 1 else float("nan")}


def mixing_thickness(snap, heavy_phase=1, bin_width=None) -> float:
    """Thickness (m) of the band where both phases are found, averaged over x bins
    holding both: from the lowest light particle to the highest heavy one."""
    w = bin_width or 2.0 * np.median(snap.h)
    heavy = snap.phase == heavy_phase
    bins = np.floor((snap.x - snap.x.min()) / w).astype(int)
    th = []
    for b in np.unique(bins):
        sel = bins == b
        hy, ly = snap.y[sel & heavy], snap.y[sel & ~heavy]
        if len(hy) and len(ly):
            th.append(max(0.0, hy.max() - ly.min()))
    return float(np.mean(th)) if th else 0.0


def resolution_extrapolation(rows, values, order=None) -> dict:
    """Where a quantity converges with resolution: least squares of
    F(n) = F_inf - C n^-p through (rows n, values F) (Richardson's form).

    ``order`` p fixed (e.g. 1, first order in dp): F_inf and C by linear least
    squares, with the standard error of F_inf (3 or more points).  ``order=None``:
    p too, as the best fit over p in [0.25, 4] (4 or more points; a scan, since
    the residual is not linear in p).  Returns F_inf, F_inf_err (fixed order only,
    else nan), C, p, points, rms (residual), p_at_edge (the fitted p is an end of
    the scanned range: the data do not determine it, and F_inf means little)."""
    n = np.asarray(rows, dtype=float)
    f = np.asarray(values, dtype=float)
    need = 3 if order is not None else 4
    if len(n) < need or len(np.unique(n)) < need:
        raise SPHError(f"resolution_extrapolation: {need} or more distinct resolutions needed, got {len(np.unique(n))}")

    def fit(p):
        A = np.vstack([np.ones_like(n), -n ** -p]).T
        coef, *_ = np.linalg.lstsq(A, f, rcond=None)
        return coef, A, float(np.sum((f - A @ coef) ** 2))

    if order is None:
        ps = np.linspace(0.25, 4.0, 376)
        p = float(ps[int(np.argmin([fit(q)[2] for q in ps]))])
    else:
        p = float(order)
    coef, A, ssr = fit(p)
    err = float("nan")
    if order is not None:           # 3 or more points, so n - 2 > 0
        cov = ssr / (len(n) - 2) * np.linalg.inv(A.T @ A)
        err = float(math.sqrt(cov[0, 0]))
    edge = order is None and (p <= 0.25 + 1e-12 or p >= 4.0 - 1e-12)
    return {"F_inf": float(coef[0]), "F_inf_err": err, "C": float(coef[1]), "p": p, "points": len(n),
            "rms": math.sqrt(ssr / len(n)), "p_at_edge": bool(edge)}


def mixing_series(run, every=0.25) -> tuple[np.ndarray, np.ndarray]:
    """mixing_thickness against time: (t in s, thickness in m) over the snapshots
    after settling, one about every ``every`` seconds."""
    ts = run.snapshot_times()
    out_t, out_m, last = [], [], -np.inf
    for k, t in enumerate(ts):
        if t < last + every - 1e-9:
            continue
        s = run.snapshot(k)
        if s.stage != 1:
            continue
        out_t.append(s.t)
        out_m.append(mixing_thickness(s, run.meta["heavy_phase"]))
        last = t
    return np.array(out_t), np.array(out_m)
