"""The key table (fortran/io/sph_keys.f90) drives everything that knows about keys:
docs/namelist.md is generated from it, and every key is driven here through
out-of-range values, NaN, +-Inf, the wrong type and the wrong count; each must
be refused with exit status 1, a line naming the group and key, and nothing written."""
import json
import math
import subprocess
from pathlib import Path

import pytest

from pysph_wrap import find_executable
from pysph_wrap.keys import key_table, namelist_markdown

ROOT = Path(__file__).resolve().parent.parent
KEYS = key_table()

# a small valid lock exchange, as namelist text per key (every key of the table that
# a test below changes is replaced in place, so none is given twice)
BASE = {
    "scene": {"title": "'tiny lock'", "tank_length": "0.6", "tank_height": "0.075", "dp": "0.01",
              "block_x0": "0.0, 0.3", "block_x1": "0.3, 0.6", "block_y0": "0.0, 0.0",
              "block_y1": "0.06, 0.06", "block_phase": "1, 2", "gate": ".true.", "gate_x": "0.3"},
    "phases": {"rho0": "1000.0, 910.0", "nu": "1.0e-6, 1.0e-6", "name": "'heavy', 'light'"},
    "numerics": {"settle_steps": "5"},
    "run": {"t_end": "0.001", "max_steps": "3"},
}


def text_of(groups):
    return "".join(f"&{g}\n" + "".join(f"  {k} = {v}\n" for k, v in kv.items()) + "/\n"
                   for g, kv in groups.items())


def with_key(group, key, value):
    g = {gg: dict(kv) for gg, kv in BASE.items()}
    g[group][key] = value
    return text_of(g)


def sph2d(tmp_path, text, name="case"):
    case = tmp_path / f"{name}.nml"
    case.write_text(text)
    out = tmp_path / f"out_{name}"
    r = subprocess.run([find_executable(), str(case), str(out), "--quiet"], capture_output=True, text=True,
                       timeout=60)
    return r, out


def test_namelist_doc_is_generated_from_the_key_table():
    doc = (ROOT / "docs" / "namelist.md").read_text()
    assert doc == namelist_markdown() + "\n", "docs/namelist.md is stale: python -m pysph_wrap keys --write docs/namelist.md"
    for k in KEYS:
        assert f"| `{k.key}` |" in doc


def test_the_table_covers_every_group_and_every_numeric_key_has_a_range():
    assert {k.group for k in KEYS} == {"scene", "phases", "numerics", "run"} and len(KEYS) >= 52
    for k in KEYS:
        assert k.help, k
        if k.type in ("real", "integer"):
            assert k.allowed.startswith(("[", "(")) and k.allowed.endswith(("]", ")")), k


def test_the_base_case_and_every_default_are_accepted(tmp_path):
    r, out = sph2d(tmp_path, text_of(BASE))
    assert r.returncode == 0, r.stderr
    # each default, written out explicitly, is accepted and changes nothing
    g = {gg: dict(kv) for gg, kv in BASE.items()}
    for k in KEYS:
        if k.default not in ("-", "(required)") and k.key not in g[k.group]:
            g[k.group][k.key] = ", ".join([k.default] * (1 if k.values == 1 else 2 if k.group == "phases" else 1))
    r2, out2 = sph2d(tmp_path, text_of(g), "defaults")
    assert r2.returncode == 0, r2.stderr
    assert (out / "series.csv").read_bytes() == (out2 / "series.csv").read_bytes()


def _bounds(k):
    lo_end, hi_end = k.allowed[0], k.allowed[-1]
    lo_s, hi_s = (s.strip() for s in k.allowed[1:-1].split(","))
    return lo_end, float(lo_s), hi_end, float(hi_s)


def _number(x, integer):
    return str(int(x)) if integer else repr(float(x))


def bad_values(k):
    """(what, value text) for key k: each must be refused."""
    n = k.values if k.group != "scene" or not k.key.startswith("block_") else 2
    fill = lambda v: ", ".join([v] * (1 if k.values == 1 else n))
    out = []
    if k.type in ("real", "integer"):
        integer = k.type == "integer"
        lo_end, lo, hi_end, hi = _bounds(k)
        below = lo if lo_end == "(" else lo - max(1.0, abs(lo))
        above = hi if hi_end == ")" else hi + max(1.0, abs(hi))
        out += [("below the range", fill(_number(below, integer))), ("above the range", fill(_number(above, integer))),
                ("NaN", fill("NaN")), ("+Inf", fill("Inf")), ("-Inf", fill("-Inf")),
                ("wrong type", fill("'abc'")), ("wrong type logical", fill(".true."))]
        if not integer:
            out.append(("overflow to Inf", fill("1e999")))
        else:
            out.append(("a real for an integer", fill("1.5")))
        ok = _number(lo if lo_end == "[" else (lo + 1 if integer else lo + min(1.0, (hi - lo) / 2)), integer)
    elif k.type == "logical":
        out += [("wrong type", fill("3")), ("wrong type string", fill("'yes'"))]
        ok = ".true."
    else:
        out += [("wrong type", fill("3"))]
        if k.allowed:
            out.append(("not a choice", fill("'bogus'")))
        ok = "'x'" if not k.allowed else f"'{k.allowed.split(' | ')[0]}'"
    out.append(("wrong count", ", ".join([ok] * (k.values + 1))))
    return out


CASES = [(k, what, v) for k in KEYS for what, v in bad_values(k)]


@pytest.mark.parametrize("k,what,value", CASES, ids=[f"{k.group}.{k.key}:{w}" for k, w, _ in CASES])
def test_every_key_refuses_bad_values(tmp_path, k, what, value):
    r, out = sph2d(tmp_path, with_key(k.group, k.key, value))
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert f"&{k.group} {k.key}" in r.stderr, r.stderr
    assert all(ln.startswith("sph2d: error: ") for ln in r.stderr.splitlines() if ln), r.stderr
    assert not out.exists()


COMBINATIONS = [
    ("gravity 0, no sound speed", {"scene": {"gravity": "0.0"}}, "sound_speed must be given with gravity = 0"),
    ("gravity 0, no wall_k", {"scene": {"gravity": "0.0"}, "numerics": {"sound_speed": "10.0"}},
     "wall_k must be given with gravity = 0"),
    ("t* with gravity 0", {"scene": {"gravity": "0.0"}, "numerics": {"sound_speed": "10.0", "wall_k": "1.0"},
                           "run": {"t_end": None, "t_end_star": "1.0"}}, "gravity = 0, so g' = 0"),
    ("stop_at_wall without a gate", {"scene": {"gate": ".false.", "gate_x": None},
                                     "run": {"t_end": None, "stop_at_wall": ".true."}}, "needs a gate"),
    ("gate without gate_x", {"scene": {"gate_x": None}}, "gate = .true. needs gate_x"),
    ("gate at the end wall", {"scene": {"gate_x": "0.6"}}, "gate_x = 6.0000E-01 is outside the tank"),
    ("more viscosities than phases", {"phases": {"nu": "1e-6, 1e-6, 1e-6"}}, "nu has 3 values for 2 phases"),
    ("block phase beyond the phases", {"scene": {"block_phase": "1, 3"}}, "block_phase(2) = 3: allowed 1 to 2"),
    ("wall ends of different counts", {"scene": {"wall_x0": "0.1, 0.2", "wall_y0": "0.0", "wall_x1": "0.1",
                                                 "wall_y1": "0.07"}}, "one per wall segment in each"),
    ("wall outside the tank", {"scene": {"wall_x0": "0.3", "wall_y0": "0.0", "wall_x1": "0.3", "wall_y1": "0.5"}},
     "wall segment 1 is outside the tank"),
    ("wall through a block", {"scene": {"wall_x0": "0.1", "wall_y0": "0.0", "wall_x1": "0.1", "wall_y1": "0.07"}},
     "wall segment 1 runs through fluid block 1"),
    ("wall shorter than dp", {"scene": {"wall_x0": "0.3", "wall_y0": "0.07", "wall_x1": "0.305", "wall_y1": "0.07"}},
     "wall segment 1 is shorter than dp"),
    ("mirror bed on a slope", {"scene": {"mirror_bed": ".true.", "bed_slope": "2.0"}}, "mirror_bed = .true. needs bed_slope = 0"),
    ("wall guard without dummy walls", {"numerics": {"wall_guard": ".true.", "wall_model": "'force'"}},
     "wall_guard = .true. needs the dummy walls"),
    ("dummy gate without dummy walls", {"numerics": {"gate_model": "'dummy'", "wall_model": "'force'"}},
     "gate_model = 'dummy' needs the dummy walls"),
    ("an index past the array", {"phases": {"rho0(5)": "900.0"}}, "rho0: index 5 is outside 1 to 4"),
    ("an indexed value out of range", {"scene": {"block_x1": "0.3", "block_x1(2)": "-0.6"}},
     "block_x1(2) = -0.6: allowed (0, 10000] (m)"),
]


def test_the_default_wall_guard_follows_the_walls(tmp_path):
    # wall_guard defaults to on with the dummy walls; with wall_model = 'force' and no wall_guard
    # given the run is not refused (the guard is the dummy walls'), and meta.json says it is off
    for walls, guard in (("'adami'", True), ("'force'", False)):
        g = {gg: dict(kv) for gg, kv in BASE.items()}
        g["numerics"]["wall_model"] = walls
        r, out = sph2d(tmp_path, text_of(g), name=walls.strip("'"))
        assert r.returncode == 0, r.stderr
        assert json.loads((out / "meta.json").read_text())["wall_guard"] is guard


@pytest.mark.parametrize("name,change,fragment", COMBINATIONS, ids=[c[0] for c in COMBINATIONS])
def test_combinations_that_leave_a_quantity_undefined_are_refused(tmp_path, name, change, fragment):
    g = {gg: dict(kv) for gg, kv in BASE.items()}
    for grp, kv in change.items():
        for key, v in kv.items():
            if v is None:
                g[grp].pop(key, None)
            else:
                g[grp][key] = v
    r, out = sph2d(tmp_path, text_of(g))
    assert r.returncode == 1 and fragment in r.stderr, r.stderr
    assert not out.exists()


def test_indexed_and_repeated_values_are_read_as_fortran_reads_them(tmp_path):
    # name(i) = v sets position i; r*v repeats v: the same scene as the plain lists
    g = {gg: dict(kv) for gg, kv in BASE.items()}
    g["scene"].update({"block_y0": "2*0.0", "block_x1": "0.3", "block_x1(2)": "0.6"})
    g["phases"]["nu"] = "2*1.0e-6"
    a, oa = sph2d(tmp_path, text_of(BASE), "plain")
    b, ob = sph2d(tmp_path, text_of(g), "indexed")
    assert a.returncode == 0 and b.returncode == 0, b.stderr
    assert (oa / "series.csv").read_bytes() == (ob / "series.csv").read_bytes()


def test_the_ingredient_ladder_ends_on_the_default():
    # study.INGREDIENTS climbs from the paper's preset to the default: its '+hydrostatic' rung must
    # give every key the preset changes its default value, except XSPH, which the next rung turns
    # off, the pressure split, off on both and the next rung's ('+split') to turn on, and the gate,
    # the paper's force line on every rung from '+walls' (the dummy walls would take the dummy gate)
    # and the last rung's (the default) to make dummy layers; a new preset row the ladder does not
    # cover fails here
    from pysph_wrap.study import FORMULATIONS, INGREDIENTS
    from pysph_wrap.sweep import parse_value
    assert INGREDIENTS[0] == "paper" and INGREDIENTS[-4:] == ("+hydrostatic", "+xsph-off", "+split", "sph2d")
    assert FORMULATIONS["+xsph-off"] == {"formulation": "sph2d", "pressure_split": False, "gate_model": "force"}
    assert FORMULATIONS["+split"] == {"formulation": "sph2d", "gate_model": "force"}
    assert FORMULATIONS["sph2d"] == {"formulation": "sph2d"}
    assert FORMULATIONS["+hydrostatic"]["pressure_split"] is False
    assert all(FORMULATIONS[r]["gate_model"] == "force" for r in INGREDIENTS[1:-1])
    rung = {k: v for k, v in FORMULATIONS["+hydrostatic"].items()
            if k not in ("formulation", "pressure_split", "gate_model")}
    preset = {k.key: parse_value(k.default) for k in KEYS if k.group == "numerics" and k.paper}
    assert "xsph" in preset and "pressure_split" not in preset and "gate_model" not in preset
    assert set(rung) == set(preset) - {"xsph"}, (sorted(rung), sorted(preset))
    for key, value in rung.items():
        assert value == preset[key], (key, value, preset[key])


def test_no_key_field_is_cut_at_its_fortran_width():
    # sph_keys.f90's key_t holds each field in a fixed-length character component, which a longer
    # literal fills and silently cuts (a help line cut mid-word, a default that loses its closing
    # quote): every field must be shorter than its width, and every string default quoted whole
    widths = {"key": 24, "default": 16, "paper": 16, "unit": 8, "help": 120}
    for k in KEYS:
        for field, width in widths.items():
            assert len(getattr(k, field)) < width, (k.key, field, getattr(k, field))
        assert len(k.allowed.replace(" | ", "|")) < 32, (k.key, k.allowed)
        if k.type == "string" and k.default:
            assert len(k.default) >= 2 and k.default[0] == k.default[-1] == "'", (k.key, k.default)
