"""Tait EOS (eq. 12) with one B shared by both phases."""
import numpy as np


def test_shared_b_and_sound_speed_ratio(api):
    c_ref, rho_h, rho_l = 19.8, 1000.0, 910.0
    rho = np.array([rho_l])
    _, _, c_l, b_l = api.tait_values(rho, rho_l, c_ref, rho_h)
    _, _, c_h, b_h = api.tait_values(np.array([rho_h]), rho_h, c_ref, rho_h)
    assert b_l == b_h
    assert abs(b_h - c_ref ** 2 * rho_h / 7) < 1e-9 * b_h
    assert abs(c_h - c_ref) < 1e-12 * c_ref
    assert abs(c_l / c_h - np.sqrt(rho_h / rho_l)) < 1e-14


def test_inverse_consistency_and_zero_at_rho0(api):
    rho = np.linspace(900.0, 1100.0, 101)
    p, rho_back, _, b = api.tait_values(rho, 1000.0, 20.0, 1000.0)
    assert np.max(np.abs(rho_back - rho)) < 1e-10
    p0, _, _, _ = api.tait_values(np.array([1000.0]), 1000.0, 20.0, 1000.0)
    assert p0[0] == 0.0
    assert np.all(np.diff(p) > 0)
    # the same pressure means the same (rho/rho0) in both phases (same B)
    pl, _, _, _ = api.tait_values(np.array([910.0 * 1.01]), 910.0, 20.0, 1000.0)
    ph, _, _, _ = api.tait_values(np.array([1000.0 * 1.01]), 1000.0, 20.0, 1000.0)
    assert abs(pl[0] - ph[0]) < 1e-9 * ph[0]
