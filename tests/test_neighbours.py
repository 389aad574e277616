"""Cell-linked list against brute force on regular, perturbed and random layouts."""
import numpy as np
import pytest

from conftest import lattice


def brute(x, y, h):
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    hij = 0.5 * (h[:, None] + h[None, :])
    close = dx ** 2 + dy ** 2 < 4 * hij ** 2
    np.fill_diagonal(close, False)
    return [set(np.nonzero(close[i])[0] + 1) for i in range(len(x))]


@pytest.mark.parametrize("layout", ["regular", "perturbed", "random", "variable_h"])
def test_grid_equals_brute_force(api, layout):
    dp = 0.01
    rng = np.random.default_rng(3)
    if layout == "regular":
        x, y = lattice(30, 20, dp)
    elif layout == "perturbed":
        x, y = lattice(30, 20, dp, jitter=0.4, seed=1)
    else:
        x = np.asfortranarray(rng.uniform(0, 0.3, 600))
        y = np.asfortranarray(rng.uniform(0, 0.2, 600))
    h = np.full(len(x), 1.5 * dp)
    if layout == "variable_h":
        h = np.asfortranarray(1.5 * dp * rng.uniform(0.8, 1.2, len(x)))
    box = np.array([-0.05, -0.05, 0.35, 0.25])
    count, nbr, stat = api.neighbour_lists(x, y, h, box, 80)
    assert stat == 0
    ref = brute(x, y, h)
    for i in range(len(x)):
        got = nbr[: count[i], i]
        assert len(set(got)) == count[i]
        assert set(got) == ref[i]
    if layout == "regular":
        # h = 1.5 dp: 24 lattice points strictly inside 2h = 3 dp, plus the 4 at exactly 3 dp
        # (W = 0 there) that round-off may put on either side: "about 28" (REFERENCES.md 1.1)
        assert 24 <= count.max() <= 28


def test_particle_outside_box_is_reported(api):
    x = np.asfortranarray([0.1, 0.2, 5.0])
    y = np.asfortranarray([0.1, 0.1, 0.1])
    h = np.full(3, 0.015)
    count, nbr, stat = api.neighbour_lists(x, y, h, np.array([0.0, 0.0, 1.0, 1.0]), 10)
    assert stat != 0
