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
    r = q * h
    # first moments int (x - x0) W dA, int (y - y0) W dA on a regular grid whose nodes do not
    # share the kernel's centre (off-centre, so symmetry alone does not zero them): zero to the
    # quadrature's accuracy, and the zeroth moment 1 (measured at dx = h/40: 6e-11 and 2e-12 h;
    # values perturbed by 1 % at random give 1e-4 and 1e-5 h)
    dx = h / 40
    x0, y0 = 0.37 * dx, 0.81 * dx
    g = np.arange(-2.2 * h, 2.2 * h, dx)
    X, Y = np.meshgrid(g, g)
    rr = np.hypot(X - x0, Y - y0)
    wg, _ = api.kernel_values(np.ascontiguousarray((rr / h).ravel()), h)
    wg = wg.reshape(rr.shape)
    assert abs(np.sum(wg) * dx * dx - 1.0) < 1e-10
    assert abs(np.sum((X - x0) * wg) * dx * dx) < 1e-10 * h
    assert abs(np.sum((Y - y0) * wg) * dx * dx) < 1e-10 * h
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


def test_both_kernel_entry_points_against_the_closed_form(api):
    # each of the library's two kernel routines (wendland_c2 and the pair loops' one) against
    # eq. 5 written out here: W = 7/(64 pi h^2) (2 - q)^4 (1 + 2q), dW/dr = -70/(64 pi h^3) q (2 - q)^3
    # for q < 2, else 0 (a wrong constant, power or support in either routine fails this)
    h = 0.015
    q = np.linspace(0.0, 2.5, 251)
    a = 7.0 / (64.0 * np.pi * h * h)
    w_ref = np.where(q < 2, a * (2 - q) ** 4 * (1 + 2 * q), 0.0)
    dw_ref = np.where(q < 2, -10.0 * a / h * q * (2 - q) ** 3, 0.0)
    for w, dw in (api.kernel_values(q, h), api.kernel_pair_values(q, h)):
        assert np.allclose(w, w_ref, rtol=1e-13, atol=1e-13 * a)
        assert np.allclose(dw, dw_ref, rtol=1e-13, atol=1e-13 * a / h)
