"""Read a run directory written by the solver (layout: docs/output.md).

``load(dir)`` returns a :class:`Run` with ``meta`` (dict), ``series`` (a dict
of numpy columns, run stage only; ``settle_series`` for the settling stage),
and lazy access to snapshots.  ``Run.to_hdf5()`` writes everything into one
self-describing HDF5 file (``run.h5``) with units as attributes.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import SPHError

SNAP_MAGIC = b"SPH2DSNP"
SNAP_END = b"SNAPEND1"
SNAP_VERSION = 2
FIELDS = ("x", "y", "u", "v", "rho", "p", "h", "mass")
UNITS = {"x": "m", "y": "m", "u": "m/s", "v": "m/s", "rho": "kg/m^3", "p": "Pa", "h": "m",
         "mass": "kg/m (per metre of span)", "phase": "1", "id": "1", "xb": "m", "yb": "m", "t": "s"}


@dataclass
class Snapshot:
    """One particle snapshot (fluid arrays of length n, boundary of length nb)."""
    t: float
    step: int
    stage: int
    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    h: np.ndarray
    mass: np.ndarray
    phase: np.ndarray
    id: np.ndarray
    xb: np.ndarray
    yb: np.ndarray


def read_snapshot(path) -> Snapshot:
    """Read one snap_NNNNNN.bin; a truncated or foreign file raises SPHError."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise SPHError(f"{path}: cannot read snapshot: {exc}") from None
    head = 8 + 4 + 4 + 4 + 8 + 8 + 4
    if len(raw) < head or raw[:8] != SNAP_MAGIC:
        raise SPHError(f"{path}: not an sph2d snapshot (bad magic or too short)")
    version, n, nb = np.frombuffer(raw, dtype="<i4", count=3, offset=8)
    if version != SNAP_VERSION:
        raise SPHError(f"{path}: snapshot format {version}, this reader knows {SNAP_VERSION}")
    step = int(np.frombuffer(raw, dtype="<i8", count=1, offset=20)[0])
    t = float(np.frombuffer(raw, dtype="<f8", count=1, offset=28)[0])
    stage = int(np.frombuffer(raw, dtype="<i4", count=1, offset=36)[0])
    expected = head + 8 * 8 * n + 2 * 4 * n + 2 * 8 * nb + 8
    if len(raw) != expected or raw[-8:] != SNAP_END:
        raise SPHError(f"{path}: truncated or corrupt snapshot ({len(raw)} bytes, expected {expected})")
    off = head
    arrays = {}
    for name in FIELDS:
        arrays[name] = np.frombuffer(raw, dtype="<f8", count=n, offset=off).copy()
        off += 8 * n
    arrays["phase"] = np.frombuffer(raw, dtype="<i4", count=n, offset=off).copy()
    off += 4 * n
    arrays["id"] = np.frombuffer(raw, dtype="<i4", count=n, offset=off).copy()
    off += 4 * n
    arrays["xb"] = np.frombuffer(raw, dtype="<f8", count=nb, offset=off).copy()
    off += 8 * nb
    arrays["yb"] = np.frombuffer(raw, dtype="<f8", count=nb, offset=off).copy()
    return Snapshot(t=t, step=step, stage=stage, **arrays)


def read_series(path) -> dict:
    """series.csv as a dict of numpy columns.  A partly written last row is dropped."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise SPHError(f"{path}: cannot read: {exc}") from None
    if not lines:
        raise SPHError(f"{path}: empty time series")
    names = lines[0].split(",")
    rows = []
    dropped = 0
    for ln in lines[1:]:
        parts = ln.split(",")
        try:
            if len(parts) != len(names):
                raise ValueError
            rows.append([float(p) for p in parts])
        except ValueError:
            dropped += 1      # a row cut by an interruption
    if dropped:
        import warnings
        warnings.warn(f"{path}: {dropped} incomplete row(s) skipped (the run was interrupted while writing)")
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    return {name: data[:, k] for k, name in enumerate(names)}


@dataclass
class Run:
    """A run directory: metadata, time series and snapshots."""
    path: Path
    meta: dict
    series: dict
    settle_series: dict
    snapshot_paths: list = field(default_factory=list)

    def snapshot(self, k: int) -> Snapshot:
        return read_snapshot(self.snapshot_paths[k])

    def snapshot_times(self) -> np.ndarray:
        return np.array([self.snapshot(k).t for k in range(len(self.snapshot_paths))])

    def snapshot_at(self, t: float) -> Snapshot:
        """The snapshot nearest time t (s)."""
        times = self.snapshot_times()
        return self.snapshot(int(np.argmin(np.abs(times - t))))

    @property
    def last_good(self):
        """After a failed run: the state before the failed step (or None)."""
        p = self.path / "last_good.bin"
        return read_snapshot(p) if p.exists() else None

    @property
    def case_text(self) -> str:
        p = self.path / "case.nml"
        return p.read_text() if p.exists() else ""

    def to_hdf5(self, path=None) -> Path:
        """Write run.h5: /meta (attributes + namelist text), /series, /snapshots/NNNNNN."""
        import h5py
        out = Path(path) if path else self.path / "run.h5"
        tmp = out.with_suffix(".h5.tmp")
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = "sph2d run, see docs/output.md"
            m = f.create_group("meta")
            for k, v in _flatten(self.meta).items():
                m.attrs[k] = np.asarray(v) if isinstance(v, list) else ("" if v is None else v)
            m.attrs["case_nml"] = self.case_text
            for gname, ser in (("series", self.series), ("settle_series", self.settle_series)):
                g = f.create_group(gname)
                for k, v in ser.items():
                    d = g.create_dataset(k, data=v)
                    d.attrs["units"] = _series_unit(k)
            sg = f.create_group("snapshots")
            for k in range(len(self.snapshot_paths)):
                s = self.snapshot(k)
                g = sg.create_group(f"{k:06d}")
                g.attrs["t"] = s.t
                g.attrs["step"] = s.step
                for name in FIELDS + ("phase", "id", "xb", "yb"):
                    d = g.create_dataset(name, data=getattr(s, name), compression="gzip")
                    d.attrs["units"] = UNITS[name]
        tmp.replace(out)
        return out


def _flatten(d: dict, prefix: str = "") -> dict:
    """{"a": {"b": 1}} -> {"a.b": 1}, for HDF5 attributes."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _series_unit(name: str) -> str:
    if name.startswith(("ke_", "pe_")) and name != "ke_per_mass":
        return "J/m"
    return {"t": "s", "dt": "s", "mass": "kg/m", "front_heavy": "m", "front_light": "m",
            "ke_per_mass": "J/kg", "stage": "1", "step": "1"}.get(name, "")


def load(path) -> Run:
    """Load a run directory; raises SPHError when it is not one or is damaged."""
    path = Path(path)
    meta_p = path / "meta.json"
    if not meta_p.exists():
        raise SPHError(f"{path}: not an sph2d run directory (no meta.json)")
    try:
        meta = json.loads(meta_p.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise SPHError(f"{meta_p}: unreadable: {exc}") from None
    ser = read_series(path / "series.csv") if (path / "series.csv").exists() else {}
    if ser:
        run_rows = ser["stage"] == 1
        series = {k: v[run_rows] for k, v in ser.items()}
        settle = {k: v[~run_rows] for k, v in ser.items()}
    else:
        series, settle = {}, {}
    snaps = sorted(path.glob("snap_*.bin"))
    return Run(path=path, meta=meta, series=series, settle_series=settle, snapshot_paths=snaps)
