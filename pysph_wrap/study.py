"""The paper's study, one command each (python -m pysph_wrap validate |
convergence | stability).  Each run lives in OUT/runs/<name>; a finished run
is reused, an interrupted one resumed from its checkpoint, so the commands can
be stopped and started again.  Reports (markdown + PNG) go into OUT.

t* = t sqrt(g'/H) throughout (docs/model.md).
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from .analysis import current_depth, front_speed, hydrostatic_deviation, hydrostatic_deviation_window, mixing_thickness
from .case import Case
from .errors import SPHError
from .io import load
from .reference import (FR_H_HAERTEL_FREE_SLIP, PAPER_CURRENT_DEPTH, PAPER_D05_FRONT, PAPER_FRONT_SPEED,
                        PHI_MAX_LOSS, SHIN_D05_FRONT, benjamin_froude_h, reference_froude_h, shin_froude_d)
from .runner import find_executable, run

#: Table 1 of the paper: (heavy, light) densities
DENSITY_PAIRS = {"s0976": (1025.0, 1000.0), "s095": (1000.0, 950.0), "s091": (1000.0, 910.0)}
#: targets of the validation (issue 5), stated before measuring
TOL_FRONT = 0.05      # D/H = 0.5 front positions against Shin et al.
TOL_FR_H = 0.10       # full-depth F_H against Haertel et al. free-slip
TOL_PRESSURE = 0.02   # median relative deviation from hydrostatic away from the fronts
#: half width (s) of the window of snapshots averaged for the mean pressure field
#: (hydrostatic_deviation_window); reported beside the instantaneous value, not judged
PRESSURE_WINDOW = 0.25


#: the formulations a study compares (a curve or row each) and the &numerics keys each sets:
#: 'paper' the paper's preset; 'multiphase' that preset with the volume-weighted forms (the two
#: rows of the reports committed before the default changed); 'adami' the preset with dummy
#: walls only (the ablation); 'sph2d' the solver's default formulation (docs/formulation.md).
#: INGREDIENTS below adds the default's ingredients to the preset one at a time:
#: '+walls' dummy walls with their guard (the paper's force gate kept: the default's dummy gate
#: is the last rung), '+density' then the volume-weighted forms and the
#: MLS filter, '+h2' then h = 2 dp, '+hydrostatic' then the hydrostatic EOS (with it, unless
#: given: the sound speed 3x lower, density diffusion in place of the filter, 1,000 settling
#: steps; docs/formulation.md) without the pressure split, '+xsph-off' then XSPH off (the default
#: before 2026-12-21, 'sph2d-no-split'), '+split' then the pressure split (the default until the
#: seventeenth session, 'sph2d-force-gate'); the default then adds the dummy gate.
FORMULATIONS = {"paper": {"formulation": "paper"},
                "multiphase": {"formulation": "paper", "sph_form": "multiphase"},
                "adami": {"formulation": "paper", "wall_model": "adami", "gate_model": "force"}}
FORMULATIONS["+walls"] = {**FORMULATIONS["adami"], "wall_guard": True}
FORMULATIONS["+density"] = {**FORMULATIONS["+walls"], "sph_form": "multiphase", "density_filter": "mls"}
FORMULATIONS["+h2"] = {**FORMULATIONS["+density"], "h_factor": 2.0}
# (auto: hydrostatic in a lock; the split, on with it unless given, is the last rung's)
# (the viscosity's pairs back to the default's, which in these free-slip scenes are the preset's
# approaching ones: 'auto' takes all pairs only at a no-slip wall)
FORMULATIONS["+hydrostatic"] = {**FORMULATIONS["+h2"], "eos_reference": "auto", "pressure_split": False,
                                 "viscosity_pairs": "auto"}
FORMULATIONS["sph2d"] = {"formulation": "sph2d"}
#: the default with the paper's force gate (the fluids meet through its 4.4 dp gap, whose
#: collapse pushes the current): the default until the seventeenth session (docs/formulation.md,
#: "The dummy gate is the locks' default"), the ladder's rung before the last
FORMULATIONS["sph2d-force-gate"] = {"formulation": "sph2d", "gate_model": "force"}
FORMULATIONS["+split"] = FORMULATIONS["sph2d-force-gate"]
#: the default without the pressure split (its pair terms see the whole pressure) and with the
#: force gate: the default before 2026-12-21 (docs/formulation.md, "The pressure split at a free
#: surface")
FORMULATIONS["sph2d-no-split"] = {**FORMULATIONS["sph2d-force-gate"], "pressure_split": False}
FORMULATIONS["+xsph-off"] = FORMULATIONS["sph2d-no-split"]
#: the force-gate default with the viscosity (eqs. 6-7) on all pairs in every scene, not only at
#: a no-slip wall (docs/formulation.md, "The viscosity's pairs follow the scene": measured, not
#: the default)
FORMULATIONS["sph2d-viscosity-all"] = {**FORMULATIONS["sph2d-force-gate"], "viscosity_pairs": "all"}
#: the default released as laid out (the default's gate since the seventeenth session; the name
#: kept for the thirteenth session's commands in docs/formulation.md)
FORMULATIONS["sph2d-dummy-gate"] = {"formulation": "sph2d", "gate_model": "dummy"}
#: the ladder of the accuracy-against-cost chart (scripts/ingredient_chart.py), each rung one
#: ingredient group on top of the one before; its last rung is the default
INGREDIENTS = ("paper", "+walls", "+density", "+h2", "+hydrostatic", "+xsph-off", "+split", "sph2d")
_FORM_STYLE = {"paper": "o-", "multiphase": "s--", "adami": "^-.", "+walls": "^-", "+density": "s-",
               "+h2": "v-", "+hydrostatic": "P-", "+xsph-off": "X-", "+split": "h-", "sph2d": "D-",
               "sph2d-dummy-gate": "d--", "sph2d-force-gate": "h--", "sph2d-no-split": "X--",
               "sph2d-viscosity-all": "*--"}


def report_table(path) -> list[dict]:
    """The rows (dicts by column header) of the first markdown table of a report this module
    wrote (convergence, stability: one row per run).  The column the reports before 2026-12-16
    called 'sph_form' is returned as 'formulation', its name since."""
    rows, header = [], None
    for line in Path(path).read_text().splitlines():
        if not line.startswith("|"):
            if header is not None:
                break
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = ["formulation" if c == "sph_form" else c for c in cells]
        elif not set(line) <= set("|- "):
            rows.append(dict(zip(header, cells)))
    if header is None:
        raise SPHError(f"{path}: no table")
    return rows


def _form_label(form, c_factor=None):
    return ("" if form == "paper" else f", {form}") + ("" if c_factor is None else f", c_factor = {c_factor:g}")


def _style(form, c_factor=None):
    return _FORM_STYLE[form] if c_factor is None else _FORM_STYLE[form][0] + ":"


def _save(fig, ax, path):
    """Grid, legend, layout, write the PNG, free the figure; returns the path."""
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    _plt().close(fig)
    return Path(path)


def run_or_reuse(case: Case, out: Path, threads=None, quiet=False, method="exe"):
    """Run a case into out, reusing a finished run and resuming an interrupted one.

    A run the solver stopped as failed (exit status 2: the state went bad, e.g.
    a particle thrown out; deterministic, so running it again would fail
    again) is kept and returned as it is, with its time series up to the
    failure: the studies measure what it has and report where it failed."""
    meta = out / "meta.json"
    if meta.exists():
        m = json.loads(meta.read_text())
        # reused or resumed only when made from this case by this solver build; else run again
        if not (case_matches(out, case) and m.get("version") == solver_version()):
            if not quiet:
                print(f"{out.name}: made from another case or solver version "
                      f"({m.get('version')}): running it again", file=sys.stderr)
            return _run_keep_failed(case, out, threads, quiet, method, overwrite=True)
        # (a solver failure leaves last_good.bin; an output failure, also "failed", does not)
        if m.get("status") == "done" or (m.get("status") == "failed" and (out / "last_good.bin").exists()):
            return load(out)
        if (out / "checkpoint.bin").exists():
            return _run_keep_failed(case, out, threads, quiet, method, resume=True)
        return _run_keep_failed(case, out, threads, quiet, method, overwrite=True)
    return _run_keep_failed(case, out, threads, quiet, method)


def solver_version(exe=None) -> str:
    """The version string the solver writes into meta.json (sph2d --version)."""
    p = subprocess.run([find_executable(exe), "--version"], capture_output=True, text=True)
    if p.returncode != 0:
        raise SPHError(f"sph2d --version failed: {p.stderr.strip()}")
    return p.stdout.split()[-1]


def run_all(jobs, threads=None, quiet=False, scheduler="local") -> dict:
    """The studies' engine: run every (name, case, outdir) (sweep.run_many: one Dask task
    each unless scheduler is "serial"), then {name: the loaded run}."""
    from .sweep import run_many
    run_many(jobs, scheduler=scheduler, threads=threads, progress=not quiet, quiet=quiet)
    return {name: load(out) for name, _, out in jobs}


def case_matches(out: Path, case: Case) -> bool:
    """True when the run in out was made from this case (same namelist text)."""
    import tempfile
    f = out / "case.nml"
    if not f.exists():
        return False
    with tempfile.TemporaryDirectory() as td:
        return case.write(Path(td) / "case.nml").read_text() == f.read_text()


def _run_keep_failed(case, out, threads, quiet, method="exe", **kw):
    try:
        return run(case, out, threads=threads, quiet=quiet, method=method, **kw)
    except SPHError as e:
        if getattr(e, "status", None) == 2 and (out / "meta.json").exists():
            if not quiet:
                print(f"{out.name}: {e}", file=sys.stderr)
            return load(out)
        raise


def _status(res) -> str:
    """'done', or where and why the run failed."""
    m = res.meta
    if m.get("status") == "done":
        return "done"
    ts = m.get("time_scale") or 0.0
    t = m.get("t_final", res.series["t"][-1] if len(res.series["t"]) else 0.0)
    where = f" at t* = {t / ts:.2f}" if ts > 0 else f" at t = {t:.3g} s"
    msg = m.get("message", "")
    cause = msg.split(" s: ", 1)[-1][:90]     # the solver's message after "run failed at step N, t = T s: "
    return f"{m.get('status', '?')}{where}: {cause}"


def _case(pair, d_over_h, nx, t_end_star, settle_steps, formulation=None, c_factor=None):
    rho_h, rho_l = DENSITY_PAIRS[pair]
    case = Case.lock_exchange(s=rho_l / rho_h, d_over_h=d_over_h, nx=nx, rho_heavy=rho_h,
                              t_end_star=t_end_star, stop_at_wall=True, snapshot_dt=0.05)
    if settle_steps is not None:
        case["numerics"]["settle_steps"] = settle_steps
    case["numerics"].update(FORMULATIONS[formulation or "paper"])
    if c_factor is not None:
        case["numerics"]["c_factor"] = c_factor
    return case


def _front_at(res, tstar):
    t = tstar * res.meta["time_scale"]
    s = res.series
    if t > s["t"][-1]:
        return float("nan")
    return float(np.interp(t, s["t"], s["front_heavy"]))


def _film(res, snap):
    """The light film under the head (analysis.bottom_film), 0-1 H behind the nose."""
    from .analysis import bottom_film
    f = bottom_film(res, snap)
    return {"film_coverage": f["coverage"], "film_light_below": f["light_below"]}


def measure(res) -> dict:
    """The observables of one lock-exchange run."""
    m = res.meta
    fs = front_speed(res)
    H = m["fluid_depth"]
    from .analysis import lock_depth
    D = lock_depth(res)
    ts = m["time_scale"]
    t57 = min(5.7 * ts, res.series["t"][-1])
    snap = res.snapshot_at(t57)
    xf = m["gate_x"] + m["front_heavy_dir"] * np.interp(snap.t, res.series["t"], res.series["front_heavy"])
    try:
        depth = current_depth(res, snap)
    except SPHError:
        depth = float("nan")
    excl = tuple(sorted((m["gate_x"] - (xf - m["gate_x"]), xf)))   # the fronts, both ways from the gate
    excl = (excl[0] - 0.1, excl[1] + 0.1)
    hyd = hydrostatic_deviation(snap, gravity=m["gravity"], exclude=excl)
    try:   # the same field averaged over the snapshots within PRESSURE_WINDOW s (the acoustic part out)
        win = hydrostatic_deviation_window(res, snap.t, PRESSURE_WINDOW, gravity=m["gravity"], exclude=excl)
    except SPHError:
        win = {"median_cells": float("nan"), "snapshots": 0, "acoustic": float("nan")}
    F_H = fs["U"] / math.sqrt(m["g_prime"] * H)
    return {"U": fs["U"], "U_err": fs["U_err"], "fit_t": [fs["t0"], fs["t1"]],
            "F_H": F_H, "F_D": fs["U"] / math.sqrt(m["g_prime"] * D),
            # the particle rows across the lock's heavy layer, and the front-speed deficit against
            # the reference (DNS at full depth, Shin et al. below): what the deficit scales with
            "rows_D": round(D / m["dp"]), "speed_deficit": 1.0 - F_H / reference_froude_h(D / H)[0],
            "d_over_h": D / H, "depth": depth, "depth_over_H": depth / H, "t_star_depth": snap.t / ts,
            "pressure_median": hyd["median"], "pressure_p95": hyd["p95"],
            "pressure_cells_median": hyd["median_cells"], "pressure_bottom_cells": hyd["bottom_cells"],
            "pressure_window_cells": win["median_cells"], "pressure_window_snapshots": win["snapshots"],
            "pressure_acoustic": win["acoustic"],
            "mixing": mixing_thickness(snap), **_film(res, snap), "status": _status(res),
            "front_2.55": _front_at(res, 2.55), "front_4.95": _front_at(res, 4.95),
            "c_heavy": float(m["sound_speed"][0]), "steps": int(m["steps"]),
            "wall_seconds": m["wall_seconds"], "particle_steps": (m["n_fluid"] + m["n_boundary"]) *
            (m["steps"] + m["settle_steps"]), "nx": round(m["tank_length"] / m["dp"]), "s": min(m["rho0"]) / max(m["rho0"])}


def _row(name, measured, ref, tol, src):
    err = (measured - ref) / ref if ref else float("nan")
    ok = "pass" if abs(err) <= tol else "FAIL"
    return f"| {name} | {measured:.4g} | {ref:.4g} | {100 * err:+.1f} % | {100 * tol:.0f} % | {ok} | {src} |"


def validation_runs() -> dict:
    """The validation set's runs by name: (density pair, D/H)."""
    runs = {f"full_{p}": (p, 1.0) for p in DENSITY_PAIRS}
    runs.update({f"partial_{int(100 * d)}_s091": ("s091", d) for d in (0.35, 0.5, 0.7)})
    return runs


def validate(out="validation", nx=300, threads=None, only=None, settle_steps=None, t_end_star=None, quiet=False,
             scheduler="local",
             formulation=None):
    """Table 1's three density ratios at full depth and D/H = 0.35, 0.5, 0.7 for s = 0.91.

    ``formulation`` (a key of FORMULATIONS; None: 'paper', the paper's preset) sets every case; use another
    ``out`` for another form, since finished runs in ``out`` are reused."""
    out = Path(out)
    runs = validation_runs()
    if only:
        runs = {k: v for k, v in runs.items() if k in only}
        if not runs:
            raise SPHError(f"--only: no such run; choose from full_s0976, full_s095, full_s091, "
                           f"partial_35_s091, partial_50_s091, partial_70_s091")
    done = run_all([(name, _case(pair, d, nx, t_end_star or 12.0, settle_steps, formulation), out / "runs" / name)
                    for name, (pair, d) in runs.items()], threads, quiet, scheduler)
    results = {name: (res, measure(res)) for name, res in done.items()}
    form = f"formulation '{formulation or 'paper'}' (study.FORMULATIONS)"
    lines = [f"# Validation report ({nx}x{nx // 10}, {form} of docs/model.md)", "",
             "| quantity | measured | reference | error | tolerance | | source |", "|---|---|---|---|---|---|---|"]
    for name, (res, mm) in results.items():
        if name.startswith("full"):
            lines.append(_row(f"{name}: F_H", mm["F_H"], FR_H_HAERTEL_FREE_SLIP, TOL_FR_H, "Haertel et al. 2000, free-slip"))
            paper_u = PAPER_FRONT_SPEED[1.0] if name == "full_s091" else None
            if paper_u:
                lines.append(_row(f"{name}: U (m/s)", mm["U"], paper_u, TOL_FR_H, "the paper's SPH, 300x30"))
                lines.append(_row(f"{name}: current depth h (m) at t* = {mm['t_star_depth']:.2f}", mm["depth"],
                                  PAPER_CURRENT_DEPTH[1.0], TOL_FR_H, "the paper's SPH"))
        else:
            ref = shin_froude_d(mm["d_over_h"])
            lines.append(_row(f"{name}: F_D", mm["F_D"], ref, TOL_FR_H, "Shin et al. 2004 theory"))
            if name == "partial_50_s091":
                for (ts, xs), (_, xp) in zip(SHIN_D05_FRONT, PAPER_D05_FRONT):
                    lines.append(_row(f"{name}: front at t* = {ts} (m)", mm[f"front_{ts}"], xs, TOL_FRONT,
                                      f"Shin et al. 2004 experiment (paper's SPH: {xp} m)"))
        lines.append(f"| {name}: h/H | {mm['depth_over_H']:.3f} | {PHI_MAX_LOSS:.3f}-0.5 | | | "
                     f"{'pass' if PHI_MAX_LOSS <= mm['depth_over_H'] <= 0.5 else 'FAIL'} | Benjamin 1968 bounds |")
        lines.append(f"| {name}: pressure vs hydrostatic (median) | {100 * mm['pressure_median']:.1f} % | 0 | | "
                     f"{100 * TOL_PRESSURE:.0f} % | {'pass' if mm['pressure_median'] <= TOL_PRESSURE else 'FAIL'} | "
                     f"away from the fronts, particle values |")
        # the same field averaged over cells of 4 dp (the noise averaged out): reported, not judged,
        # so that the pass/fail above stays on the stricter particle values
        lines.append(f"| {name}: pressure vs hydrostatic, 4 dp cell means (median; lowest cell row mean) | "
                     f"{100 * mm['pressure_cells_median']:.1f} %; {100 * mm['pressure_bottom_cells']:+.1f} % | 0 | | "
                     f"| info | the field without the particle noise; the lowest row is next to the bottom wall |")
        lines.append(f"| {name}: pressure vs hydrostatic, 4 dp cell means averaged over the "
                     f"{mm.get('pressure_window_snapshots', 0)} snapshots within +-{PRESSURE_WINDOW} s (median); "
                     f"breathing (std of the mean pressure over them) | "
                     f"{100 * mm.get('pressure_window_cells', float('nan')):.1f} %; "
                     f"{100 * mm.get('pressure_acoustic', float('nan')):.1f} % | 0 | | | info | the mean field "
                     f"without the acoustic oscillation (analysis.hydrostatic_deviation_window) |")
    lines += ["", "| run | U (m/s) | F_H | F_D | speed deficit; x rows in D | fit window (s) | h/H | mixing band (m) "
              "| light film under the head (bed coverage; particles per 2 dp) | wall s | particle-steps |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (res, mm) in results.items():
        lines.append(f"| {name} | {mm['U']:.4f} +- {mm['U_err']:.4f} | {mm['F_H']:.3f} | {mm['F_D']:.3f} | "
                     f"{100 * mm['speed_deficit']:.0f} %; {mm['speed_deficit'] * mm['rows_D']:.1f} ({mm['rows_D']}) | "
                     f"{mm['fit_t'][0]:.2f}-{mm['fit_t'][1]:.2f} | {mm['depth_over_H']:.3f} | {mm['mixing']:.4f} | "
                     f"{mm.get('film_coverage', float('nan')):.2f}; {mm.get('film_light_below', float('nan')):.1f} | "
                     f"{mm['wall_seconds']:.0f} | {mm['particle_steps']:.3g} |")
    figs = _validation_figures(results, out)
    lines += [""] + [f"![{f.stem}]({f.name})" for f in figs]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    (out / "results.json").write_text(json.dumps({k: v[1] for k, v in results.items()}, indent=2))
    return out / "report.md"


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _validation_figures(results, out: Path):
    from .plots import plot_snapshot
    plt = _plt()
    figs = []
    for name, (res, mm) in results.items():
        if name in ("full_s091", "partial_50_s091"):
            for ts in ((5.7,) if name == "full_s091" else (2.55, 4.95)):
                f = out / f"fig_{name}_tstar{ts}.png"
                # (at the run's end if it stopped sooner: the figure's title gives its t*)
                plot_snapshot(res, t=min(ts * res.meta["time_scale"], res.snapshot_times()[-1]), path=f)
                figs.append(f)
    # Froude number against D/H with the Shin and Benjamin curves (paper fig. 7)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    dh = np.linspace(0.1, 1.0, 100)
    ax.plot(dh, [shin_froude_d(d) for d in dh], "k-", label="Shin et al. 2004: F_D = sqrt(2 - D/H)/2")
    ax.plot(dh, [benjamin_froude_h(d / 2) / math.sqrt(d) for d in dh], "k--", label="Benjamin, h = D/2")
    for name, (res, mm) in results.items():
        ax.plot(mm["d_over_h"], mm["F_D"], "o", label=f"{name} ({mm['nx']}x{mm['nx'] // 10})")
    ax.set_xlabel("D/H")
    ax.set_ylabel("F_D = U / sqrt(g' D)")
    figs.append(_save(fig, ax, out / "fig_froude_vs_depth.png"))
    # current depth against D/H (paper fig. 6): theory h = D/2 (Shin et al.; Benjamin at D = H),
    # Benjamin's maximum-loss depth at full depth, the paper's SPH; no measured depths were retrieved
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.axhline(0.5, color="k", ls="-", label="h/D = 1/2 (Shin et al. 2004; Benjamin at D = H)")
    ax.plot([1.0], [PHI_MAX_LOSS], "kv", label=f"Benjamin, maximum loss: h/H = {PHI_MAX_LOSS:.3f}")
    H = next(iter(results.values()))[0].meta["fluid_depth"]   # the paper's tank: PAPER_CURRENT_DEPTH is in m
    ax.plot(list(PAPER_CURRENT_DEPTH), [h / (H * d) for d, h in PAPER_CURRENT_DEPTH.items()], "ks", mfc="none",
            label="the paper's SPH (300x30)")
    for name, (res, mm) in results.items():
        if np.isfinite(mm["depth"]):
            ax.plot(mm["d_over_h"], mm["depth"] / (mm["d_over_h"] * res.meta["fluid_depth"]), "o",
                    label=f"{name} ({mm['nx']}x{mm['nx'] // 10}, t* = {mm['t_star_depth']:.1f})")
    ax.set_xlabel("D/H")
    ax.set_ylabel("current depth h / D")
    ax.set_ylim(0.0, 1.0)
    figs.append(_save(fig, ax, out / "fig_current_depth.png"))
    # the pressure field and its deviation from hydrostatic (paper fig. 8)
    if "full_s091" in results:
        from .plots import plot_pressure_field
        res = results["full_s091"][0]
        figs.append(plot_pressure_field(res, min(5.7 * res.meta["time_scale"], res.series["t"][-1]),
                                        out / "fig_pressure_full_s091.png"))
    figs.append(deficit_chart([mm for _, mm in results.values()], out / "fig_speed_deficit.png"))
    # interface sharpness over time: the band where both phases are found (analysis.mixing_series)
    from .analysis import mixing_series
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for name, (res, mm) in results.items():
        t, band = mixing_series(res)
        ax.plot(t / res.meta["time_scale"], band / res.meta["dp"], label=name)
    ax.set_xlabel("t* = t sqrt(g'/H)")
    ax.set_ylabel("mixing band (dp)")
    ax.set_title("highest heavy minus lowest light particle, mean over x bins", fontsize=8)
    figs.append(_save(fig, ax, out / "fig_mixing.png"))
    # accuracy against cost
    figs.append(accuracy_cost_chart([mm for _, mm in results.values()], out / "fig_accuracy_cost.png"))
    return figs


def _curve_key(m):
    """One curve per density ratio, formulation and c_factor (the charts' grouping)."""
    return round(m["s"], 3), m.get("form", "paper"), m.get("c_factor")


def _curves(measures):
    return sorted({_curve_key(m) for m in measures}, key=lambda k: (k[0], k[1], k[2] or 0.0))


def deficit_chart(measures, path):
    """The front-speed deficit against dp/D (the particle spacing over the lock's
    heavy depth), one marker set per curve (_curve_key), full and partial depth
    alike, with the least-squares line through the origin for each: a deficit
    that follows dp/D is a resolution error of the layer that drives the current."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for s, form, cf in _curves(measures):
        mm = [m for m in measures if _curve_key(m) == (s, form, cf)]
        x = np.array([1.0 / m["rows_D"] for m in mm])
        y = np.array([m["speed_deficit"] for m in mm])
        label = f"s = {s}" + _form_label(form, cf)
        line, = ax.plot(x, y, "o", label=label)
        k = float(x @ y / (x @ x))
        xs = np.linspace(0.0, 1.1 * x.max(), 10)
        ax.plot(xs, k * xs, "-", color=line.get_color(), lw=0.8, label=f"{label}: deficit = {k:.1f} dp/D")
        for m, xi, yi in zip(mm, x, y):
            ax.annotate(f"{m['nx']}x{m['nx'] // 10}, D/H={m['d_over_h']:.2g}", (xi, yi), fontsize=6)
    ax.set_xlabel("dp / D (1 / particle rows across the lock's heavy layer)")
    ax.set_ylabel("front-speed deficit 1 - F / F_reference")
    ax.set_xlim(left=0.0)
    return _save(fig, ax, path)


def accuracy_cost_chart(measures, path):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    # one curve per density ratio (and per formulation and c_factor where measures carry them)
    for s, form, cf in _curves(measures):
        mm = sorted([m for m in measures if _curve_key(m) == (s, form, cf)], key=lambda m: m["particle_steps"])
        err = [abs(m["speed_deficit"]) for m in mm]
        ax.plot([m["particle_steps"] for m in mm], err, _style(form, cf), label=f"s = {s}" + _form_label(form, cf))
        for m, e in zip(mm, err):
            ax.annotate(f"{m['nx']}x{m['nx'] // 10}, D/H={m['d_over_h']:.2g}", (m["particle_steps"], e), fontsize=6)
    ax.set_xscale("log")
    # particle-steps (settling included), not seconds: the same for any machine, thread count or load;
    # at the measured 3-4e6 particle-steps/s (2 threads, docs/performance.md) 1e9 is about 5 minutes
    ax.set_xlabel("cost: particle-steps (fluid + boundary, settling included)")
    ax.set_ylabel("|F_H - reference| / reference")
    ax.set_title("accuracy against cost")
    return _save(fig, ax, path)


def convergence(out="convergence", nx=(200, 300, 400, 500, 600), pairs=tuple(DENSITY_PAIRS), threads=None,
                scheduler="local",
                settle_steps=None, t_end_star=None, quiet=False, forms=("paper",), c_factors=(None,),
                d_over_h=1.0):
    """Table 1 x Table 2: F_H against resolution (paper fig. 9) and the
    accuracy-against-cost chart; ``forms``: the formulations to compare (FORMULATIONS);
    ``c_factors``: &numerics c_factor values (None: the default, 10), one curve each,
    so the chart shows what a lower sound speed saves and what it costs in F_H;
    ``d_over_h`` < 1: the partial-depth lock (F_D against Shin et al. instead).
    Each curve of 3 or more completed runs is extrapolated in resolution
    (analysis.resolution_extrapolation: first order, and with the order fitted
    from 4 runs) to say where it converges."""
    if not (0.0 < d_over_h <= 1.0):
        raise SPHError(f"--d-over-h: {d_over_h} must lie in (0, 1]")
    partial = d_over_h < 1.0
    key_f = "F_D" if partial else "F_H"
    out = Path(out)
    rows = []
    runs = {}
    for form in forms:
        if form not in FORMULATIONS:
            raise SPHError(f"--forms: {form}: allowed {', '.join(FORMULATIONS)}")
    for p in pairs:
        if p not in DENSITY_PAIRS:
            raise SPHError(f"--pairs: {p}: allowed {', '.join(DENSITY_PAIRS)}")
    plan = []
    for p in pairs:
        for form in forms:
            for cf in c_factors:
                for n in nx:
                    name = (f"{p}_{n}" + ("" if form == "paper" else f"_{form}") +
                            ("" if cf is None else f"_c{cf:g}") + (f"_d{round(100 * d_over_h)}" if partial else ""))
                    plan.append((name, p, form, cf, n,
                                 _case(p, d_over_h, n, t_end_star or 12.0, settle_steps, form, cf)))
    done = run_all([(name, case, out / "runs" / name) for name, _, _, _, _, case in plan], threads, quiet, scheduler)
    for name, p, form, cf, n, _ in plan:
        res = done[name]
        mm = measure(res)
        mm["pair"] = p
        mm["form"] = form
        mm["c_factor"] = cf
        rows.append(mm)
        if cf is None:
            runs[(form, f"s = {mm['s']:.3f}", f"{n}x{n // 10}")] = res
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for p in pairs:
        for form in forms:
            for cf in c_factors:
                rr = [r for r in rows if r["pair"] == p and r["form"] == form and r["c_factor"] == cf]
                ax.plot([r["nx"] // 10 for r in rr], [r[key_f] for r in rr], _style(form, cf),
                        label=f"s = {rr[0]['s']:.3f}" + _form_label(form, cf))
    if partial:
        dh = rows[0]["d_over_h"]
        ax.axhline(shin_froude_d(dh), color="k", ls="--", label=f"Shin et al. 2004, D/H = {dh:.3g}")
    else:
        ax.axhline(FR_H_HAERTEL_FREE_SLIP, color="k", ls="--", label="Haertel et al. 2000 (free slip)")
    ax.set_xlabel("particles per depth H")
    ax.set_ylabel(key_f)
    _save(fig, ax, out / "fig_convergence.png")
    accuracy_cost_chart(rows, out / "fig_accuracy_cost.png")
    deficit_chart(rows, out / "fig_speed_deficit.png")
    from .plots import plot_snapshot_grid
    grids = []
    for form in forms:   # fig. 10: the runs at t* = 5.7, one figure per form
        name = f"fig_snapshots_tstar5.7{'' if form == 'paper' else '_' + form}.png"
        plot_snapshot_grid({k[1:]: v for k, v in runs.items() if k[0] == form}, 5.7, out / name)
        grids.append(name)
    title = f"partial depth, D/H = {rows[0]['d_over_h']:.3g}" if partial else "full depth"
    lines = [f"# Convergence ({title})", "",
             "| s | formulation | c_factor | resolution | F_H | F_D | front t* = 2.55 / 4.95 (m) | U (m/s) | c (m/s) "
             "| steps | wall s | run |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    cf_text = lambda cf: "10 (default)" if cf is None else f"{cf:g}"   # noqa: E731
    lines += [f"| {r['s']:.3f} | {r['form']} | {cf_text(r['c_factor'])} | {r['nx']}x{r['nx'] // 10} | "
              f"{r['F_H']:.3f} | {r['F_D']:.3f} | {r['front_2.55']:.3f} / {r['front_4.95']:.3f} | {r['U']:.4f} | "
              f"{r['c_heavy']:.1f} | {r['steps']} | {r['wall_seconds']:.0f} | {r['status']} |" for r in rows]
    lines += ["", *_extrapolation_lines(rows, key_f)]
    lines += ["", "![convergence](fig_convergence.png)", "![accuracy against cost](fig_accuracy_cost.png)",
              "![front-speed deficit against dp/D](fig_speed_deficit.png)"]
    lines += [f"![snapshots at t* = 5.7 ({f})]({g})" for f, g in zip(forms, grids)]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return out / "report.md"


def _extrapolation_lines(rows, key_f):
    """Where each curve converges (analysis.resolution_extrapolation), from its completed runs."""
    from .analysis import resolution_extrapolation
    lines = []
    for k in sorted({(r["pair"], r["form"], r["c_factor"]) for r in rows}, key=str):
        rr = [r for r in rows if (r["pair"], r["form"], r["c_factor"]) == k and r["status"] == "done"]
        n = [r["nx"] // 10 for r in rr]
        if len(set(n)) < 3:
            continue
        f = [r[key_f] for r in rr]
        one = resolution_extrapolation(n, f, order=1)
        text = (f"- s = {rr[0]['s']:.3f}{_form_label(k[1], k[2])}: {key_f} = F_inf - C n^-p through the "
                f"{len(n)} completed runs (n = {', '.join(map(str, n))} particles per H): first order, F_inf = "
                f"{one['F_inf']:.3f} +- {one['F_inf_err']:.3f} (rms residual {one['rms']:.3f})")
        if len(set(n)) >= 4:
            free = resolution_extrapolation(n, f)
            text += (f"; order fitted: p runs to the end of its range ({free['p']:.2f}), so these runs do not "
                     f"determine it" if free["p_at_edge"] else
                     f"; order fitted, p = {free['p']:.2f}, F_inf = {free['F_inf']:.3f} (rms {free['rms']:.3f})")
        lines.append(text)
    if lines:
        lines = ["Where it converges (least squares of F(n) = F_inf - C n^-p; a fit, not a measurement: "
                 "it assumes the runs are in the asymptotic range):", ""] + lines
    return lines


def interface_heights(snap, heavy_phase, dp, x0, x1):
    """The interface height (m) in x bins of 2 dp between x0 and x1: the heavy
    fluid's volume (m/rho) per unit length of the bin, so that a stray particle
    moves it by its own volume only (a heavy particle climbing a wall, a light one
    caught at the bed) instead of setting it."""
    edges = np.arange(x0, x1 + 1e-12, 2.0 * dp)
    heavy = snap.phase == heavy_phase
    vol = snap.mass / snap.rho
    idx = np.digitize(snap.x[heavy], edges) - 1
    ok = (idx >= 0) & (idx < len(edges) - 1)
    return np.bincount(idx[ok], weights=vol[heavy][ok], minlength=len(edges) - 1) / np.diff(edges)


def interface_displacement(res, dp):
    """Per snapshot after settling: the RMS over the x bins of interface_heights
    (4 dp clear of the side walls) of the height's change since the first such
    snapshot; and the fraction of particles more than 2 dp on the wrong side of
    that first interface (heavy above, light below)."""
    m = res.meta
    x0, x1 = 4.0 * dp, m["tank_length"] - 4.0 * dp
    times, disp, wrong = [], [], []
    ref = None
    for k in range(len(res.snapshot_paths)):
        s = res.snapshot(k)
        if s.stage != 1:
            continue
        h = interface_heights(s, m["heavy_phase"], dp, x0, x1)
        if ref is None:
            ref, level = h, float(np.mean(h))
        heavy = s.phase == m["heavy_phase"]
        inside = (s.x > x0) & (s.x < x1)
        bad = inside & ((heavy & (s.y > level + 2 * dp)) | (~heavy & (s.y < level - 2 * dp)))
        times.append(s.t)
        disp.append(float(np.sqrt(np.mean((h - ref) ** 2))))
        wrong.append(float(bad.sum() / max(inside.sum(), 1)))
    return np.array(times), np.array(disp), np.array(wrong)


def _in_dp(v: float) -> str:
    """A displacement in dp for the report: two decimals, or two significant digits below 0.01
    (a tank at rest moves by 1e-4 dp, which two decimals would print as 0)."""
    return f"{v:.2f}" if v >= 0.01 else f"{v:.1e}"


def stability(out="stability", nx=(60,), pairs=tuple(DENSITY_PAIRS), t_end=12.2, threads=None, settle_steps=None,
              scheduler="local",
              quiet=False, forms=("paper",)):
    """The static stratified tank (paper fig. 11) for each density ratio and resolution:
    interface displacement against time (interface_displacement); onset = first
    time the RMS displacement of the interface height exceeds one particle
    spacing (the stated criterion)."""
    out = Path(out)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    lines = ["# Static stratified tank", "",
             "Interface height: in x bins of 2 dp (4 dp clear of the side walls) the heavy fluid's volume per unit "
             "length; displacement: its RMS change over the bins since the first snapshot after settling; onset: "
             "the first time that exceeds dp (the stated criterion) and 3 dp.  Wrong side: the fraction of "
             "particles more than 2 dp beyond the first interface (heavy above, light below).", "",
             "| s | formulation | resolution | onset (s), 1 dp | 3 dp | final RMS displacement (dp) | largest (dp) "
             "| wrong side, final | run |",
             "|---|---|---|---|---|---|---|---|---|"]
    for form in forms:
        if form not in FORMULATIONS:
            raise SPHError(f"--forms: {form}: allowed {', '.join(FORMULATIONS)}")
    for p in pairs:
        if p not in DENSITY_PAIRS:
            raise SPHError(f"--pairs: {p}: allowed {', '.join(DENSITY_PAIRS)}")
    grid = {}
    plan = []
    for p, form, n in [(p, f, n) for p in pairs for f in forms for n in nx]:
        rho_h, rho_l = DENSITY_PAIRS[p]
        case = Case.static_stratified(s=rho_l / rho_h, nx=n, rho_heavy=rho_h, t_end=t_end)
        case["run"]["snapshot_dt"] = max(t_end / 60.0, 1e-3)
        if settle_steps is not None:
            case["numerics"]["settle_steps"] = settle_steps
        case["numerics"].update(FORMULATIONS[form])
        plan.append((f"{p}_{n}" + ("" if form == "paper" else f"_{form}"), p, form, n, case))
    done = run_all([(name, case, out / "runs" / name) for name, _, _, _, case in plan], threads, quiet, scheduler)
    for name, p, form, n, _ in plan:
        rho_h, rho_l = DENSITY_PAIRS[p]
        res = done[name]
        dp = res.meta["dp"]
        t, d, wrong = interface_displacement(res, dp)
        onset = []
        for level in (1.0, 3.0):
            above = np.nonzero(d > level * dp)[0]
            onset.append(f"{t[above[0]]:.2f}" if len(above) else f"none to {t[-1]:.1f}")
        ax.plot(t, d / dp, _style(form), label=f"s = {rho_l / rho_h:.3f}, {n}x{n // 2}" + _form_label(form))
        grid[(f"s = {rho_l / rho_h:.3f}", f"{n}x{n // 2}" + _form_label(form))] = res
        lines.append(f"| {rho_l / rho_h:.3f} | {form} | {n}x{n // 2} | {onset[0]} | {onset[1]} | {_in_dp(d[-1] / dp)} | "
                     f"{_in_dp(d.max() / dp)} | {100 * wrong[-1]:.1f} % | {_status(res)} |")
    ax.axhline(1.0, color="k", ls=":", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("interface RMS displacement / dp")
    _save(fig, ax, out / "fig_stability.png")
    from .plots import plot_snapshot_grid
    # the paper's fig. 11: each tank at its last snapshot (t_star past every run's end)
    plot_snapshot_grid(grid, 1e9, out / "fig_stability_snapshots.png", panel_height=2.4)
    lines += ["", "![stability](fig_stability.png)", "![the tanks at the end](fig_stability_snapshots.png)"]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return out / "report.md"
