"""The solver's key table, as ``sph2d --keys`` prints it (the one table lives
in fortran/io/sph_keys.f90), and docs/namelist.md rendered from it.

    python -m pysph_wrap keys                 # the table as text
    python -m pysph_wrap keys --markdown      # docs/namelist.md on stdout
    python -m pysph_wrap keys --write docs/namelist.md
"""
from __future__ import annotations

import subprocess
from dataclasses import dataclass

from .errors import SPHError
from .runner import find_executable

FIELDS = ("group", "key", "type", "values", "default", "paper", "allowed", "unit", "help")

GROUP_INTRO = {
    "scene": "The tank, the fluid blocks and the gate (required).",
    "phases": "One value per phase; the number of `rho0` values sets the number of phases (required).",
    "numerics": "The formulation: kernel, sound speed, viscosity, density treatment, walls, time step, settling.",
    "run": "End criteria, output cadence, checkpoints.",
}


@dataclass(frozen=True)
class Key:
    group: str
    key: str
    type: str
    values: int
    default: str
    paper: str      #: the value under &numerics formulation = 'paper' where it differs from default ('' else)
    allowed: str
    unit: str
    help: str


def key_table(exe: str | None = None) -> list[Key]:
    """Every namelist key, in the solver's order."""
    p = subprocess.run([find_executable(exe), "--keys"], capture_output=True, text=True)
    if p.returncode != 0:
        raise SPHError(f"sph2d --keys failed: {p.stderr.strip()}")
    lines = [ln for ln in p.stdout.splitlines() if ln]
    if not lines or tuple(lines[0].split("\t")) != FIELDS:
        raise SPHError("sph2d --keys: unexpected header (is the executable of another version?)")
    out = []
    for ln in lines[1:]:
        f = ln.split("\t")
        f += [""] * (len(FIELDS) - len(f))
        out.append(Key(f[0], f[1], f[2], int(f[3]), f[4], f[5], f[6], f[7], f[8]))
    return out


def _cell(s: str) -> str:
    return s.replace("|", "\\|") if s else ""


def namelist_markdown(exe: str | None = None) -> str:
    """docs/namelist.md: every key by group, from the key table."""
    keys = key_table(exe)
    out = ["# Namelist keys", "",
           "Generated from the solver's key table (`fortran/io/sph_keys.f90`) by",
           "`python -m pysph_wrap keys --write docs/namelist.md`; `tests/test_keys.py` fails when this",
           "file is stale.  A case file has the groups `&scene`, `&phases` (both required), `&numerics`",
           "and `&run`; `sph2d --keys` prints the same table.  Every value is checked before any work:",
           "its type, its count, its range (NaN and +-Inf are outside every range) or its choices, and",
           "then the combinations (blocks inside the tank and not overlapping, an end criterion, a",
           "defined sound speed, wall force and g').  *values*: how many the key takes (1: a scalar;",
           "more: one per block or per phase).  *default* `-`: none; the quantity is then derived or",
           "the feature off, as the help says.  *paper preset*: the value a case with `&numerics",
           "formulation = 'paper'` gets where the key is not given (the paper's formulation; docs/formulation.md).", ""]
    groups = list(dict.fromkeys(k.group for k in keys))
    for g in groups:
        out += [f"## &{g}", "", GROUP_INTRO.get(g, ""), "",
                "| key | type | values | default | paper preset | allowed | unit | meaning |",
                "|---|---|---|---|---|---|---|---|"]
        for k in keys:
            if k.group == g:
                out.append(f"| `{k.key}` | {k.type} | {k.values} | {_cell(k.default)} | {_cell(k.paper)} | {_cell(k.allowed)} | "
                           f"{_cell(k.unit)} | {_cell(k.help)} |")
        out.append("")
    return "\n".join(out)
