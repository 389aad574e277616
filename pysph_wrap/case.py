"""Scenes as namelists: read, write and build them in code.

A :class:`Case` holds the four namelist groups the solver reads (``&scene``,
``&phases``, ``&numerics``, ``&run``; see docs/namelist.md for every key).
The class methods build the paper's scenes, so a scene is made in code as
easily as in a file.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import f90nml

from .errors import SPHError

GROUPS = ("scene", "phases", "numerics", "run")


def _formulation(formulation):
    """The &numerics group of a built case: the preset named, or empty (the solver's default)."""
    return {} if formulation is None else {"formulation": formulation}


class Case:
    """A scene namelist.  ``case["numerics"]["alpha"] = 0.01`` edits a key."""

    def __init__(self, groups: dict | None = None):
        self.source = None          # the file it was read from (Case.read), for messages
        self.nml = f90nml.Namelist()
        for g in GROUPS:
            self.nml[g] = f90nml.Namelist()
        if groups:
            for g, keys in groups.items():
                if g not in GROUPS:
                    raise SPHError(f"unknown namelist group &{g}: allowed {', '.join(GROUPS)}")
                self.nml[g].update(keys)

    # -- files ---------------------------------------------------------------
    @classmethod
    def read(cls, path) -> "Case":
        path = Path(path)
        try:
            nml = f90nml.read(str(path))
        except FileNotFoundError:
            raise SPHError(f"{path}: no such file") from None
        except Exception as exc:  # f90nml raises several types on bad syntax
            raise SPHError(f"{path}: not a readable namelist: {exc}") from None
        case = cls()
        for g in nml:
            if g not in GROUPS:
                raise SPHError(f"{path}: unknown namelist group &{g}: allowed {', '.join(GROUPS)}")
            case.nml[g].update(nml[g])
        case.source = path
        return case

    def __str__(self) -> str:
        """The namelist text the solver reads."""
        import io
        buf = io.StringIO()
        f90nml.Namelist({g: v for g, v in self.nml.items() if len(v) or g in ("scene", "phases")}).write(buf)
        return buf.getvalue()

    def __repr__(self) -> str:
        title = self.nml["scene"].get("title", "")
        return f"Case({title!r}" + (f", from {self.source}" if self.source else "") + ")"

    def values(self) -> dict:
        """The keys' values, group by group (comparable between Cases)."""
        return {g: {k: (list(v) if isinstance(v, (list, tuple)) else v) for k, v in self.nml[g].items()}
                for g in GROUPS}

    def write(self, path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        nml = f90nml.Namelist({g: v for g, v in self.nml.items() if len(v) or g in ("scene", "phases")})
        nml.write(str(path), force=True)
        return path

    def __getitem__(self, group):
        return self.nml[group]

    def copy(self) -> "Case":
        return copy.deepcopy(self)

    def with_values(self, **groups) -> "Case":
        """A copy with keys replaced: ``case.with_values(run={"t_end": 1.0})``."""
        c = self.copy()
        for g, keys in groups.items():
            if g not in GROUPS:
                raise SPHError(f"with_values: unknown namelist group {g!r}: allowed {', '.join(GROUPS)}")
            c.nml[g].update(keys)
        return c

    # -- the paper's scenes --------------------------------------------------
    @classmethod
    def lock_exchange(cls, s: float = 0.91, d_over_h: float = 1.0, H: float = 0.2, L: float = 2.0,
                      nx: int = 300, rho_heavy: float = 1000.0, nu: float = 1.0e-6,
                      t_end: float | None = None, t_end_star: float | None = None,
                      lid: bool = False, stop_at_wall: bool = True, snapshot_dt: float = 0.25,
                      title: str | None = None, formulation: str | None = None) -> "Case":
        """Lock exchange (paper fig. 1): heavy fluid left of a gate at L/2, light right.

        ``s`` = rho_light/rho_heavy; ``d_over_h`` < 1 gives the partial-depth lock
        (heavy fluid of depth D = d_over_h H under light fluid behind the gate);
        ``nx`` particles along L set dp = L/nx (the paper's 300x30 is nx = 300).
        D is rounded to a whole number of particle rows.  ``formulation``: &numerics
        formulation ('paper' for the paper's preset; None: the solver's default).
        """
        if not (0.0 < s < 1.0):
            raise SPHError(f"lock_exchange: s = {s} must lie in (0, 1)")
        if not (0.0 < d_over_h <= 1.0):
            raise SPHError(f"lock_exchange: d_over_h = {d_over_h} must lie in (0, 1]")
        dp = L / nx
        rows = round(H / dp)
        heavy_rows = max(1, round(d_over_h * H / dp))
        D = heavy_rows * dp
        Hr = rows * dp
        gate = L / 2.0
        bx0, bx1, by0, by1, ph = [0.0], [gate], [0.0], [D], [1]
        if heavy_rows < rows:
            bx0 += [0.0]; bx1 += [gate]; by0 += [D]; by1 += [Hr]; ph += [2]
        bx0 += [gate]; bx1 += [L]; by0 += [0.0]; by1 += [Hr]; ph += [2]
        run = {"snapshot_dt": snapshot_dt, "stop_at_wall": stop_at_wall}
        if t_end is None and t_end_star is None:
            t_end = 8.0
        if t_end is not None:
            run["t_end"] = float(t_end)
        else:
            run["t_end_star"] = float(t_end_star)
        return cls({
            "scene": {
                "title": title or f"lock exchange s={s:g} D/H={D / Hr:.3g} {nx}x{rows}",
                "tank_length": L, "tank_height": Hr if lid else 1.25 * Hr, "lid": lid,
                "dp": dp, "gravity": 9.81,
                "block_x0": bx0, "block_x1": bx1, "block_y0": by0, "block_y1": by1,
                "block_phase": ph, "gate": True, "gate_x": gate,
            },
            "phases": {"rho0": [rho_heavy, s * rho_heavy], "nu": [nu, nu], "name": ["heavy", "light"]},
            # the gate is the solver's (gate_model 'auto': dummy layers with the dummy walls, the
            # fluids released as laid out; docs/formulation.md, "The dummy gate is the locks' default")
            "numerics": _formulation(formulation),
            "run": run,
        })

    @classmethod
    def static_stratified(cls, s: float = 0.91, H: float = 0.2, L: float = 0.4, nx: int = 60,
                          rho_heavy: float = 1000.0, t_end: float = 12.2, lid: bool = False,
                          formulation: str | None = None) -> "Case":
        """Heavy fluid in the lower half, light in the upper half, at rest (paper fig. 11)."""
        dp = L / nx
        rows = round(H / dp)
        half = (rows // 2) * dp
        Hr = rows * dp
        return cls({
            "scene": {"title": f"static stratified s={s:g} {nx}x{rows}", "tank_length": L,
                      "tank_height": Hr if lid else 1.25 * Hr, "lid": lid, "dp": dp,
                      "block_x0": [0.0, 0.0], "block_x1": [L, L], "block_y0": [0.0, half],
                      "block_y1": [half, Hr], "block_phase": [1, 2]},
            "phases": {"rho0": [rho_heavy, s * rho_heavy], "nu": [1e-6, 1e-6], "name": ["heavy", "light"]},
            "numerics": _formulation(formulation),
            "run": {"t_end": t_end, "snapshot_dt": max(t_end / 20.0, 1e-3)},
        })

    @classmethod
    def water_column(cls, H: float = 0.2, L: float = 0.4, nx: int = 40, t_end: float = 1.0,
                     formulation: str | None = None) -> "Case":
        """A single-phase column of water at rest in a tank (free surface)."""
        dp = L / nx
        rows = round(H / dp)
        return cls({
            "scene": {"title": f"water column {nx}x{rows}", "tank_length": L, "tank_height": 1.5 * rows * dp,
                      "dp": dp, "block_x0": [0.0], "block_x1": [L], "block_y0": [0.0],
                      "block_y1": [rows * dp], "block_phase": [1]},
            "phases": {"rho0": [1000.0], "nu": [1e-6], "name": ["water"]},
            "numerics": _formulation(formulation),
            "run": {"t_end": t_end, "snapshot_dt": t_end / 4.0},
        })

    # -- derived quantities a user wants before running -----------------------
    @property
    def density_ratio(self) -> float:
        rho = list(self.nml["phases"]["rho0"]) if isinstance(self.nml["phases"]["rho0"], list) \
            else [self.nml["phases"]["rho0"]]
        return min(rho) / max(rho)

    @property
    def depth(self) -> float:
        y1 = self.nml["scene"]["block_y1"]
        return max(y1) if isinstance(y1, list) else float(y1)

    @property
    def g_prime(self) -> float:
        return self.nml["scene"].get("gravity", 9.81) * (1.0 - self.density_ratio)

    def time_scale(self) -> float:
        """sqrt(H/g'): t* = t / time_scale (the t* the paper's distances fit)."""
        return math.sqrt(self.depth / self.g_prime)
