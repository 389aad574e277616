"""Benchmark harness: the solver itself on the lock exchange, 1 and 2 threads.

    python bench/bench.py                       # paper resolutions + 1e5 + 1e6 particles
    python bench/bench.py --quick               # 200x20 and 300x30 only, 2 repeats
    python bench/bench.py --ab OLD/sph2d NEW/sph2d --nx 300,500 --threads 1,2
                                                # two builds side by side, alternating
    python bench/bench.py --ab OLD/sph2d NEW/sph2d --together
                                                # the same, run at the same time on one core each
    python bench/bench.py --ab "$(which sph2d)" extension --nx 300 --threads 1,2
                                                # the executable against the f2py extension (in-process,
                                                # as run(method="extension") and the Dask studies run)
    python bench/bench.py --solution            # time to solution of the user's job (300x30, 4 s)
    python bench/bench.py --solution --repeats 3  # ... three alternating pairs, their median ratios
    python bench/bench.py --pysph auto          # the table, then PySPH side by side (built on first use)

For each resolution (nx x nx/10 fluid particles in the paper's 2 m x 0.2 m
lock exchange, no settling, a fixed number of steps) and thread count it runs
the installed sph2d several times and reports, from the solver's own
meta.json (solver time only, no Python start-up or set-up): particles (fluid +
boundary), steps, wall seconds, ms per step, particle-steps per second (median,
min, max over the repeats), peak RSS and bytes per particle (from wait4), and
the per-phase profile.  Writes bench/results/bench.{csv,json} and
bench/results/rate.png, and prints the cost of one simulated second of the
paper's run d (500x50; the paper: about 31 min on one 2 GHz CPU).
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

from pysph_wrap import Case, find_executable
from pysph_wrap.sweep import parse_value

HERE = Path(__file__).resolve().parent
DAM_BREAK_NX = 118      # PySPH's dam break geometry at dx = 1/118 m: about 28,000 fluid particles
#: in place of an executable's path: the installed f2py extension, run in a Python process of its own
EXTENSION = "extension"
EXTENSION_RUN = ("import sys; from pysph_wrap import run; "
                 "run(sys.argv[1], sys.argv[2], method='extension', threads=int(sys.argv[3]), quiet=True, "
                 "overwrite=True, to_hdf5=False)")


def dam_break_case(dx):
    """PySPH's 2D dam break geometry (pysph.examples.dam_break_2d: a 1 m wide, 2 m high water
    column against the left wall of a 4 m x 4 m tank) at particle spacing dx, in our
    cases/dam_break.nml scene (a gate lifted at t = 0, the default formulation's walls)."""
    case = Case.read(HERE.parent / "cases" / "dam_break.nml")
    case["scene"].update({"tank_length": 4.0, "tank_height": 4.0, "dp": dx, "block_x1": 1.0, "block_y1": 2.0,
                          "gate_x": 1.0, "title": f"bench: PySPH's dam break geometry, dx = {dx}"})
    case["run"]["stop_at_wall"] = False
    return case


def start_run(exe, nx, threads, steps, workdir, scene="lock_exchange", cpu=None, tag="", h_factor=None):
    """Start one timed run of ``steps`` steps without settling: the lock exchange at nx x nx/10,
    or (scene 'dam_break') PySPH's dam break geometry at dx = 1/nx m; pinned to core ``cpu`` if given;
    at the smoothing length h_factor dp if given (else the default's)."""
    if scene == "dam_break":
        case = dam_break_case(1.0 / nx)
    else:
        case = Case.lock_exchange(s=0.91, nx=nx, t_end=1e3, stop_at_wall=False)
    case["numerics"]["settle_steps"] = 0
    if h_factor is not None:
        case["numerics"]["h_factor"] = h_factor
    case["run"].update({"t_end": 1e3, "snapshot_dt": 1e6, "max_steps": steps, "series_every": max(steps, 1)})
    path = case.write(Path(workdir) / f"bench_{scene}_{nx}{tag}.nml")
    out = Path(workdir) / f"out_{scene}_{nx}_{threads}{tag}"
    pin = (lambda: os.sched_setaffinity(0, {cpu})) if cpu is not None else None
    command = ([sys.executable, "-c", EXTENSION_RUN, str(path), str(out), str(threads)] if exe == EXTENSION
               else [exe, str(path), str(out), "--threads", str(threads), "--quiet", "--overwrite"])
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=pin)
    return proc, out


def finish_run(proc, out):
    """Wait for a run of start_run; its rate, memory and profile from meta.json and wait4."""
    _, status, usage = os.wait4(proc.pid, 0)
    if status != 0:
        raise RuntimeError(f"sph2d failed: {proc.stderr.read().decode()}")
    meta = json.loads((out / "meta.json").read_text())
    particles = meta["n_fluid"] + meta["n_boundary"]
    wall = meta["wall_seconds_run"]
    return {"formulation": meta.get("formulation", "paper"), "h_factor": round(meta["h0"] / meta["dp"], 6),
            "particles": particles, "n_fluid": meta["n_fluid"], "steps": meta["steps"], "wall_s": wall,
            "ms_per_step": 1e3 * wall / meta["steps"], "rate": particles * meta["steps"] / wall,
            "rss_kib": usage.ru_maxrss, "bytes_per_particle": usage.ru_maxrss * 1024 / particles,
            "dt": meta["dt_last"], "profile": meta["profile_seconds"]}


def run_once(exe, nx, threads, steps, workdir, scene="lock_exchange", h_factor=None):
    """One timed run (start_run, then finish_run)."""
    return finish_run(*start_run(exe, nx, threads, steps, workdir, scene=scene, h_factor=h_factor))


def machine() -> str:
    """The CPU model and the cores this process may use: times from two kinds of machine are
    not comparable, so every row says where (and, with it, when) it was measured."""
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {len(os.sched_getaffinity(0))} cores"


def time_to_solution(exe, threads, workdir, nx=300, t_end=4.0, formulation="sph2d", numerics=None):
    """The user's real job: the paper's lock exchange (s = 0.91) at nx x nx/10 with the
    default settling and output (snapshots every 0.25 s), run for t_end seconds after
    settling, in the formulation given ('sph2d': the default; 'paper': its preset), with
    the &numerics keys of numerics on top (a candidate default); the solver's own wall
    times (meta.json)."""
    case = Case.lock_exchange(s=0.91, nx=nx, t_end=t_end, stop_at_wall=False, formulation=formulation)
    case["numerics"].update(numerics or {})
    tag = formulation + ("_candidate" if numerics else "")
    path = case.write(Path(workdir) / f"solution_{nx}_{tag}.nml")
    out = Path(workdir) / f"solution_{nx}_{threads}_{tag}"
    subprocess.run([exe, str(path), str(out), "--threads", str(threads), "--quiet", "--overwrite"], check=True,
                   stdout=subprocess.DEVNULL)
    m = json.loads((out / "meta.json").read_text())
    return {"nx": nx, "threads": threads, "formulation": formulation, "t_end_s": t_end, "particles": m["n_fluid"] + m["n_boundary"],
            "settle_steps": m["settle_steps"], "steps": m["steps"], "dt_last_s": m["dt_last"],
            "sound_speed_m_s": m["sound_speed"], "wall_settle_s": m["wall_seconds_settle"],
            "wall_run_s": m["wall_seconds_run"], "wall_output_s": m["wall_seconds_output"],
            "h_factor": round(m["h0"] / m["dp"], 6), "machine": machine(), "measured": date.today().isoformat(),
            **({"numerics": numerics} if numerics else {})}


def solution_ratios(rows, threads):
    """The default's (or candidate's) wall time over the preset's in each pair of --solution's
    rows at that thread count: (the runs after settling, settling + run), one value per pair."""
    pairs = {}
    for r in rows:
        if r["threads"] == threads:
            pairs.setdefault(r.get("repeat", 0), {})[r["formulation"]] = r
    run = [p["sph2d"]["wall_run_s"] / p["paper"]["wall_run_s"] for _, p in sorted(pairs.items())]
    total = [(p["sph2d"]["wall_run_s"] + p["sph2d"]["wall_settle_s"]) / (p["paper"]["wall_run_s"] + p["paper"]["wall_settle_s"])
             for _, p in sorted(pairs.items())]
    return run, total


def pysph_version(python):
    """The PySPH, numpy and Cython versions of that Python, as its user installed them."""
    code = ("import importlib.metadata as m; print(' '.join(f'{p} {m.version(p)}' for p in "
            "('pysph', 'numpy', 'cython', 'compyle')))")
    return subprocess.run([python, "-c", code], capture_output=True, text=True).stdout.strip()


def pysph_once(python, dx, threads, steps, dt, workdir, nnps):
    """PySPH's own 2D dam break (WCSPH; h and m from dx: bench/pysph_dam_break.py) to t = steps dt
    (dt only sets the end time: the example keeps its own time step); its 'Run took' time and
    the steps it took."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [python, str(HERE / "pysph_dam_break.py"), "--dx", str(dx), "--timestep", str(dt),
           "--tf", str(dt * steps), "--disable-output", "-d", str(Path(workdir) / "pysph_out")]
    if nnps:
        cmd += ["--nnps", nnps]
    if threads > 1:
        cmd.append("--openmp")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    text = out.stdout + out.stderr
    if out.returncode != 0 or "Run took" not in text:
        raise RuntimeError(f"PySPH failed (exit {out.returncode}): {text[-500:]}")
    total = int(text.split("Total:")[1].split()[0])
    secs = float(text.split("Run took:")[1].split()[0])
    # the steps PySPH took: the example sets its own dt (from h and c0) and --timestep does not
    # change it, so the count is read from its profile (one Integrator.stage2 call per step)
    # rather than taken as tf/dt
    done = None
    for line in (Path(workdir) / "pysph_out" / "profile_info.csv").read_text().splitlines():
        cells = line.split(",")
        if len(cells) >= 4 and cells[2] == "Integrator.stage2":
            done = int(cells[3])
    if not done:
        raise RuntimeError("PySPH's profile_info.csv has no Integrator.stage2 count")
    return {"particles": total, "steps": done, "wall_s": secs, "rate": total * done / secs}


def compare_pysph(exe, python, threads, repeats, steps, workdir, nnps=None, nx=DAM_BREAK_NX):
    """Alternate PySPH's dam break and ours in the same geometry at the same spacing
    (dx = 1/nx m; 1/118: about 28,000 fluid particles), in this one invocation."""
    dx = 1.0 / nx
    probe = pysph_once(python, dx, 1, 2, 4e-5, workdir, nnps)
    print(f"\nPySPH dam_break_2d (dx = {dx:.5f}, nnps = {nnps or 'its default, the linked list'}): "
          f"{probe['particles']} particles; sph2d's dam break in the same geometry", file=sys.stderr)
    rows = []
    for th in threads:
        ours, theirs = [], []
        for r in range(repeats):                      # alternate the two codes
            theirs.append(pysph_once(python, dx, th, steps, 4e-5, workdir, nnps))   # its own dt: ~4e-5 s
            ours.append(run_once(exe, nx, th, steps, workdir, scene="dam_break"))
        o = statistics.median(x["rate"] for x in ours)
        t = statistics.median(x["rate"] for x in theirs)
        rows.append({"threads": th, "scene": "dam_break", "dx": dx, "formulation": ours[0]["formulation"],
                     "pysph_version": pysph_version(python),
                     "sph2d_particles": ours[0]["particles"], "pysph_particles": theirs[0]["particles"],
                     "sph2d_rate": o, "pysph_rate": t, "ratio": o / t,
                     "sph2d_neighbours": 28, "pysph_neighbours": 21})
    print(f"\n{'threads':>7} {'sph2d particle-steps/s':>23} {'PySPH particle-steps/s':>23} {'ratio':>6}")
    for r in rows:
        print(f"{r['threads']:>7} {r['sph2d_rate']:>23.3e} {r['pysph_rate']:>23.3e} {r['ratio']:>6.2f}")
    print("neighbours per particle (nominal, interior of a regular lattice): sph2d 28 (Wendland C2, h = 1.5 dp, "
          "support 3 dp); PySPH dam_break_2d 21 (support 2.6 dx, hdx = 1.3)")
    return rows


def steps_for(nx, steps):
    """Steps per run: as given, or about 2e7 particle-steps (100 to 400 steps).  Why at least
    100: a run's one-time start (the first sort and list build, the first touch of its arrays)
    is 0.6-0.8 s at 1e6 particles (0.006 s at 1e4; measured from 20- and 80-step runs), which
    over 20 steps read as a per-step rate 10-15 % below the marginal one."""
    return steps or max(100, min(400, int(2e7 / (nx * (nx // 10)))))


def compare_builds(exes, sizes, threads, repeats, steps, workdir, together=False):
    """Two sph2d builds (e.g. before and after a change) in one invocation,
    alternating A, B, A, B, ... so a change in machine load hits both alike.
    together: A and B at the same time instead, one thread each, each pinned to
    its own core (swapped every repeat), so both see the same moment of the
    machine; the ratio is the median of the per-repeat ratios.  On the 2-core
    development VM the rate of one build run alone drifts by 10-20 % from one
    run to the next; run together, a build against itself gave 0.94-1.03."""
    rows = []
    for nx in sizes:
        n_steps = steps_for(nx, steps)
        for th in ([1] if together else threads):
            rates = {0: [], 1: []}
            for r in range(repeats):
                if together:
                    cpus = (0, 1) if r % 2 == 0 else (1, 0)
                    runs = [start_run(exes[k], nx, 1, n_steps, workdir, cpu=cpus[k], tag=f"_{k}") for k in (0, 1)]
                    for k in (0, 1):
                        rates[k].append(finish_run(*runs[k])["rate"])
                else:
                    for k in (0, 1):
                        rates[k].append(run_once(exes[k], nx, th, n_steps, workdir)["rate"])
            a, b = statistics.median(rates[0]), statistics.median(rates[1])
            ratio = statistics.median([y / x for x, y in zip(rates[0], rates[1])]) if together else b / a
            rows.append({"nx": nx, "threads": th, "together": together, "rate_a": a, "rate_b": b,
                         "ratio_b_over_a": ratio, "best_ratio_b_over_a": max(rates[1]) / max(rates[0]),
                         "a_all": rates[0], "b_all": rates[1]})
    print(f"A = {exes[0]}\nB = {exes[1]}" + ("\n(A and B run together, one thread each, on cores 0 and 1)"
                                              if together else ""))
    print(f"{'resolution':>10} {'thr':>3} {'A particle-steps/s':>19} {'B particle-steps/s':>19} {'B/A':>6} "
          f"{'best B/best A':>14}")
    for r in rows:
        print(f"{r['nx']:>7}x{r['nx'] // 10:<3}{r['threads']:>3} {r['rate_a']:>19.3e} {r['rate_b']:>19.3e} "
              f"{r['ratio_b_over_a']:>6.2f} {r['best_ratio_b_over_a']:>14.2f}")
    print("(medians over the repeats; best: the fastest repeat of each, which a busy machine can only slow)")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", default="200,300,400,500,600,1000,3162",
                    help="resolutions: nx particles along the 2 m tank (fluid = nx^2/10)")
    ap.add_argument("--dam-break", default=str(DAM_BREAK_NX), metavar="NX",
                    help="free-surface dam break rows, PySPH's geometry at dx = 1/NX m ('' for none)")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeats", type=int, default=None,
                    help="runs of each (default 3); with --solution, pairs of the two formulations, alternating "
                         "(default 1)")
    ap.add_argument("--steps", type=int, default=0, help="steps per run (0: ~2e7 particle-steps, 100..400)")
    ap.add_argument("--quick", action="store_true", help="200x20 and 300x30, 2 repeats")
    ap.add_argument("--out", default=str(HERE / "results"))
    ap.add_argument("--pysph", default=None, metavar="PYTHON",
                    help="compare side by side with PySPH: 'auto' builds it into bench/.pysph-venv first "
                         "(bench/pysph_env.py; a few minutes, once), or give a Python with PySPH installed")
    ap.add_argument("--pysph-steps", type=int, default=200)
    ap.add_argument("--pysph-only", action="store_true", help="with --pysph: only the side-by-side comparison")
    ap.add_argument("--ab", nargs=2, metavar=("EXE_A", "EXE_B"), default=None,
                    help="compare two sph2d builds side by side (alternating) instead of the full table; "
                         f"'{EXTENSION}' for either: the installed f2py extension")
    ap.add_argument("--together", action="store_true",
                    help="with --ab: run A and B at the same time, one thread each, on their own cores")
    ap.add_argument("--solution", action="store_true",
                    help="only the time to solution of the 300x30 lock exchange, 4 s after settling")
    ap.add_argument("--candidate", default=None, metavar="KEY=VALUE,...",
                    help="with --solution: the default with these &numerics keys against the preset, "
                         "in the same run, written to solution_candidate.json (solution.json is left alone)")
    a = ap.parse_args(argv)
    if a.repeats is None:
        a.repeats = 1 if a.solution else 3
    if a.repeats < 1:
        ap.error("--repeats must be at least 1")
    if a.together and not a.ab:
        ap.error("--together compares two builds: give --ab EXE_A EXE_B")
    if a.together and not {0, 1} <= os.sched_getaffinity(0):
        ap.error("--together runs the two builds on cores 0 and 1: this process may not use both")
    if a.together and a.threads != "1":
        print("--together: one thread each (--threads is not used)", file=sys.stderr)
    if a.pysph == "auto":
        sys.path.insert(0, str(HERE))
        from pysph_env import pysph_python
        a.pysph = str(pysph_python())
    if a.candidate and not a.solution:
        ap.error("--candidate goes with --solution")
    if a.solution:
        numerics = None
        if a.candidate:
            numerics = {}
            for item in a.candidate.split(","):
                k, eq, v = item.partition("=")
                if not eq or not k.strip():
                    ap.error(f"--candidate: {item!r} is not KEY=VALUE")
                numerics[k.strip()] = parse_value(v)
        with tempfile.TemporaryDirectory() as td:
            # both formulations side by side, one thread count after the other; with --repeats,
            # the pair again, alternating (the VM's speed drifts by 10-30 % between runs, so one
            # pair's ratio is one sample of it: docs/performance.md)
            rows = [dict(time_to_solution(find_executable(), int(th), td, formulation=f,
                                          numerics=numerics if f == "sph2d" else None), repeat=k)
                    for th in a.threads.split(",") for k in range(a.repeats) for f in ("sph2d", "paper")]
        for r in rows:
            print(f"300x30 lock exchange, formulation {r['formulation']}"
                  f"{' with ' + a.candidate if r.get('numerics') else ''}, {r['particles']} particles, "
                  f"{r['threads']} thread(s): "
                  f"{r['t_end_s']:.0f} s simulated in {r['wall_run_s']:.1f} s of wall time after settling "
                  f"({r['steps']} steps, dt {r['dt_last_s']:.3g} s, c = {r['sound_speed_m_s'][0]:.1f} m/s (heavy); output "
                  f"{100 * r['wall_output_s'] / r['wall_run_s']:.1f} % of it); settling {r['settle_steps']} steps "
                  f"in {r['wall_settle_s']:.1f} s")
        who = "candidate" if numerics else "default"
        for th in a.threads.split(","):
            run, total = solution_ratios(rows, int(th))
            steps = {r["formulation"]: r["steps"] for r in rows if r["threads"] == int(th)}
            for k, (x, y) in enumerate(zip(run, total)):
                print(f"{th} thread(s), pair {k + 1}: time to the answer, {who} over the paper's preset: "
                      f"{x:.2f} (run), {y:.2f} (settling + run); steps {steps['sph2d']} / {steps['paper']}")
            if a.repeats > 1:
                print(f"{th} thread(s), median of {a.repeats} pairs: {statistics.median(run):.2f} (run), "
                      f"{statistics.median(total):.2f} (settling + run)")
        val = HERE.parent / "docs" / "validation" / "results.json"
        if val.exists():
            runs = json.loads(val.read_text())
            tot = sum(r.get("wall_seconds", 0.0) for r in runs.values())
            print(f"validation set ({len(runs)} runs of `python -m pysph_wrap validate`, as measured by that "
                  f"command in {val.relative_to(HERE.parent)}): {tot:.0f} s of wall time in all, "
                  f"{sum(r.get('particle_steps', 0) for r in runs.values()):.3g} particle-steps")
        Path(a.out).mkdir(parents=True, exist_ok=True)
        name = "solution_candidate.json" if a.candidate else "solution.json"
        (Path(a.out) / name).write_text(json.dumps(rows, indent=1) + "\n")
        return 0
    if a.pysph and a.pysph_only:
        with tempfile.TemporaryDirectory() as td:
            cmp_rows = compare_pysph(find_executable(), a.pysph, [int(v) for v in a.threads.split(",")], a.repeats,
                                     a.pysph_steps, td)
        Path(a.out).mkdir(parents=True, exist_ok=True)
        (Path(a.out) / "pysph_comparison.json").write_text(json.dumps(cmp_rows, indent=2))
        return 0
    if a.quick:
        a.nx, a.repeats, a.dam_break = "200,300", 2, ""
    exe = find_executable()
    sizes = [int(v) for v in a.nx.split(",")]
    dam_sizes = [int(v) for v in a.dam_break.split(",") if v]
    threads = [int(v) for v in a.threads.split(",")]
    if a.ab:
        with tempfile.TemporaryDirectory() as td:
            rows = compare_builds(a.ab, sizes, threads, a.repeats, a.steps, td, together=a.together)
        Path(a.out).mkdir(parents=True, exist_ok=True)
        (Path(a.out) / "ab.json").write_text(json.dumps({"exes": a.ab, "rows": rows}, indent=1) + "\n")
        return 0
    rows = []
    where, today = machine(), date.today().isoformat()
    plan = [("lock_exchange", nx) for nx in sizes] + [("dam_break", nx) for nx in dam_sizes]
    with tempfile.TemporaryDirectory() as td:
        for scene, nx in plan:
            steps = steps_for(nx, a.steps) if scene == "lock_exchange" else a.steps or 200
            label = f"{nx}x{nx // 10}" if scene == "lock_exchange" else f"dam break dx = 1/{nx} m"
            for th in threads:
                reps = []
                for r in range(a.repeats):     # alternate nothing else: one solver, repeats back to back
                    reps.append(run_once(exe, nx, th, steps, td, scene=scene))
                    print(f"  {label} threads={th} repeat {r + 1}: {reps[-1]['rate']:.3g} particle-steps/s",
                          file=sys.stderr)
                rates = [x["rate"] for x in reps]
                med = statistics.median(rates)
                best = reps[rates.index(min(rates, key=lambda v: abs(v - med)))]
                rows.append({"scene": scene, "nx": nx, "threads": th, "machine": where, "measured": today,
                             "formulation": best["formulation"],
                             "h_factor": best["h_factor"], "particles": best["particles"], "steps": best["steps"],
                             "wall_s": best["wall_s"], "ms_per_step": best["ms_per_step"],
                             "rate_median": med, "rate_min": min(rates), "rate_max": max(rates),
                             "rss_mib": best["rss_kib"] / 1024, "bytes_per_particle": best["bytes_per_particle"],
                             "dt_s": best["dt"], "profile": best["profile"]})
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"\n{'resolution':>11} {'thr':>3} {'particles':>9} {'steps':>5} {'wall s':>8} {'ms/step':>8} "
          f"{'particle-steps/s (median [min, max])':>38} {'RSS MiB':>8} {'B/particle':>10}")
    for r in rows:
        res = f"{r['nx']:>6}x{r['nx'] // 10:<4}" if r["scene"] == "lock_exchange" else f"dam 1/{r['nx']:<5}"
        print(f"{res} {r['threads']:>3} {r['particles']:>9} {r['steps']:>5} "
              f"{r['wall_s']:>8.2f} {r['ms_per_step']:>8.2f} {r['rate_median']:>14.3e} "
              f"[{r['rate_min']:.3e}, {r['rate_max']:.3e}] {r['rss_mib']:>8.1f} {r['bytes_per_particle']:>10.0f}")
    print("\nprofile (share of solver time, first repeat closest to the median):")
    for r in rows:
        tot = sum(r["profile"].values())
        print(f"  {r['scene']} {r['nx']} threads={r['threads']}: " +
              ", ".join(f"{k} {100 * v / tot:.0f}%" for k, v in r["profile"].items()))
    for r in rows:
        if r["nx"] == 500 and r["scene"] == "lock_exchange":
            cost = r["ms_per_step"] / 1e3 / r["dt_s"]
            print(f"\nrun d (500x50), {r['threads']} thread(s): {cost:.0f} s of computing per simulated second "
                  f"(dt = {r['dt_s']:.3g} s; the paper: about 1860 s on one 2 GHz CPU)")
    with open(out / "bench.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[k for k in rows[0] if k != "profile"])
        w.writeheader()
        for r in rows:
            w.writerow({k: v for k, v in r.items() if k != "profile"})
    (out / "bench.json").write_text(json.dumps(rows, indent=2))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for th in threads:
        rr = [r for r in rows if r["threads"] == th and r["scene"] == "lock_exchange"]
        ax.errorbar([r["particles"] for r in rr], [r["rate_median"] for r in rr],
                    yerr=[[r["rate_median"] - r["rate_min"] for r in rr], [r["rate_max"] - r["rate_median"] for r in rr]],
                    marker="o", capsize=3, label=f"lock exchange, {th} thread(s)")
        dd = [r for r in rows if r["threads"] == th and r["scene"] == "dam_break"]
        if dd:
            ax.plot([r["particles"] for r in dd], [r["rate_median"] for r in dd], "s", mfc="none",
                    label=f"dam break, {th} thread(s)")
    ax.set_xscale("log")
    ax.set_xlabel("particles (fluid + boundary)")
    ax.set_ylabel("particle-steps per second")
    # results written before the row recorded h were all at the then default 1.5 dp
    ax.set_title(f"sph2d, formulation '{rows[0]['formulation']}', h = {rows[0].get('h_factor', 1.5):g} dp")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "rate.png", dpi=150)
    print(f"\nwrote {out / 'bench.csv'}, {out / 'bench.json'}, {out / 'rate.png'}")
    if a.pysph:
        with tempfile.TemporaryDirectory() as td:
            cmp_rows = compare_pysph(exe, a.pysph, threads, a.repeats, a.pysph_steps, td)
        (out / "pysph_comparison.json").write_text(json.dumps(cmp_rows, indent=2))


if __name__ == "__main__":
    main()
