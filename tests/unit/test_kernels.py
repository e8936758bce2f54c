import math

import numpy as np
import pytest
from scipy import integrate

from vortexblob import kernels

NAMES = sorted(kernels.KERNELS)
NORMALISED = sorted(n for n, k in kernels.KERNELS.items() if k.normalised)


@pytest.mark.parametrize("name", NORMALISED)
@pytest.mark.parametrize("gamma", [0.3, 1.0, 2.5])
def test_normalised_in_1d_and_2d(name, gamma):
    k = kernels.get(name)
    reach = k.radius() * gamma
    points = [0.5 * gamma] if k.compact else None
    one_d = 2 * integrate.quad(lambda r: k.w(r, gamma, dim=1), 0, reach, epsabs=1e-14,
                               points=points)[0]
    two_d = integrate.quad(lambda r: 2 * math.pi * r * k.w(r, gamma, dim=2), 0, reach,
                           epsabs=1e-14, points=points)[0]
    assert one_d == pytest.approx(1.0, abs=1e-10)
    assert two_d == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("gamma", [0.5, 1.3])
def test_gaussian_second_moment_is_gamma_squared_per_axis(gamma):
    k = kernels.get("gaussian")
    reach = k.radius() * gamma
    m1 = 2 * integrate.quad(lambda r: r * r * k.w(r, gamma, dim=1), 0, reach)[0]
    m2 = integrate.quad(lambda r: 2 * math.pi * r ** 3 * k.w(r, gamma, dim=2), 0, reach)[0]
    assert m1 == pytest.approx(gamma ** 2, rel=1e-10)
    assert m2 == pytest.approx(2 * gamma ** 2, rel=1e-10)  # |x|^2 = x^2 + y^2


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dim", [1, 2])
def test_derivatives_match_finite_differences(name, dim):
    k = kernels.get(name)
    gamma = 0.7
    r = np.linspace(0.05 if not k.normalised else 0.01, 0.95 * k.radius(1e-6) * gamma, 40)
    r = r[np.abs(r / gamma - 0.5) > 1e-3]  # the spline's pieces meet at h / 2
    eps = 1e-5
    fd1 = (k.w(r + eps, gamma, dim) - k.w(r - eps, gamma, dim)) / (2 * eps)
    fd2 = (k.w(r + eps, gamma, dim) - 2 * k.w(r, gamma, dim) + k.w(r - eps, gamma, dim)) / eps ** 2
    scale = np.abs(k.w(r, gamma, dim)).max()
    assert np.abs(k.dw(r, gamma, dim) - fd1).max() < 1e-7 * np.abs(fd1).max()
    assert np.abs(k.d2w(r, gamma, dim) - fd2).max() < 1e-4 * np.abs(fd2).max()
    lap = k.d2w(r, gamma, dim) + (dim - 1) * k.dw(r, gamma, dim) / r
    assert np.allclose(k.laplacian(r, gamma, dim), lap, rtol=1e-12, atol=1e-14 * scale)


@pytest.mark.parametrize("name", NORMALISED)
@pytest.mark.parametrize("dim", [1, 2])
def test_laplacian_at_the_origin_is_d_times_w2(name, dim):
    k = kernels.get(name)
    assert k.laplacian(0.0, 0.8, dim) == pytest.approx(dim * k.d2w(0.0, 0.8, dim), rel=1e-14)
    assert k.dw(0.0, 0.8, dim) == 0.0
    assert k.laplacian(1e-7, 0.8, dim) == pytest.approx(k.laplacian(0.0, 0.8, dim), rel=1e-5)


@pytest.mark.parametrize("name", ["lucy", "optimal", "mps"])
def test_compact_kernels_vanish_beyond_their_support(name):
    k = kernels.get(name)
    r = np.array([0.8, 0.999999, 1.0, 1.5])
    assert np.all(k.w(r, 0.8) == 0.0) and np.all(k.dw(r[2:], 0.8) == 0.0)
    if name == "mps":
        assert k.w(0.4, 0.8) == pytest.approx(1.0)  # h / r - 1, unnormalised


def test_truncation_radius_bounds_the_kernel():
    k = kernels.get("gaussian")
    q = k.radius(1e-12)
    tail = max(abs(k.w(q, 1.0)), abs(k.d2w(q, 1.0)), abs(k.laplacian(q, 1.0)))
    assert tail < 1e-12 * k.w(0.0, 1.0)


def test_unknown_kernel_names_the_choices():
    with pytest.raises(KeyError, match="gaussian"):
        kernels.get("cubic")


@pytest.mark.parametrize("form", ["poly", "cos"])
@pytest.mark.parametrize("ratio", [2.0, 4.0, 8.0])
def test_c1_gaussians_are_normalised_for_any_ratio(form, ratio):
    k = kernels.gaussian_c1(form, ratio)
    h = 0.9
    one_d = 2 * integrate.quad(lambda r: k.w(r, h, dim=1), 0, h, epsabs=1e-14)[0]
    two_d = integrate.quad(lambda r: 2 * math.pi * r * k.w(r, h, dim=2), 0, h, epsabs=1e-14)[0]
    assert one_d == pytest.approx(1.0, abs=1e-10)
    assert two_d == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("ratio", [2.0, 4.0, 8.0])
def test_c1_poly_derivatives_are_those_of_eq_92(ratio):
    k = kernels.gaussian_c1("poly", ratio)
    h = 0.8
    g = h / ratio
    x = np.linspace(0.0, 0.999 * h, 57)
    alpha = k.w(0.0, h, dim=1)  # w(0) = alpha in Eq. 90a
    e = np.exp(-x ** 2 / (2 * g ** 2))
    w1 = alpha * (-(4 / h ** 2 + 1 / g ** 2) * x + (4 / h ** 4 + 2 / (g ** 2 * h ** 2)) * x ** 3
                  - x ** 5 / (g ** 2 * h ** 4)) * e
    w2 = alpha * (-(4 / h ** 2 + 1 / g ** 2)
                  + (12 / h ** 4 + 10 / (g ** 2 * h ** 2) + 1 / g ** 4) * x ** 2
                  - (9 / (g ** 2 * h ** 4) + 2 / (g ** 4 * h ** 2)) * x ** 4
                  + x ** 6 / (g ** 4 * h ** 4)) * e
    assert np.allclose(k.dw(x, h, dim=1), w1, rtol=1e-12, atol=1e-12 * np.abs(w1).max())
    assert np.allclose(k.d2w(x, h, dim=1), w2, rtol=1e-12, atol=1e-12 * np.abs(w2).max())
    # Eq. 91 by quadrature, and C1 at the edge of the support
    q = integrate.quad(lambda s: math.exp(-(h * s) ** 2 / (2 * g ** 2)) * (1 - s * s) ** 2, 0, 1)[0]
    assert alpha == pytest.approx(1.0 / (2 * h * q), rel=1e-12)
    assert abs(k.w(h * (1 - 1e-9), h, 1)) < 1e-12 and abs(k.dw(h * (1 - 1e-9), h, 1)) < 1e-8


def test_c1_gaussian_tends_to_the_gaussian_for_wide_support():
    gamma = 0.5
    k = kernels.gaussian_c1("cos", 12.0)
    r = np.linspace(0, 3 * gamma, 30)
    exact = kernels.get("gaussian").w(r, gamma, dim=1)
    assert np.abs(k.w(r, 12.0 * gamma, dim=1) - exact).max() < 0.03 * exact.max()


def test_c1_gaussian_rejects_bad_parameters():
    with pytest.raises(ValueError, match="form"):
        kernels.gaussian_c1("spline")
    with pytest.raises(ValueError, match="ratio"):
        kernels.gaussian_c1("poly", -1.0)
