"""Command line: python -m pysph_wrap {run, summary, demo, plot}."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import SPHError
from .study import FORMULATIONS



def _c_factor(text):
    """--c-factors value: a positive number, or 'default' (None: the case default)."""
    if text == "default":
        return None
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: a number or 'default'") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be > 0")
    return v

def _fmt(x, spec=".4g"):
    return "n/a" if x is None else format(x, spec)


#: the relative difference between the two front speeds (particle, contour) above which
#: summary --contour says they disagree (the default's validation runs at 300x30: within 1.4 %)
CONTOUR_DISAGREE = 0.05


def print_summary(s: dict) -> None:
    status = s["status"]
    reason = f" ({s['stop_reason']})" if s.get("stop_reason") else ""
    print(f"{s['title']}: {status}{reason}" + (f", a {s['scene_kind'].replace('_', ' ')}" if s.get("scene_kind") else ""))
    if status in ("failed", "interrupted"):
        for line in (s.get("message") or "(no message recorded)").splitlines():
            print(f"  {status:<18} {line}")
        if s.get("last_good"):
            print("  last good state    last_good.bin (the state before the failed step; plot shows it)")
        if s.get("checkpoint"):
            print("  checkpoint         checkpoint.bin: continue with --resume")
    print(f"  particles          {s['particles']} ({s['n_fluid']} fluid)")
    if s.get("formulation"):
        print(f"  formulation        {s['formulation']} (walls {s['wall_model']}, forms {s['sph_form']}; "
              f"docs/formulation.md)")
    print(f"  steps              {s['steps']} after {s['settle_steps']} settling steps, t = {_fmt(s['t_final'])} s")
    print(f"  wall time          {_fmt(s['wall_seconds'], '.1f')} s on {s['threads']} thread(s): "
          f"{_fmt(s['particle_steps_per_second'], '.3g')} particle-steps/s")
    if status not in ("failed", "interrupted"):
        print(f"  sound speed        {_fmt(s['sound_speed'])} m/s (heavy phase), last dt {_fmt(s['dt_last'])} s")
    if s.get("scene_kind") in ("lock_exchange", "stratified_tank"):
        print(f"  density ratio s    {_fmt(s['density_ratio'])}, g' = g(1 - s) = {_fmt(s['g_prime'])} m/s^2")
    if s.get("front_speed") is not None:
        w = s["fit_window_s"]
        print(f"  heavy front speed  {s['front_speed']:.4f} +- {s['front_speed_err']:.4f} m/s "
              f"(fit over t = {w[0]:.2f}-{w[1]:.2f} s)")
        if s.get("fit_note"):
            print(f"  caution            {s['fit_note']}")
        print(f"  Froude F_H         {s['froude_H']:.3f}   (reference {s['froude_H_reference']:.3f}: "
              f"{s['froude_H_reference_source']})")
        print(f"  Froude F_D         {s['froude_D']:.3f}   (D/H = {s['d_over_h']:.3g}, D = {s['lock_depth']:.4g} m)")
        if s.get("froude_H_contour") is not None:
            d = s["contour_relative_difference"]
            print(f"  on the contour     F_H {s['froude_H_contour']:.3f} (mid-density contour at the bed, "
                  f"{s['contour_snapshots']} snapshots in the window): {100 * d:+.1f} % against the particle front"
                  + ("; the two measures DISAGREE by more than 5 %" if abs(d) > CONTOUR_DISAGREE else ""))
        if s.get("paper_front_speed"):
            print(f"  the paper's SPH    {s['paper_front_speed']:.3f} m/s at 300x30 (F_H "
                  f"{s['paper_front_speed'] / (s['front_speed'] / s['froude_H']):.3f})")
    if s.get("surge_T_final") is not None:
        print(f"  surge front        Z = x/a = {s['surge_Z_final']:.3f} at T = t sqrt(2g/a) = {s['surge_T_final']:.2f} "
              f"(a = {s['column_width']:.4g} m)")
        if s.get("surge_Z_at_T3") is not None:
            print(f"  at T = 3           Z = {s['surge_Z_at_T3']:.3f} (Martin & Moyce 1952: {s['surge_Z_at_T3_reference']:.3f}); "
                  f"dZ/dT over T = 2-4 {s['surge_slope']:.3f} ({s['surge_slope_reference']:.3f})")
        elif s.get("surge_note"):
            print(f"  against M&M        not compared: {s['surge_note']}")
    if s.get("peak_speed") is not None:
        print(f"  at rest            peak speed {s['peak_speed']:.3g} m/s = {_fmt(s['peak_speed_over_sqrt_gH'], '.3g')} "
              f"sqrt(gH) (largest in any snapshot)")
        print(f"  hydrostatic        |p - p_h|/max p_h: particle median {s['hydrostatic_median']:.3g}, "
              f"4 dp cells {s['hydrostatic_cells']:.3g} (last snapshot)")
        if s.get("interface_rms_max_dp") is not None:
            print(f"  interface          RMS displacement up to {s['interface_rms_max_dp']:.2f} dp, "
                  f"{100 * s['interface_wrong_side_final']:.1f} % on the wrong side at the end")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pysph_wrap", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a namelist case")
    r.add_argument("case")
    r.add_argument("--out", default=None, help="output directory (default out_<case>)")
    r.add_argument("--threads", type=int, default=None)
    r.add_argument("--method", choices=["exe", "extension"], default="exe")
    r.add_argument("--quiet", action="store_true")
    r.add_argument("--overwrite", action="store_true", help="replace another run in the output directory")
    r.add_argument("--resume", action="store_true", help="continue from the output directory's checkpoint")
    r.add_argument("--extend", action="store_true",
                   help="continue the finished run in the output directory to this case's later t_end")
    s = sub.add_parser("summary", help="summarise a run directory")
    s.add_argument("dir")
    s.add_argument("--json", action="store_true", help="one JSON object (stable keys)")
    s.add_argument("--contour", action="store_true",
                   help="also the front speed on the mid-density contour at the bed (from the snapshots) "
                        "and how far it is from the particle front's")
    c = sub.add_parser("check", help="validate a namelist case without running it")
    c.add_argument("case")
    p = sub.add_parser("plot", help="write snapshot.png and fronts.png into a run directory")
    p.add_argument("dir")
    p.add_argument("--t", type=float, default=None, help="snapshot time (s); writes snapshot_t<T>.png")
    p.add_argument("--field", default="phase", choices=["phase", "rho", "p", "speed"],
                   help="colour the particles by phase (default), density, pressure or speed")
    sched_help = ("'local' (default: a local Dask cluster sized to the machine, workers x threads per run <= "
                  "cores), a Dask scheduler's address, or 'serial' (one run after the other, in this process)")
    v = sub.add_parser("validate", help="the paper's validation set and report (slow: about an hour at 300x30)")
    v.add_argument("--out", default="validation")
    v.add_argument("--scheduler", default="local", help=sched_help)
    v.add_argument("--nx", type=int, default=300)
    v.add_argument("--only", nargs="*", default=None, help="run names (see the report)")
    v.add_argument("--threads", type=int, default=None)
    v.add_argument("--settle-steps", type=int, default=None)
    v.add_argument("--t-end-star", type=float, default=None)
    v.add_argument("--formulation", "--sph-form", dest="formulation", choices=tuple(FORMULATIONS), default=None,
                   help="the formulation of every run (study.FORMULATIONS; default 'paper', the paper's preset)")
    cv = sub.add_parser("convergence", help="F_H against resolution for Table 1 x Table 2")
    cv.add_argument("--out", default="convergence")
    cv.add_argument("--scheduler", default="local", help=sched_help)
    cv.add_argument("--nx", type=int, nargs="+", default=[200, 300, 400, 500, 600])
    cv.add_argument("--pairs", nargs="+", default=["s0976", "s095", "s091"])
    cv.add_argument("--threads", type=int, default=None)
    cv.add_argument("--settle-steps", type=int, default=None)
    cv.add_argument("--t-end-star", type=float, default=None)
    cv.add_argument("--forms", nargs="+", choices=tuple(FORMULATIONS), default=["paper"],
                    help="formulations to compare, one curve each (study.FORMULATIONS)")
    cv.add_argument("--c-factors", nargs="+", type=_c_factor, default=None, metavar="C",
                    help="&numerics c_factor values (sound speed c_factor sqrt(2 g H)), one curve each on the "
                         "accuracy-against-cost chart; 'default' is the case default (10)")
    cv.add_argument("--d-over-h", type=float, default=1.0,
                    help="lock depth D/H (< 1: the partial-depth lock, F_D against Shin et al.)")
    st = sub.add_parser("stability", help="the static stratified tank for each density ratio")
    st.add_argument("--out", default="stability")
    st.add_argument("--scheduler", default="local", help=sched_help)
    st.add_argument("--nx", type=int, nargs="+", default=[60])
    st.add_argument("--pairs", nargs="+", default=["s0976", "s095", "s091"])
    st.add_argument("--t-end", type=float, default=12.2)
    st.add_argument("--threads", type=int, default=None)
    st.add_argument("--settle-steps", type=int, default=None)
    st.add_argument("--forms", nargs="+", choices=tuple(FORMULATIONS), default=["paper"], help="formulations to compare (study.FORMULATIONS)")
    sw = sub.add_parser("sweep", help="run the product of --set values of a case (one Dask task per run)")
    sw.add_argument("case")
    sw.add_argument("--set", dest="sets", action="append", required=True, metavar="GROUP.KEY=V1,V2,...")
    sw.add_argument("--out", default="sweep")
    sw.add_argument("--scheduler", default="local",
                    help="'local' (a local Dask cluster sized to the machine), a scheduler address, or 'serial'")
    sw.add_argument("--threads", type=int, default=None, help="OpenMP threads per run")
    sw.add_argument("--x", default=None, help="the key on the chart's x axis (default: the first --set)")
    sw.add_argument("--y", default="froude_H", help="the summary value on the chart's y axis")
    x = sub.add_parser("export", help="write run.h5 and run.xdmf (ParaView) for a run directory")
    x.add_argument("dir")
    k = sub.add_parser("keys", help="every namelist key: type, default, range, unit, help")
    k.add_argument("--markdown", action="store_true", help="print docs/namelist.md")
    k.add_argument("--write", metavar="FILE", help="write the markdown into FILE")
    d = sub.add_parser("demo", help="the main job: the paper's lock exchange (s = 0.91), coarse")
    d.add_argument("--nx", type=int, default=200)
    d.add_argument("--out", default="out_demo")
    d.add_argument("--threads", type=int, default=None)
    a = ap.parse_args(argv)
    try:
        return _dispatch(a)
    except SPHError as exc:
        for line in str(exc).splitlines():
            print(f"error: {line}", file=sys.stderr)
        return int(exc.status or 1)


def _dispatch(a) -> int:
    from .analysis import summary, front_speed
    from .io import load
    from .runner import run
    from .plots import plot_fronts, plot_snapshot
    if a.cmd == "run":
        out = a.out or f"out_{Path(a.case).stem}"
        res = run(a.case, out, method=a.method, threads=a.threads, quiet=a.quiet, overwrite=a.overwrite,
                  resume=a.resume, extend=a.extend)
        print_summary(summary(res))
    elif a.cmd == "check":
        from .runner import check
        for w in check(a.case):
            print(w, file=sys.stderr)
        print(f"{a.case}: ok")
    elif a.cmd == "summary":
        s = summary(load(a.dir), contour=a.contour)
        if a.json:
            print(json.dumps(s, indent=2))
        else:
            print_summary(s)
    elif a.cmd == "plot":
        res = load(a.dir)
        print(plot_snapshot(res, t=a.t, field=a.field))
        kind = res.meta.get("scene_kind")
        if kind in ("lock_exchange", "dam_break") and res.series and len(res.series["t"]) >= 3:
            print(plot_fronts(res, fit=front_speed(res) if kind == "lock_exchange" else None))
    elif a.cmd == "validate":
        from .study import validate
        print(validate(a.out, nx=a.nx, threads=a.threads, only=a.only, settle_steps=a.settle_steps, scheduler=a.scheduler,
                       t_end_star=a.t_end_star, formulation=a.formulation))
    elif a.cmd == "convergence":
        from .study import convergence
        print(convergence(a.out, nx=a.nx, pairs=a.pairs, threads=a.threads, settle_steps=a.settle_steps,
                          scheduler=a.scheduler,
                          t_end_star=a.t_end_star, forms=a.forms, c_factors=tuple(a.c_factors or [None]),
                          d_over_h=a.d_over_h))
    elif a.cmd == "stability":
        from .study import stability
        print(stability(a.out, nx=a.nx, pairs=a.pairs, t_end=a.t_end, threads=a.threads, scheduler=a.scheduler,
                        settle_steps=a.settle_steps, forms=a.forms))
    elif a.cmd == "sweep":
        from .sweep import sweep
        md = sweep(a.case, a.sets, a.out, scheduler=a.scheduler, threads=a.threads, x=a.x, y=a.y)
        print(md.read_text(), end="")
        print(f"table: {md.with_suffix('.csv')}, {md}; chart: {md.with_suffix('.png')}")
    elif a.cmd == "export":
        res = load(a.dir)
        h5 = res.to_hdf5()
        print(h5)
        print(h5.with_suffix(".xdmf"))
    elif a.cmd == "keys":
        from .keys import key_table, namelist_markdown
        if a.write:
            Path(a.write).write_text(namelist_markdown() + "\n")
            print(a.write)
        elif a.markdown:
            print(namelist_markdown())
        else:
            for key in key_table():
                rng = f" {key.allowed}" if key.allowed else ""
                print(f"&{key.group} {key.key} ({key.type}, default {key.default}{rng} {key.unit}): {key.help}")
    elif a.cmd == "demo":
        from .case import Case
        case = Case.lock_exchange(s=0.91, nx=a.nx, t_end=8.0, stop_at_wall=True)
        case["numerics"]["settle_steps"] = 2000
        print(f"demo: {case['scene']['title']}: runs until a front reaches an end wall")
        res = run(case, a.out, threads=a.threads, overwrite=True)
        s = summary(res)
        print_summary(s)
        # the paper's fig. 3 view: t* = 5.7 (or the run's end if it stopped sooner)
        t57 = min(5.7 * res.meta["time_scale"], res.snapshot_times()[-1])
        print(f"  figures            {plot_snapshot(res, t=t57, path=res.path / 'snapshot.png')}  "
              f"{plot_fronts(res, fit=front_speed(res))}")
    return 0
