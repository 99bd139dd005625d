"""Clamped cubic B-spline basis: exactness on cubics, derivatives, quadrature."""

import numpy as np
import pytest

from predyn.predict.bspline import ClampedBSpline


@pytest.mark.parametrize("m", [4, 7, 12])
def test_partition_of_unity_and_end_interpolation(m):
    b = ClampedBSpline(m)
    u = np.linspace(0, 1, 57)
    np.testing.assert_allclose(b.basis(u).sum(axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(b.basis(u, 1).sum(axis=1), 0.0, atol=1e-12)
    n = b.basis([0.0, 1.0])
    np.testing.assert_allclose(n[0], np.eye(m)[0], atol=1e-14)
    np.testing.assert_allclose(n[1], np.eye(m)[-1], atol=1e-14)


def test_cubic_polynomial_reproduced_with_exact_derivatives():
    # a cubic lies in the spline space: the least-squares fit is exact, and so are q', q''
    b = ClampedBSpline(9)
    poly = np.polynomial.Polynomial([0.3, -1.2, 2.5, -0.7])
    u_fit = np.linspace(0, 1, 40)
    P = b.fit(u_fit, poly(u_fit)[None, :])
    u = np.linspace(0, 1, 23)
    for k, p in enumerate([poly, poly.deriv(1), poly.deriv(2)]):
        np.testing.assert_allclose((P @ b.basis(u, k).T).ravel(), p(u), atol=1e-11)


def test_derivative_basis_matches_finite_differences():
    b = ClampedBSpline(10)
    rng = np.random.default_rng(3)
    P = rng.normal(size=(1, 10))
    u = np.linspace(0.02, 0.98, 31)
    h = 1e-6
    for k in (1, 2):
        fd = (P @ (b.basis(u + h, k - 1) - b.basis(u - h, k - 1)).T) / (2 * h)
        np.testing.assert_allclose(P @ b.basis(u, k).T, fd, rtol=1e-6, atol=1e-5)


def test_gauss_quadrature_exact_for_degree_2n_minus_1_per_interval():
    b = ClampedBSpline(8)
    u, w = b.gauss_grid(3)  # exact for degree 5 on each interval
    assert abs(w.sum() - 1.0) < 1e-14
    poly = np.polynomial.Polynomial([1.0, -2.0, 0.5, 3.0, -1.0, 2.0])
    exact = poly.integ()(1.0) - poly.integ()(0.0)
    assert abs((w * poly(u)).sum() - exact) < 1e-13


def test_constraint_grid_contains_knots():
    b = ClampedBSpline(7)
    g = b.constraint_grid(3)
    assert len(g) == b.n_intervals * 4 + 1
    assert set(np.round(b.breakpoints, 12)) <= set(np.round(g, 12))


def test_too_few_control_points():
    with pytest.raises(ValueError, match="at least 4"):
        ClampedBSpline(3)


def test_breakpoints_at_phase_switches():
    from predyn.predict.bspline import breakpoints_at

    inner = breakpoints_at([0.36, 0.72], 9)
    assert len(inner) == 8 and 0.36 in inner and 0.72 in inner
    assert np.all(np.diff((0.0, *inner, 1.0)) > 0)
    # a spline on them: partition of unity, and clamped ends, as with uniform knots
    sp = ClampedBSpline(12, inner)
    u = np.linspace(0, 1, 57)
    np.testing.assert_allclose(sp.basis(u).sum(axis=1), 1.0, atol=1e-12)
    with pytest.raises(ValueError):
        breakpoints_at([0.2, 0.4, 0.6], 3)  # 3 intervals cannot hold 3 switches
    with pytest.raises(ValueError):
        ClampedBSpline(8, (0.5, 0.4, 0.6, 0.7))
