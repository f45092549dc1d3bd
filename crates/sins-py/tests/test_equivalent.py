"""sinsrot.equivalent: the paper's eqs. (2)-(12) over NumPy arrays, and their period integrals.

Tolerance: the periodic trapezoid rule with n points is exact for trigonometric polynomials
of degree < n in θ; the integrands here have degree 1, so the only error is rounding,
about n·ε·T·max|f| ≈ 1.4e-14 relative for n = 64: 1e-12 leaves a margin of ~70.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sinsrot
from sinsrot import equivalent as eq

DEG = math.pi / 180.0
DPH = DEG / 3600.0  # 1 °/h in rad/s
OMEGA = 6.0 * DEG  # 6 °/s, rad/s
T = 2.0 * math.pi / OMEGA
TILT_GS = np.array([1.2, 1.3, 1.5]) * DEG
TILT_SF = np.array([0.4, -0.7, 0.9]) * DEG
# Gyro errors of the two grades of §3.2, with different signs so that no term cancels.
D_GX, D_GY, D_FZ = 0.1 * DPH, -1.0 * DPH, 0.3 * DPH
N = 64
REL = 1e-12


def trapezoid_over_period(f, phase=0.37):
    """∫₀ᵀ f(φ₀ + Ωt) dt by the periodic trapezoid rule (n equally spaced nodes)."""
    t = np.arange(N) * (T / N)
    return f(phase + OMEGA * t).sum(axis=0) * (T / N)


def close(a, b, scale):
    np.testing.assert_allclose(a, b, rtol=0, atol=REL * scale)


def test_case1_period_integral_is_the_trapezoid_of_case1():
    exact = eq.case1_period(D_GX, D_GY, D_FZ, TILT_GS, OMEGA)
    trap = trapezoid_over_period(lambda th: eq.case1(D_GX, D_GY, D_FZ, th, TILT_GS))
    close(trap, exact, T * abs(D_GY))
    assert exact[0] == 0.0 and exact[1] == 0.0 and exact[2] != 0.0
    # A negative rate and a mounting C_f^b: the same statement.
    c = np.array(
        [
            [math.cos(0.01), -math.sin(0.01), 0.0],
            [math.sin(0.01), math.cos(0.01), 0.0],
            [0.0, 0.0, 1.0],
        ]
    )
    exact = eq.case1_period(D_GX, D_GY, D_FZ, TILT_GS, -OMEGA, c_f_b=c)
    trap = trapezoid_over_period(lambda th: eq.case1(D_GX, D_GY, D_FZ, th, TILT_GS, c_f_b=c))
    close(trap, exact, T * abs(D_GY))


def test_case2_period_integral_has_no_x_y():
    trap = trapezoid_over_period(lambda th: eq.case2(D_GX, D_GY, D_FZ, th, TILT_SF))
    exact = eq.case2_period(D_FZ, OMEGA)
    close(trap[:2], 0.0, T * abs(D_GY))
    close(trap, exact, T * abs(D_GY))
    np.testing.assert_array_equal(eq.case2_period_linear(D_FZ, OMEGA), [0.0, 0.0, D_FZ * T])


def test_linearizations_are_within_their_bound():
    th = np.linspace(0.0, 2.0 * math.pi, 361)
    for exact, linear, tilt in (
        (eq.case1, eq.case1_linear, TILT_GS),
        (eq.case2, eq.case2_linear, TILT_SF),
    ):
        bound = eq.linearization_bound(tilt, D_GX, D_GY)
        diff = np.linalg.norm(
            exact(D_GX, D_GY, D_FZ, th, tilt) - linear(D_GX, D_GY, D_FZ, th, tilt), axis=1
        )
        assert diff.max() <= bound
    # Eq. (9) against the exact integral: within T times the bound.
    d = eq.case1_period_linear(D_GX, D_GY, D_FZ, TILT_GS, OMEGA) - eq.case1_period(
        D_GX, D_GY, D_FZ, TILT_GS, OMEGA
    )
    assert np.linalg.norm(d) <= T * eq.linearization_bound(TILT_GS, D_GX, D_GY)


def test_coincident_frames():
    th = np.linspace(0.0, 2.0 * math.pi, 9)
    m = eq.modified_gyro(D_GX, D_GY, D_FZ, th)
    np.testing.assert_allclose(m[:, 0], D_GX * np.cos(th) - D_GY * np.sin(th), rtol=0, atol=1e-20)
    np.testing.assert_array_equal(m[:, 2], D_FZ)
    # Eq. (2): δΩ adds to z in the traditional structure.
    t = eq.traditional_gyro([D_GX, D_GY, D_FZ], 1e-6, th)
    np.testing.assert_array_equal(t[:, 2], D_FZ + 1e-6)
    np.testing.assert_array_equal(eq.traditional_accel([1e-3, 0, 2e-3], th)[:, 2], 2e-3)
    np.testing.assert_array_equal(
        eq.modified_accel(1e-3, 0, 2e-3, th), eq.modified_gyro(1e-3, 0, 2e-3, th)
    )
    # With zero tilts, case 1 is eq. (4).
    np.testing.assert_allclose(eq.case1(D_GX, D_GY, D_FZ, th, [0, 0, 0]), m, rtol=0, atol=1e-22)


def test_general_model():
    th = np.linspace(-1.0, 7.0, 50)
    zeros = [0.0, 0.0, 0.0]
    err = [D_GX, D_GY, D_FZ]
    g = eq.general("modified", TILT_GS, zeros, err, 0.0, th)
    np.testing.assert_allclose(
        g, eq.case1(D_GX, D_GY, D_FZ, th, TILT_GS), rtol=0, atol=1e-12 * abs(D_GY)
    )
    g = eq.general("modified", zeros, TILT_SF, err, 0.0, th)
    np.testing.assert_allclose(
        g, eq.case2(D_GX, D_GY, D_FZ, th, TILT_SF), rtol=0, atol=1e-12 * abs(D_GY)
    )
    # Period integral = T·mean = trapezoid of the model, both structures, both tilts, a mounting.
    for structure in ("modified", "traditional"):
        args = (structure, TILT_GS, TILT_SF, err, 2e-7)
        mount = [0.01, -0.02, 0.03]
        mean, cos_c, sin_c = eq.general_terms(*args, fixed_to_body=mount)
        exact = eq.general_period(*args, OMEGA, fixed_to_body=mount)
        close(exact, T * mean, T * abs(D_GY))
        trap = trapezoid_over_period(lambda x, a=args, m=mount: eq.general(*a, x, fixed_to_body=m))
        close(trap, exact, T * abs(D_GY))
        np.testing.assert_allclose(
            eq.general(*args, th, fixed_to_body=mount),
            mean + np.cos(th)[:, None] * cos_c + np.sin(th)[:, None] * sin_c,
            rtol=0,
            atol=1e-12 * abs(D_GY),
        )
    with pytest.raises(ValueError, match="structure"):
        eq.general("sideways", zeros, zeros, err, 0.0, th)


def test_shapes_and_errors():
    assert eq.case1(D_GX, D_GY, D_FZ, 0.5, TILT_GS).shape == (3,)
    assert eq.case1(D_GX, D_GY, D_FZ, np.zeros((4, 5)), TILT_GS).shape == (4, 5, 3)
    assert eq.case1(D_GX, D_GY, D_FZ, [0.0, 1.0], TILT_GS).shape == (2, 3)
    assert eq.case1(D_GX, D_GY, D_FZ, np.arange(10.0)[::3], TILT_GS).shape == (4, 3)
    assert eq.case1(D_GX, D_GY, D_FZ, np.array([], dtype=float), TILT_GS).shape == (0, 3)
    assert eq.rotation_period(-OMEGA) == pytest.approx(T, rel=1e-15)
    for f in (
        lambda: eq.rotation_period(0.0),
        lambda: eq.case1_period(1, 1, 1, TILT_GS, 0.0),
        lambda: eq.case2_period(1.0, float("nan")),
    ):
        with pytest.raises(ValueError, match="non-zero, finite table rate"):
            f()
    with pytest.raises(ValueError, match="three numbers"):
        eq.case1(D_GX, D_GY, D_FZ, 0.0, [1.0, 2.0])
    with pytest.raises(ValueError, match="3×3"):
        eq.case1(D_GX, D_GY, D_FZ, 0.0, TILT_GS, c_f_b=np.eye(2))


def test_arguments_are_checked_once_naming_them():
    # Anything numpy.asarray takes, in any shape: lists, tuples, int arrays, strided views.
    a = eq.case1(
        D_GX, D_GY, D_FZ, np.arange(6).reshape(2, 3)[:, ::2], (1, 2, 3), np.eye(3, dtype=int)
    )
    b = eq.case1(D_GX, D_GY, D_FZ, [[0.0, 2.0], [3.0, 5.0]], [1.0, 2.0, 3.0])
    assert a.shape == (2, 2, 3) and np.array_equal(a, b)
    with pytest.raises(ValueError, match=r"^tilt_gs: expected three numbers, got shape \(2,\)$"):
        eq.case1(D_GX, D_GY, D_FZ, 0.0, [1.0, 2.0])
    with pytest.raises(ValueError, match=r"^err: expected three numbers, got shape \(3, 1\)$"):
        eq.general("modified", TILT_GS, TILT_SF, [[1.0], [2.0], [3.0]], 0.0, 0.0)
    with pytest.raises(ValueError, match=r"^c_f_b: expected a 3×3 matrix, got shape \(2, 2\)$"):
        eq.case2_period(1.0, OMEGA, c_f_b=np.eye(2))
    with pytest.raises(ValueError, match=r"^omega_t: could not convert string to float"):
        eq.modified_gyro(D_GX, D_GY, D_FZ, "abc")
    with pytest.raises(TypeError, match="d_gx"):
        eq.modified_gyro("abc", D_GY, D_FZ, 0.0)
    with pytest.raises(TypeError, match="df_gy"):
        eq.modified_accel(1.0, None, 1.0, 0.0)
    with pytest.raises(TypeError, match=r"^structure: expected a word \(str\), got 1$"):
        eq.general(1, TILT_GS, TILT_SF, [1.0, 2.0, 3.0], 0.0, 0.0)
    # The structure is read as the scenario reader reads turntable.structure.
    with pytest.raises(sinsrot.ScenarioError) as e:
        eq.general_period("sideways", TILT_GS, TILT_SF, [1.0, 2.0, 3.0], 0.0, OMEGA)
    with pytest.raises(sinsrot.ScenarioError) as direct:
        sinsrot.Scenario.shipped("static").with_overrides({"turntable.structure": "sideways"})
    assert str(e.value) == str(direct.value) and e.value.key == "turntable.structure"


def test_scheme_cycle_integrals_say_what_each_scheme_cancels():
    # A constant bias: a dual-axis cycle leaves nothing, a single axis its spin axis. The
    # integrals are exact (closed form, or Gauss-Legendre to 1e-14 on the ramps): 1e-12.
    for scheme in ["8-position", "16-position", "16-position-improved"]:
        for accel in [None, 2.0]:
            m = eq.scheme_cycle_mean(scheme, max_accel_dps2=accel)
            assert m.shape == (3, 3)
            assert np.abs(m).max() < 1e-12, (scheme, accel, m)
    for scheme in ["4-stage", "reciprocating", "indexed"]:
        m = eq.scheme_cycle_mean(scheme)
        np.testing.assert_allclose(m, np.diag([0.0, 0.0, 1.0]), atol=1e-12)
    # Scale factors k: `indexed` (180° steps at 6 °/s, no dwell) turns one way, so the z
    # scale factor leaves k·Ω along z; the reversing 4-stage leaves nothing.
    k = 20e-6
    dk = np.diag([k, k, k])
    w = 6.0 * math.pi / 180.0
    np.testing.assert_allclose(
        eq.scheme_cycle_scale_misalignment("indexed", dk), [0.0, 0.0, k * w], atol=1e-18
    )
    assert np.abs(eq.scheme_cycle_scale_misalignment("4-stage", dk)).max() < 1e-18
    with pytest.raises(ValueError, match="scheme: .*9-position.*16-position-improved"):
        eq.scheme_cycle_mean("9-position")
    with pytest.raises(
        ValueError, match=r"max_accel_dps2: -1 is not allowed: expected .*\(0, 1000\]"
    ):
        eq.scheme_cycle_mean("4-stage", max_accel_dps2=-1.0)
    with pytest.raises(ValueError, match="dual-continuous"):
        eq.scheme_cycle_mean("dual-continuous")
