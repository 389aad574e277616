"""Figures from a run (matplotlib, PNG, axes with units)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .reference import PHI_MAX_LOSS, H_OVER_H_BENJAMIN


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_snapshot(run, t=None, path=None, depth_lines=True) -> Path:
    """Particles coloured by phase at time t (default: the last snapshot), with
    the h/H = 0.5 (Benjamin) and 0.347 (maximum loss) lines."""
    plt = _plt()
    snap = run.snapshot_at(t) if t is not None else run.snapshot(len(run.snapshot_paths) - 1)
    m = run.meta
    H = m["fluid_depth"]
    fig, ax = plt.subplots(figsize=(12, 2.6))
    heavy = snap.phase == m["heavy_phase"]
    ax.scatter(snap.x[~heavy], snap.y[~heavy], s=1.5, c="#9ecae1", lw=0, label="light")
    ax.scatter(snap.x[heavy], snap.y[heavy], s=1.5, c="#08306b", lw=0, label="heavy")
    ax.scatter(snap.xb, snap.yb, s=0.5, c="k", lw=0)
    if depth_lines and m["g_prime"] > 0:
        ax.axhline(H_OVER_H_BENJAMIN * H, color="r", ls="--", lw=0.8, label="h/H = 0.5 (Benjamin)")
        ax.axhline(PHI_MAX_LOSS * H, color="orange", ls=":", lw=0.8, label="h/H = 0.347 (max. loss)")
    tstar = snap.t / m["time_scale"] if m["time_scale"] > 0 else float("nan")
    ax.set_title(f"{m.get('title', '')}: t = {snap.t:.3f} s (t* = {tstar:.2f})")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7, markerscale=4, ncol=4)
    fig.tight_layout()
    out = Path(path) if path else run.path / "snapshot.png"
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out


def plot_snapshot_grid(runs, t_star, path, panel_height=1.25) -> Path:
    """The paper's fig. 10: one panel per run at t* = t_star (or the run's last
    snapshot if it ended sooner, which the panel's title then says), rows by
    density ratio, columns by resolution.  ``runs``: {(row label, column label): run}."""
    plt = _plt()
    rows = list(dict.fromkeys(r for r, _ in runs))
    cols = list(dict.fromkeys(c for _, c in runs))
    fig, axes = plt.subplots(len(rows), len(cols), figsize=(4.2 * len(cols), panel_height * len(rows) + 0.6),
                             squeeze=False, sharex=True, sharey=True)
    for i, r in enumerate(rows):
        for j, c in enumerate(cols):
            ax = axes[i][j]
            run = runs.get((r, c))
            if run is None:
                ax.set_axis_off()
                continue
            m = run.meta
            snap = run.snapshot_at(min(t_star * m["time_scale"], run.series["t"][-1]))
            heavy = snap.phase == m["heavy_phase"]
            size = 0.3 * (m["dp"] / (2.0 / 600)) ** 2     # the same ink per area at every resolution
            ax.scatter(snap.x[~heavy], snap.y[~heavy], s=size, c="#9ecae1", lw=0, rasterized=True)
            ax.scatter(snap.x[heavy], snap.y[heavy], s=size, c="#08306b", lw=0, rasterized=True)
            ts = snap.t / m["time_scale"]
            ax.set_title(f"{r}, {c}: t = {snap.t:.2f} s, t* = {ts:.2f}", fontsize=8)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=7)
            if i == len(rows) - 1:
                ax.set_xlabel("x (m)", fontsize=8)
            if j == 0:
                ax.set_ylabel("y (m)", fontsize=8)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out


def plot_pressure_field(run, t, path, gravity=None) -> Path:
    """The paper's fig. 8: the pressure at time t (particles coloured by p, kPa)
    and its deviation from hydrostatic, (p - p_h)/max p_h (analysis.hydrostatic_deviation's
    reference: g times the density integrated down each 4 dp column)."""
    from .analysis import hydrostatic_signed
    plt = _plt()
    m = run.meta
    snap = run.snapshot_at(t)
    signed = hydrostatic_signed(snap, gravity or m["gravity"])
    fig, axes = plt.subplots(2, 1, figsize=(12, 4.6), sharex=True)
    sc = axes[0].scatter(snap.x, snap.y, c=snap.p / 1e3, s=1.5, lw=0, cmap="viridis", rasterized=True)
    fig.colorbar(sc, ax=axes[0], label="p (kPa)", pad=0.01)
    lim = max(0.02, float(np.percentile(np.abs(signed), 95)))
    sc = axes[1].scatter(snap.x, snap.y, c=signed, s=1.5, lw=0, cmap="RdBu_r", vmin=-lim, vmax=lim, rasterized=True)
    fig.colorbar(sc, ax=axes[1], label="(p - p_hydrostatic) / max p_h", pad=0.01)
    tstar = snap.t / m["time_scale"] if m["time_scale"] > 0 else float("nan")
    axes[0].set_title(f"{m.get('title', '')}: pressure at t = {snap.t:.3f} s (t* = {tstar:.2f})")
    axes[1].set_title("deviation from hydrostatic (column-integrated density)")
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_ylabel("y (m)")
    axes[1].set_xlabel("x (m)")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out


def plot_fronts(run, path=None, fit=None) -> Path:
    """Heavy and light front positions (from the gate) against time, with the fit line."""
    plt = _plt()
    s = run.series
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(s["t"], s["front_heavy"], label="heavy front")
    ax.plot(s["t"], s["front_light"], label="light front")
    if fit:
        tt = np.array([fit["t0"], fit["t1"]])
        x0 = fit["x0"] - fit["U"] * 0.0
        ax.plot(tt, fit["x0"] + fit["U"] * (tt - fit["t0"]), "k--", lw=1,
                label=f"fit U = {fit['U']:.4f} m/s")
        del x0
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance from gate (m)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    out = Path(path) if path else run.path / "fronts.png"
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out
