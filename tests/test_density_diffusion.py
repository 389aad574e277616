"""&numerics density_diffusion (Molteni & Colagrossi 2009, within a phase): the
worked example of adding a pair term (docs/architecture.md).  Off by default
(with the rest EOS; with the hydrostatic EOS, the default in two-phase scenes, delta = 0.1 unless given);
on, it must smooth the pressure noise of a lock exchange without moving the front."""
import numpy as np
import pytest

from pysph_wrap import Case, run


def _cell_noise(res):
    """Mean over the snapshots after t = 0 of the std of p about its 2 dp cell's mean (Pa)."""
    dp = res.meta["dp"]
    out = []
    for k in range(1, len(res.snapshot_paths)):
        sn = res.snapshot(k)
        key = (sn.x / (2 * dp)).astype(int) * 100000 + (sn.y / (2 * dp)).astype(int)
        dev = []
        for kk in np.unique(key):
            s = key == kk
            if s.sum() >= 3:
                dev.extend(sn.p[s] - sn.p[s].mean())
        out.append(np.std(dev))
    return float(np.mean(out))


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    res = {}
    for d in (0.0, 0.1):
        case = Case.lock_exchange(s=0.91, nx=100, t_end=1.0, stop_at_wall=False, snapshot_dt=0.25,
                                  formulation="paper")   # (as measured: the paper's preset)
        case["numerics"].update({"settle_steps": 1000, "density_diffusion": d})
        res[d] = run(case, tmp_path_factory.mktemp("dd") / "out", quiet=True, threads=2)
    return res


def test_density_diffusion_smooths_the_pressure_noise(pair):
    # measured (100x10, 2026-12-16): 417 Pa without, 130 Pa with delta = 0.1 (ratio 0.31)
    ratio = _cell_noise(pair[0.1]) / _cell_noise(pair[0.0])
    assert 0.15 < ratio < 0.5, ratio


def test_density_diffusion_leaves_the_front_and_the_mass(pair):
    # measured: heavy front at t = 1 s 0.102 m without, 0.109 m with (one dp is 0.02 m)
    x = {d: float(np.interp(1.0, r.series["t"], r.series["front_heavy"])) for d, r in pair.items()}
    assert abs(x[0.1] - x[0.0]) < pair[0.0].meta["dp"], x
    assert pair[0.1].series["mass"][-1] == pytest.approx(pair[0.0].series["mass"][-1], rel=1e-12)
