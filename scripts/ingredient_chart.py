"""What each ingredient of the default buys (issue 13): the lock exchange with the
paper's preset and the default's ingredients added one at a time (study.INGREDIENTS:
paper -> +walls -> +density -> +h2 -> +hydrostatic -> +xsph-off -> +split -> sph2d, the default), at several resolutions,
for s = 0.91 and 0.976, full depth and D/H = 0.5; the accuracy-against-cost chart
(|F - reference| / reference against particle-steps, one curve per rung, one panel
per scene), results.json and report.md.  Each run as `validate` runs it (to t* = 12
or the end wall, snapshots every 0.05 s, F from the 1H-4H fit of the third-foremost
heavy particle) except the settling (2,500 steps unless --settle-steps).  One Dask
task per run, --threads each (1: two runs at a time on two cores); finished runs in
OUT/runs are reused, so an interrupted study resumes.

    python scripts/ingredient_chart.py [--nx 100 200 300] [--finest-for SCENE ...] [--keep RUNG ...]
                                       [--out DIR] [--threads 1]

--finest-for: the finest --nx for these scenes only (a 300x30 run of the eight rungs takes
about 10 minutes at two runs on two cores; the committed report ran it for full_s091 only).
--keep: these rungs' rows from OUT/results.json as they are, not run again (for a solver
change that does not touch them: the paper-based rungs have no density diffusion).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from pysph_wrap.reference import FR_H_HAERTEL_FREE_SLIP, shin_froude_d
from pysph_wrap.study import DENSITY_PAIRS, INGREDIENTS, _case, _plt, _save, _style, measure, run_all

ROOT = Path(__file__).resolve().parent.parent
SCENES = {"full_s091": ("s091", 1.0), "full_s0976": ("s0976", 1.0),
          "half_s091": ("s091", 0.5), "half_s0976": ("s0976", 0.5)}
LABEL = {"paper": "paper's preset", "+walls": "+ dummy walls (Adami 2012) and guard",
         "+density": "+ volume-weighted forms, MLS filter", "+h2": "+ h = 2 dp",
         "+hydrostatic": "+ hydrostatic EOS (c 3x lower, density diffusion for the filter)",
         "+xsph-off": "- XSPH (the default before 2026-12-21)",
         "+split": "+ pressure split (the default until the seventeenth session)",
         "sph2d": "+ dummy gate, released as laid out = the default"}
# the README's column heads (scripts/readme_table.py writes its table from results.json)
SHORT = {"paper": "the paper's preset", "+walls": "+ dummy walls, guard", "+density": "+ volume forms, MLS",
         "+h2": "+ h = 2 dp", "+hydrostatic": "+ hydrostatic EOS", "+xsph-off": "- XSPH",
         "+split": "+ pressure split", "sph2d": "+ dummy gate (the default)"}


def scene_label(scene, nx):
    """'full depth, s = 0.91, 300x30' or 'D/H = 0.5, s = 0.976, 200x20'."""
    pair, d = SCENES[scene]
    rho_h, rho_l = DENSITY_PAIRS[pair]
    return f"{'full depth' if d == 1.0 else f'D/H = {d:g}'}, s = {rho_l / rho_h:.3g}, {nx}x{nx // 10}"


def grid(rows):
    """(scene, nx, the row of each rung or None) for every scene and resolution in rows: the
    layout of every table here."""
    for scene in SCENES:
        for n in sorted({r["nx"] for r in rows if r["scene"] == scene}):
            yield scene, n, [next((r for r in rows if (r["scene"], r["nx"], r["form"]) == (scene, n, form)), None)
                             for form in INGREDIENTS]


def error_table(rows):
    """The error of each rung (columns) in each scene and resolution (rows), as markdown lines;
    a run that failed says so, a run not made is left blank."""
    lines = ["| scene, resolution | " + " | ".join(SHORT[f] for f in INGREDIENTS) + " |",
             "|---|" + "---|" * len(INGREDIENTS)]
    for scene, n, cells in grid(rows):
        lines.append(f"| {scene_label(scene, n)} | " + " | ".join(
            "" if r is None else f"{100 * r['error']:+.0f} %" if r["status"] == "done" else "failed"
            for r in cells) + " |")
    return lines


def plan(nx, settle_steps, finest_for=None, forms=None):
    jobs = []
    for n in sorted(nx, reverse=True):   # the costly runs first: the two workers finish together
        for scene, (pair, d) in SCENES.items():
            if finest_for and n == max(nx) and scene not in finest_for:
                continue
            for form in forms or INGREDIENTS:
                jobs.append((f"{scene}_{n}_{form.lstrip('+')}", scene, form, n,
                             _case(pair, d, n, 12.0, settle_steps, form)))
    return jobs


def chart(rows, path):
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    for ax, scene in zip(axes.flat, SCENES):
        for form in INGREDIENTS:
            # a run that failed (a particle left the tank) has no front speed to chart: marked at 100 %
            bad = [r for r in rows if r["scene"] == scene and r["form"] == form and r["status"] != "done"]
            rr = sorted((r for r in rows if r["scene"] == scene and r["form"] == form and r["status"] == "done"),
                        key=lambda r: r["particle_steps"])
            if bad:
                ax.plot([r["particle_steps"] for r in bad], [100.0] * len(bad), "kx", ms=5)
            if rr:
                ax.plot([r["particle_steps"] for r in rr], [100 * abs(r["error"]) for r in rr], _style(form),
                        label=LABEL[form])
                for r in rr:
                    ax.annotate(f"{r['nx']}x{r['nx'] // 10}", (r["particle_steps"], 100 * abs(r["error"])), fontsize=6)
        pair, d = SCENES[scene]
        ref = "Haertel et al. 2000 F_H 0.477" if d == 1.0 else f"Shin et al. 2004 F_D {shin_froude_d(d):.3f}"
        rho_h, rho_l = DENSITY_PAIRS[pair]
        ax.set_title(f"{'full depth' if d == 1.0 else f'D/H = {d:g}'}, s = {rho_l / rho_h:.3g} "
                     f"(against {ref})", fontsize=9)
        ax.axhline(5.0 if d == 1.0 else 10.0, color="k", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.grid(alpha=0.3)
        ax.set_ylabel("|F - reference| / reference (%)")
    for ax in axes[1]:
        ax.set_xlabel("cost: particle-steps (fluid + boundary, settling included)")
    _save(fig, axes.flat[0], path)
    return path


def report(rows, out: Path, settle_steps, argv_text=()):
    lines = ["# What each ingredient buys: accuracy against cost", "",
             f"`python scripts/ingredient_chart.py {' '.join(argv_text)}` ({settle_steps:,} settling steps; otherwise as "
             "`validate` runs the lock exchange).  Error: F_H against Haertel et al. 2000 (0.477, free slip) at "
             "full depth, F_D against Shin et al. 2004 at D/H = 0.5; the dotted lines are issue 13's targets "
             "(5 % and 10 %); a run that failed is marked x at 100 %.  Rungs (study.INGREDIENTS), each on top of the one before:", ""]
    lines += [f"- `{f}`: {LABEL[f]}" for f in INGREDIENTS]
    kept = sorted({r["form"] for r in rows if r.get("kept")}, key=INGREDIENTS.index)
    if kept:
        lines += ["", f"Rows of {', '.join(f'`{f}`' for f in kept)}: kept from the report before (`--keep`), not "
                  "run again with this build (its change did not touch their code paths; "
                  "tests/test_study_slow.py reruns the 200x20 s = 0.91 ladder, these rungs included)."]
    lines += ["", "| scene | resolution | " + " | ".join(f"`{f}`" for f in INGREDIENTS) + " |",
              "|---|---|" + "---|" * len(INGREDIENTS)]
    for scene, n, cells in grid(rows):
        lines.append(f"| {scene} | {n}x{n // 10} | " + " | ".join(
            "" if r is None else f"{r['F']:.3f} ({100 * r['error']:+.0f} %)" if r["status"] == "done"
            else r["status"].split(":")[0] for r in cells) + " |")
    lines += ["", "Cost (particle-steps, settling included) of each run:", "",
              "| scene | resolution | " + " | ".join(f"`{f}`" for f in INGREDIENTS) + " |",
              "|---|---|" + "---|" * len(INGREDIENTS)]
    for scene, n, cells in grid(rows):
        lines.append(f"| {scene} | {n}x{n // 10} | " + " | ".join("" if r is None else f"{r['particle_steps']:.3g}"
                                                                  for r in cells) + " |")
    lines += ["", "![accuracy against cost, one curve per ingredient](fig_ingredients.png)"]
    (out / "report.md").write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, nargs="+", default=[100, 200, 300])
    ap.add_argument("--settle-steps", type=int, default=2500)
    ap.add_argument("--finest-for", nargs="+", choices=tuple(SCENES), default=None,
                    help="run the finest --nx for these scenes only (default: all)")
    ap.add_argument("--threads", type=int, default=1, help="threads per run")
    ap.add_argument("--keep", nargs="+", choices=tuple(INGREDIENTS), default=(),
                    help="take these rungs' rows from OUT/results.json as committed instead of running them "
                         "(for rungs whose code paths a solver change did not touch; the report says so)")
    ap.add_argument("--out", default=str(ROOT / "docs" / "ingredients"))
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    kept = []
    if a.keep:
        old = json.loads((out / "results.json").read_text())
        want = {(scene, n) for _, scene, _, n, _ in plan(a.nx, a.settle_steps, a.finest_for)}
        kept = [dict(r, kept=True) for r in old if r["form"] in a.keep and (r["scene"], r["nx"]) in want]
        missing = [(f, sc, n) for f in a.keep for sc, n in sorted(want)
                   if not any((r["form"], r["scene"], r["nx"]) == (f, sc, n) for r in kept)]
        if missing:
            raise SystemExit(f"--keep: {out / 'results.json'} has no row for {missing[:3]}")
    jobs = plan(a.nx, a.settle_steps, a.finest_for, [f for f in INGREDIENTS if f not in a.keep])
    done = run_all([(name, case, out / "runs" / name) for name, _, _, _, case in jobs], a.threads)
    rows = list(kept)
    for name, scene, form, n, _ in jobs:
        mm = measure(done[name])
        full = SCENES[scene][1] == 1.0
        ref = FR_H_HAERTEL_FREE_SLIP if full else shin_froude_d(mm["d_over_h"])
        F = mm["F_H"] if full else mm["F_D"]
        rows.append({"scene": scene, "form": form, "nx": n, "F": F, "reference": ref, "error": F / ref - 1.0,
                     "particle_steps": mm["particle_steps"], "steps": mm["steps"], "status": mm["status"],
                     "wall_seconds": mm["wall_seconds"], "d_over_h": mm["d_over_h"]})
    (out / "results.json").write_text(json.dumps(rows, indent=1))
    chart(rows, out / "fig_ingredients.png")
    report(rows, out, a.settle_steps, sys.argv[1:] if argv is None else argv)
    print(out / "report.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
