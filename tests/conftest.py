import json
from pathlib import Path

import numpy as np
import pytest

from pysph_wrap import Case


@pytest.fixture(scope="session")
def api():
    from pysph_wrap import _sph2d
    return _sph2d


def lattice(nx, ny, dp, jitter=0.0, seed=0):
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid((np.arange(nx) + 0.5) * dp, (np.arange(ny) + 0.5) * dp)
    x = x.ravel() + jitter * dp * rng.uniform(-1, 1, nx * ny)
    y = y.ravel() + jitter * dp * rng.uniform(-1, 1, nx * ny)
    return np.asfortranarray(x), np.asfortranarray(y)


def tiny_lock_exchange(**run):
    """A lock exchange small enough for a smoke test (60x6 in a 0.6 m tank)."""
    case = Case.lock_exchange(s=0.91, H=0.06, L=0.6, nx=60, t_end=0.05)
    case["numerics"]["settle_steps"] = 20
    case["run"].update(run)
    return case


def pytest_addoption(parser):
    parser.addoption("--save-baseline", action="store_true", default=False,
                     help="rewrite tests/baselines/*.json from this run (records the code version)")


@pytest.fixture(scope="session")
def save_baseline(request):
    return request.config.getoption("--save-baseline")


MEASURED = json.loads((Path(__file__).resolve().parent / "baselines" / "measured.json").read_text())


def measured(key):
    """A measured value the suite checks (tests/baselines/measured.json, the one place of each).
    An entry holding the samples of a spread gets what follows from them: value (their mean),
    spread_sd (their standard deviation) and band (band_in_sd standard deviations)."""
    entry = dict(MEASURED[key])
    if "samples" in entry:
        import statistics
        v = list(entry["samples"].values())
        entry["value"], entry["spread_sd"] = statistics.mean(v), statistics.stdev(v)
        entry["band"] = entry["band_in_sd"] * entry["spread_sd"]
    return entry
