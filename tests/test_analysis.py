"""The analysis functions on synthetic data with known answers."""
import math
from pathlib import Path

import numpy as np
import pytest

from pysph_wrap.analysis import (bottom_film, contour_front, current_depth, film_particles, front_speed,
                                 front_speed_contour, hydrostatic_deviation, hydrostatic_deviation_window,
                                 mixing_thickness)
from pysph_wrap.io import Run, Snapshot
from pysph_wrap.reference import PHI_MAX_LOSS, benjamin_froude_h, reference_froude_h, shin_froude_d


def snapshot(x, y, phase, rho=1000.0, dp=0.01, p=None):
    n = len(x)
    rho = np.full(n, rho) if np.isscalar(rho) else rho
    mass = rho * dp * dp
    return Snapshot(t=0.0, step=0, stage=1, x=x, y=y, u=np.zeros(n), v=np.zeros(n), rho=rho,
                    p=np.zeros(n) if p is None else p, h=np.full(n, 1.5 * dp), mass=mass,
                    phase=phase.astype(np.int32), id=np.arange(n, dtype=np.int32), xb=np.zeros(0), yb=np.zeros(0))


class FakeRun(Run):
    def __init__(self, meta, series, snaps):
        super().__init__(path=Path("."), meta=meta, series=series, settle_series={}, snapshot_paths=list(snaps))

    def snapshot(self, k):
        return self.snapshot_paths[k]


META = {"fluid_depth": 0.2, "tank_length": 2.0, "gate_x": 1.0, "h0": 0.015, "heavy_phase": 1,
        "front_heavy_dir": 1, "front_light_dir": -1, "lock_depth": 0.2}


def test_front_speed_recovers_a_known_speed():
    t = np.linspace(0, 6, 601)
    x = 0.17 * t + 0.002 * np.sin(2 * np.pi * t / 2.9)        # a seiche-like wobble
    run = FakeRun(META, {"t": t, "front_heavy": x}, [])
    fs = front_speed(run)
    assert abs(fs["U"] - 0.17) < 0.002
    assert 0.2 - 0.002 <= fs["x0"] and fs["x1"] <= 0.8 + 0.002   # the 1H..4H window
    assert fs["U_err"] < 0.002


def _nose(front, dp=0.01, direction=1, stray=None):
    """A lattice: heavy (phase 1) below 0.07 m from the lock out to ``front`` m past the gate
    (x = 1 m) in ``direction``, light elsewhere; ``stray``: one heavy bed particle that far ahead."""
    xx, yy = np.meshgrid(np.arange(0.005, 2.0, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    dist = (xx - 1.0) * direction
    heavy = (dist < front) & (yy < 0.07)
    if stray is not None:
        k = np.argmin(np.abs(dist - stray) + np.abs(yy - 0.005))
        heavy[k] = True
    return snapshot(xx, yy, np.where(heavy, 1, 2), dp=dp)


def test_contour_front_of_a_known_nose():
    # heavy to 0.43 m past the gate: the heavy fraction falls from 1 to 0 between the bin centres
    # either side of 0.43 m (bins of h0 = 0.015 m), so the interpolated contour lies within half a
    # bin of it; one heavy particle 0.3 m further on does not move it; the same towards -x
    run = FakeRun(META, {}, [])
    assert abs(contour_front(run, _nose(0.43)) - 0.43) < 0.0075
    assert abs(contour_front(run, _nose(0.43, stray=0.73)) - 0.43) < 0.0075
    left = FakeRun(dict(META, front_heavy_dir=-1), {}, [])
    assert abs(contour_front(left, _nose(0.31, direction=-1)) - 0.31) < 0.0075
    assert contour_front(run, _nose(-0.5)) == 0.0      # nothing past the gate yet


def test_front_speed_contour_recovers_a_known_speed():
    # a nose advancing at 0.15 m/s, one snapshot each 0.1 s, with a stray heavy particle
    # 0.2 m ahead of it (which the solver's third-foremost particle would ignore too)
    t = np.arange(0.0, 5.5, 0.1)
    snaps = [_nose(0.05 + 0.15 * tk, stray=0.25 + 0.15 * tk) for tk in t]
    series = {"t": t, "front_heavy": 0.05 + 0.15 * t}
    run = FakeRun(META, series, snaps)
    run.snapshot_times = lambda: t
    fc = front_speed_contour(run)
    assert abs(fc["U"] - 0.15) < 0.003 and abs(fc["particle_U"] - 0.15) < 1e-9
    assert abs(fc["relative_difference"]) < 0.02


def test_current_depth_of_a_known_layer():
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 2.0, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    # heavy: the lock behind the gate emptied to a layer 0.07 m thick reaching x = 1.8 m
    heavy = (xx < 1.8) & (yy < 0.07)
    snap0 = snapshot(xx, yy, np.where(xx < 1.0, 1, 2))
    snap = snapshot(xx, yy, np.where(heavy, 1, 2))
    run = FakeRun(META, {}, [snap0, snap])
    assert abs(current_depth(run, snap) - 0.07) < 1e-9


def test_bottom_film_counts_the_light_row_under_the_head():
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 2.0, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    snap0 = snapshot(xx, yy, np.where(xx < 1.0, 1, 2))
    meta = dict(META, dp=dp)
    heavy = (xx < 1.8) & (yy < 0.07)
    run = FakeRun(meta, {}, [snap0])
    clean = bottom_film(run, snapshot(xx, yy, np.where(heavy, 1, 2)))
    assert clean["coverage"] == 0.0 and clean["light_below"] == 0.0 and clean["bins"] == 10
    # the bed row light under the front half of the head (the last 0.1 m, 5 of the 10 bins of 2 dp)
    film = heavy & ~((yy < dp) & (xx > 1.7))
    got = bottom_film(run, snapshot(xx, yy, np.where(film, 1, 2)))
    assert abs(got["coverage"] - 0.5) < 1e-12
    assert abs(got["light_below"] - 1.0) < 1e-12      # 2 light particles in each of 5 of the 10 bins
    # the mask: exactly the 10 light bed particles under the head, not the light fluid ahead or above
    mask = film_particles(run, snapshot(xx, yy, np.where(film, 1, 2)))
    assert np.array_equal(mask, (yy < dp) & (xx > 1.7) & (xx < 1.8))


def test_hydrostatic_deviation_zero_for_a_hydrostatic_field():
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    p = 1000.0 * 9.81 * (0.2 - yy)
    snap = snapshot(xx, yy, np.ones(len(xx)), p=p)
    dev = hydrostatic_deviation(snap, bin_width=0.04)
    assert dev["p95"] < 1e-9
    dev = hydrostatic_deviation(snapshot(xx, yy, np.ones(len(xx)), p=1.1 * p), bin_width=0.04)
    assert 0.05 < dev["p95"] < 0.11
    assert 0.03 < dev["median_cells"] < 0.1      # a 10 % excess is a field error, not noise


def test_hydrostatic_deviation_window_averages_out_an_acoustic_oscillation():
    # a hydrostatic column that breathes: the pressure is scaled by 1 +- 8 % in turn
    # between snapshots (an acoustic mode sampled at random phase); each snapshot
    # is 8 % off, the window mean is hydrostatic, and the breathing is measured
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    p = 1000.0 * 9.81 * (0.2 - yy)
    snaps = []
    for k in range(10):
        sn = snapshot(xx, yy, np.ones(len(xx)), p=p * (1.0 + 0.08 * (-1) ** k))
        sn.t = 0.05 * k
        snaps.append(sn)
    run = FakeRun(META, {}, snaps)
    run.snapshot_times = lambda: np.array([sn.t for sn in snaps])
    assert hydrostatic_deviation(snaps[3], bin_width=0.04)["median_cells"] > 0.03
    win = hydrostatic_deviation_window(run, 0.225, 0.25, bin_width=0.04)
    assert win["snapshots"] == 10
    assert win["median_cells"] < 1e-9
    assert 0.07 < win["acoustic"] < 0.09
    with pytest.raises(Exception, match="no snapshot"):
        hydrostatic_deviation_window(run, 5.0, 0.1)


def test_hydrostatic_deviation_separates_noise_from_field_error():
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    p_max = 1000.0 * 9.81 * 0.2
    noise = np.random.default_rng(1).normal(0.0, 0.05 * p_max, len(xx))   # 5 % particle noise
    excess = np.where(yy < 0.04, 0.06 * p_max, 0.0)                      # 6 % too high near the bottom
    dev = hydrostatic_deviation(snapshot(xx, yy, np.ones(len(xx)), p=1000.0 * 9.81 * (0.2 - yy) + noise + excess),
                                bin_width=0.04)
    assert dev["median"] > 0.03                   # the particles see the noise ...
    assert dev["median_cells"] < 0.015            # ... 16-particle cell means mostly do not
    assert 0.045 < dev["bottom_cells"] < 0.075    # and the bottom excess is found


def test_mixing_thickness_of_a_sharp_and_a_mixed_interface():
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    sharp = snapshot(xx, yy, np.where(yy < 0.1, 1, 2))
    assert mixing_thickness(sharp) == 0.0                       # heavy top 0.095 m < light bottom 0.105 m
    mixed = snapshot(xx, yy, np.where(yy < 0.1 + 0.03 * np.sign(np.sin(xx * 997)), 1, 2))
    assert mixing_thickness(mixed) > 0.04


def test_reference_values():
    assert abs(benjamin_froude_h(0.5) - 0.5) < 1e-12
    # the maximum-loss depth maximises Benjamin's Froude number (the property that defines it)
    phi = np.linspace(0.01, 0.99, 9801)
    best = phi[np.argmax([benjamin_froude_h(p) for p in phi])]
    assert abs(best - PHI_MAX_LOSS) < 1e-4 and abs(benjamin_froude_h(PHI_MAX_LOSS) - 0.5273) < 1e-4
    # Shin et al.'s energy-conserving theory at full depth is Benjamin's energy-conserving current
    assert abs(shin_froude_d(1.0) - benjamin_froude_h(0.5)) < 1e-12 and abs(shin_froude_d(0.5) - 0.6124) < 1e-4
    assert reference_froude_h(1.0) == (0.477, "Haertel et al. 2000 DNS, free-slip")
    assert abs(reference_froude_h(0.5)[0] - 0.5 * math.sqrt(1.5) * math.sqrt(0.5)) < 1e-12


def test_study_commands_smoke(tmp_path):
    # validate, convergence and stability on tiny cases: they run, write their reports,
    # and a second call reuses the finished runs instead of recomputing them
    import json
    import time
    from pysph_wrap.study import convergence, stability, validate
    rep = validate(tmp_path / "v", nx=60, settle_steps=30, t_end_star=2.0, threads=1, quiet=True,
                   only=["full_s091", "partial_50_s091"])
    text = rep.read_text()
    assert "full_s091: F_H" in text and "partial_50_s091: front at t* = 2.55" in text
    for fig in ("fig_accuracy_cost", "fig_current_depth", "fig_pressure_full_s091", "fig_froude_vs_depth"):
        assert (tmp_path / "v" / f"{fig}.png").exists(), fig
    mtime = (tmp_path / "v" / "runs" / "full_s091" / "meta.json").stat().st_mtime
    time.sleep(0.05)
    validate(tmp_path / "v", nx=60, settle_steps=30, t_end_star=2.0, threads=1, quiet=True, only=["full_s091"])
    assert (tmp_path / "v" / "runs" / "full_s091" / "meta.json").stat().st_mtime == mtime
    rep = convergence(tmp_path / "c", nx=(60, 80), pairs=("s091",), settle_steps=30, t_end_star=2.0, threads=1,
                      quiet=True, forms=("paper", "multiphase"), c_factors=(None, 5.0))
    text = rep.read_text()
    assert text.count("| 0.910 | paper | 10 (default) |") == 2 and text.count("| 0.910 | multiphase |") == 4
    assert text.count("| 0.910 | paper | 5 |") == 2
    assert "c_factor = 5" in (tmp_path / "c" / "runs" / "s091_60_c5" / "case.nml").read_text().replace("c_factor = 5.0",
                                                                                                   "c_factor = 5")
    assert (tmp_path / "c" / "fig_convergence.png").exists()
    assert (tmp_path / "c" / "fig_snapshots_tstar5.7.png").exists()
    assert "multiphase" in (tmp_path / "c" / "runs" / "s091_60_multiphase" / "case.nml").read_text()
    rep = convergence(tmp_path / "cp", nx=(60, 80, 100), pairs=("s091",), settle_steps=30, t_end_star=2.0,
                      threads=1, quiet=True, d_over_h=0.5)
    text = rep.read_text()
    assert "partial depth, D/H = 0.5" in text and text.count("| 0.910 | paper | 10 (default) |") == 3
    assert "F_D = F_inf - C n^-p through the 3 completed runs" in text
    assert (tmp_path / "cp" / "runs" / "s091_80_d50" / "meta.json").exists()
    assert (tmp_path / "cp" / "fig_speed_deficit.png").exists() and (tmp_path / "v" / "fig_speed_deficit.png").exists()
    assert (tmp_path / "v" / "fig_mixing.png").exists()
    rep = stability(tmp_path / "s", nx=(20,), pairs=("s091",), t_end=0.2, settle_steps=30, threads=1, quiet=True,
                    forms=("paper", "multiphase"))
    text = rep.read_text()
    assert "onset" in text and (tmp_path / "s" / "fig_stability.png").exists()
    assert (tmp_path / "s" / "fig_stability_snapshots.png").exists()
    assert "| 0.910 | paper | 20x10 |" in text and "| 0.910 | multiphase | 20x10 |" in text
    assert json.loads((tmp_path / "v" / "results.json").read_text())["full_s091"]["nx"] == 60


def test_resolution_extrapolation_recovers_the_limit_and_order():
    from pysph_wrap.analysis import resolution_extrapolation
    n = np.array([20, 30, 40, 60, 80])
    f = 0.48 - 3.0 * n ** -1.5
    free = resolution_extrapolation(n, f)
    assert abs(free["p"] - 1.5) < 0.011 and abs(free["F_inf"] - 0.48) < 2e-3 and free["rms"] < 1e-4
    assert not free["p_at_edge"]
    assert resolution_extrapolation(n, 0.5 - 0.3 * np.log(n) / n ** 0.05)["p_at_edge"]   # no power law fits
    first = resolution_extrapolation(n, 0.48 - 2.0 / n, order=1)
    assert abs(first["F_inf"] - 0.48) < 1e-12 and first["F_inf_err"] < 1e-12
    # noise gives a standard error that covers the truth at about its size
    noisy = resolution_extrapolation(n, 0.48 - 2.0 / n + np.array([0.01, -0.01, 0.01, -0.01, 0.01]), order=1)
    assert noisy["F_inf_err"] > 0.003 and abs(noisy["F_inf"] - 0.48) < 3 * noisy["F_inf_err"]
    from pysph_wrap.errors import SPHError
    with pytest.raises(SPHError):
        resolution_extrapolation([20, 30, 40], [0.3, 0.35, 0.38])     # free order needs 4 points


def test_interface_displacement_of_known_interfaces():
    # a flat interface at 0.1 m, then the same with 20 heavy particles stuck up the side
    # wall (settling's wall climbing), then a tilted interface with a known RMS change
    from pysph_wrap.study import interface_displacement
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    flat = snapshot(xx, yy, np.where(yy < 0.1, 1, 2))
    climb = np.where((yy < 0.1) | ((xx < 0.01) & (yy < 0.12)) | ((xx > 0.39) & (yy < 0.18)), 1, 2)
    tilt_y = 0.1 + 0.2 * (xx - 0.2) * 0.25        # +-0.01 m at the walls
    tilt = snapshot(xx, yy, np.where(yy < tilt_y, 1, 2))
    meta = dict(META, tank_length=0.4, dp=dp)
    run = FakeRun(meta, {}, [flat, snapshot(xx, yy, climb), tilt])
    t, d, wrong = interface_displacement(run, dp)
    assert d[0] == 0.0 and wrong[0] == 0.0
    assert d[1] == 0.0 and wrong[1] == 0.0        # the climbers sit in the 4 dp next to the walls
    # the tilted interface: heights on a 1 dp lattice, so the exact RMS is that of the rounded line
    x0, x1 = 4 * dp, 0.4 - 4 * dp
    centres = np.arange(0.005, 0.4, dp)
    inside = centres[(centres > x0) & (centres < x1)]
    heights = np.array([np.sum(np.arange(0.005, 0.2, dp) < 0.1 + 0.05 * (c - 0.2)) * dp for c in inside])
    pairs = heights.reshape(-1, 2).mean(axis=1)   # bins of 2 dp
    assert abs(d[2] - np.sqrt(np.mean((pairs - 0.1) ** 2))) < 1e-12


def test_mixing_series_follows_a_widening_band():
    # three snapshots 0.25 s apart: a sharp interface, then light fingers 2 and 4 rows deep in one
    # column of every 3 (one per x bin of 2 h = 3 dp): band = (rows - 1) dp
    from pysph_wrap.analysis import mixing_series
    dp = 0.01
    xx, yy = np.meshgrid(np.arange(0.005, 0.4, dp), np.arange(0.005, 0.2, dp))
    xx, yy = xx.ravel(), yy.ravel()
    snaps = []
    for k, depth in enumerate((0, 2, 4)):
        ph = np.where(yy < 0.1, 1, 2)
        ph[(yy < 0.1) & (yy > 0.1 - depth * dp - 1e-9) & (np.floor(xx / dp) % 3 == 0)] = 2
        s = snapshot(xx, yy, ph)
        s.t = 0.25 * k
        snaps.append(s)
    run = FakeRun(dict(META, dp=dp), {}, snaps)
    run.snapshot_times = lambda: np.array([s.t for s in snaps])
    t, band = mixing_series(run)
    assert np.allclose(t, [0.0, 0.25, 0.5]) and band[0] == 0.0
    assert abs(band[1] - 0.01) < 1e-12 and abs(band[2] - 0.03) < 1e-12
