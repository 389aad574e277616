"""Kernel properties: normalisation and moments by exact quadrature, compact
support, the analytic gradient against finite differences, the boundary
kernel's scaling (eqs. 5 and 10)."""
import numpy as np


def radial_quadrature(npts=12):
    # Gauss-Legendre on q in [0, 2]: exact for the polynomial W(q) q (degree 6)
    g, w = np.polynomial.legendre.leggauss(npts)
    return 1.0 + g, w


def test_wendland_c2_normalisation_2d(api):
    for h in (0.01, 0.015, 1.0):
        q, wq = radial_quadrature()
        w, _ = api.kernel_values(q, h)
        integral = np.sum(wq * w * 2.0 * np.pi * q * h * h)   # int W dA = int W 2 pi r dr
        assert abs(integral - 1.0) < 1e-10


def test_wendland_c2_moments_2d(api):
    h = 0.015
    q, wq = radial_quadrature()
    w, _ = api.kernel_values(q, h)
    nth = 64                       # trapezoid in angle: exact for cos, sin
    th = 2 * np.pi * np.arange(nth) / nth
    r = q * h
    for f in (np.cos, np.sin):     # first moments int x W dA and int y W dA
        m1 = np.sum(wq * w * r * r * h) * np.sum(f(th)) * (2 * np.pi / nth)
        assert abs(m1) < 1e-10 * h
    # second moment int r^2 W dA against the exact 2 pi alpha h^4 int q^3 (2-q)^4 (1+2q) dq
    m2 = np.sum(wq * w * 2 * np.pi * r ** 3 * h)
    qq = np.polynomial.Polynomial([2, -1]) ** 4 * np.polynomial.Polynomial([1, 2]) * np.polynomial.Polynomial([0, 0, 0, 1])
    exact = 2 * np.pi * 7 / (64 * np.pi) * h * h * (qq.integ()(2.0) - qq.integ()(0.0))
    assert abs(m2 - exact) < 1e-12


def test_wendland_c2_compact_support_and_values(api):
    h = 0.02
    w, dw = api.kernel_values(np.array([2.0, 2.5, 10.0, 2.0 - 1e-9]), h)
    assert w[0] == 0 and w[1] == 0 and w[2] == 0 and dw[0] == 0 and dw[1] == 0
    assert 0 < w[3] < 1e-30
    w0, _ = api.kernel_values(np.array([0.0]), h)
    assert abs(w0[0] - 7.0 / (4.0 * np.pi * h * h)) < 1e-10 / h ** 2   # W(0) = 7/(64 pi h^2) * 16


def test_wendland_c2_gradient_matches_finite_difference(api):
    h = 0.015
    q = np.linspace(0.01, 1.99, 199)
    _, dw = api.kernel_values(q, h)
    eps = 1e-6
    wp, _ = api.kernel_values(q + eps, h)
    wm, _ = api.kernel_values(q - eps, h)
    fd = (wp - wm) / (2 * eps * h)
    assert np.max(np.abs(fd - dw)) < 1e-6 * np.max(np.abs(dw))
    assert np.all(dw < 0)


def test_boundary_kernel_scaling(api):
    # Phi(0) = phi0 (MK2009: 1.77); Phi is zero from q = 2; int_{-2}^{2} Phi dq = phi0/32 * 128/3
    phi = api.boundary_kernel_values(np.array([0.0, 2.0, 3.0]), 1.77)
    assert abs(phi[0] - 1.77) < 1e-14 and phi[1] == 0 and phi[2] == 0
    g, wq = np.polynomial.legendre.leggauss(10)
    q = 1.0 + g
    val = 2 * np.sum(wq * api.boundary_kernel_values(q, 1.77))
    assert abs(val - 1.77 / 32 * 128 / 3) < 1e-12
    # the published values (REFERENCES.md 1.2)
    phi = api.boundary_kernel_values(np.array([1 / 3, 2 / 3, 1.0]), 1.77)
    assert np.allclose(phi, [1.462, 0.829, 0.304], atol=6e-4)


def test_pair_kernel_is_the_same_kernel(api):
    # the pair loops use wendland_c2_pair; it must equal wendland_c2 and its derivative
    q = np.linspace(0.0, 2.5, 251)
    w, dw = api.kernel_values(q, 0.015)
    wp, dwp = api.kernel_pair_values(q, 0.015)
    assert np.allclose(wp, w, rtol=1e-14, atol=0) and np.allclose(dwp, dw, rtol=1e-14, atol=0)
