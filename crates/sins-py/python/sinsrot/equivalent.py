"""The paper's equivalent-error model (Zhang, Lai, Liu, Lü 2011, eqs. 2-12), vectorized.

Constant sensor errors carried into the body frame b through the turntable geometry, as
functions of the table angle θ = Ωt. These wrap ``sins_core::equivalent`` (the same code
the simulator's tests check): each time-dependent function takes θ as a scalar or an array
of any shape and returns an array of shape ``θ.shape + (3,)`` (``(N, 3)`` for N angles),
the x, y, z components in b; the one-period integrals return shape ``(3,)``.

Units are SI throughout:

- angles (θ = Ωt, tilts α β γ and a b c, mountings): rad; the table rate Ω: rad/s, either
  sign; time: s;
- gyro errors δω: rad/s (their integrals: rad); for the accelerometer counterparts pass δf
  in m/s² (integrals: m/s), the matrices are the same.

Frames: g sensor frame (rotating layer), s rotating layer, r bearing frame, f fixed layer, b
body. ``tilt_gs`` = [α, β, γ] is the g-s misalignment of eq. (6), ``tilt_sf`` = [a, b, c]
the s-f misalignment of eq. (10), ``c_f_b`` the 3×3 matrix C_f^b (None: identity, the
paper's assumption), ``fixed_to_body`` = [x, y, z] the fixed layer's mounting angles, with
C_f^b = R_z(z)·R_x(x)·R_y(y).

Arguments: angles and matrices are anything ``numpy.asarray`` takes; a vector that is not
three numbers, or a matrix that is not 3×3, is a ``ValueError`` naming the argument, a
scalar that is not a number a ``TypeError`` naming it.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

__all__ = [
    "traditional_gyro",
    "traditional_accel",
    "modified_gyro",
    "modified_accel",
    "case1",
    "case1_linear",
    "case1_period",
    "case1_period_linear",
    "case2",
    "case2_linear",
    "case2_period",
    "case2_period_linear",
    "general",
    "general_terms",
    "general_period",
    "rotation_period",
    "linearization_bound",
    "scheme_cycle_mean",
    "scheme_cycle_scale_misalignment",
]

ArrayLike = Union[float, Sequence[float], np.ndarray]
Vec3 = Union[Sequence[float], np.ndarray]


# --- Coincident frames: eqs. (2)-(5) ---------------------------------------------------------


def traditional_gyro(dw_s: Vec3, d_omega: float, omega_t: ArrayLike) -> np.ndarray:
    """Eq. (2), traditional structure, coincident frames.

    δω^b = C_s^b(Ωt) [δω_sx, δω_sy, δω_sz + δΩ]ᵀ.

    Args:
        dw_s: [δω_sx, δω_sy, δω_sz], rad/s: the three gyros, all on the rotating layer.
        d_omega: δΩ, the table-rate error, rad/s.
        omega_t: table angle Ωt, rad (scalar or array).

    Returns:
        δω^b, rad/s, shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_traditional_gyro(dw_s, d_omega, omega_t)


def traditional_accel(df_s: Vec3, omega_t: ArrayLike) -> np.ndarray:
    """Eq. (3), traditional structure accelerometers: δf^b = C_s^b(Ωt) δf^s.

    Args:
        df_s: [δf_sx, δf_sy, δf_sz], m/s².
        omega_t: table angle Ωt, rad.

    Returns:
        δf^b, m/s², shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_traditional_accel(df_s, omega_t)


def modified_gyro(d_gx: float, d_gy: float, d_fz: float, omega_t: ArrayLike) -> np.ndarray:
    """Eq. (4), modified structure, coincident frames.

    δω^b = [δω_gx cos Ωt − δω_gy sin Ωt, δω_gx sin Ωt + δω_gy cos Ωt, δω_fz]: the x, y
    gyros rotate, the z gyro sits on the fixed layer, so δΩ does not enter.

    Args:
        d_gx, d_gy: errors of the rotating x, y gyros, rad/s.
        d_fz: error of the fixed-layer z gyro, rad/s.
        omega_t: table angle Ωt, rad.

    Returns:
        δω^b, rad/s, shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_modified_gyro(d_gx, d_gy, d_fz, omega_t)


def modified_accel(df_gx: float, df_gy: float, df_fz: float, omega_t: ArrayLike) -> np.ndarray:
    """Eq. (5), modified structure accelerometers (the form of eq. 4), m/s².

    Args:
        df_gx, df_gy: errors of the rotating x, y accelerometers, m/s².
        df_fz: error of the fixed-layer z accelerometer, m/s².
        omega_t: table angle Ωt, rad.

    Returns:
        δf^b, m/s², shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_modified_accel(df_gx, df_gy, df_fz, omega_t)


# --- Case 1: g tilted against s by α, β, γ (eqs. 6-9) ------------------------------------------


def case1(
    d_gx: float,
    d_gy: float,
    d_fz: float,
    omega_t: ArrayLike,
    tilt_gs: Vec3,
    c_f_b: Optional[Any] = None,
) -> np.ndarray:
    """Eq. (7), exact: δω^b = C_f^b (R_z(Ωt) C_g^s(α, β, γ) [δω_gx, δω_gy, 0]ᵀ + [0, 0, δω_fz]ᵀ).

    Args:
        d_gx, d_gy: errors of the rotating-layer x, y sensors along the g axes, rad/s (m/s²).
        d_fz: error of the fixed-layer z sensor, rad/s (m/s²).
        omega_t: table angle Ωt, rad.
        tilt_gs: [α, β, γ], rad (C_g^s as printed in eq. 6).
        c_f_b: C_f^b (3×3), None for the identity.

    Returns:
        δω^b, rad/s (m/s²), shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_case1(d_gx, d_gy, d_fz, omega_t, tilt_gs, c_f_b)


def case1_linear(
    d_gx: float, d_gy: float, d_fz: float, omega_t: ArrayLike, tilt_gs: Vec3
) -> np.ndarray:
    """Eq. (8), the paper's linearization of eq. (7) (C_f^b = I), exactly as printed.

    [δω_gx (cos Ωt + γ sin Ωt) + δω_gy (γ cos Ωt − sin Ωt),
    δω_gx (sin Ωt − γ cos Ωt) + δω_gy (γ sin Ωt + cos Ωt),
    α δω_gx − β δω_gy + δω_fz]; its error is at most :func:`linearization_bound`.

    Args and units as :func:`case1`.
    """
    return _core.eq_case1_linear(d_gx, d_gy, d_fz, omega_t, tilt_gs)


def case1_period(
    d_gx: float,
    d_gy: float,
    d_fz: float,
    tilt_gs: Vec3,
    omega: float,
    c_f_b: Optional[Any] = None,
) -> np.ndarray:
    """The exact one-period integral of eq. (7), the exact counterpart of eq. (9).

    ∫₀ᵀ δω^b dt = C_f^b [0, 0, T·((sin α cos γ + cos α sin β sin γ) δω_gx
    + (sin α sin γ − cos α sin β cos γ) δω_gy + δω_fz)]ᵀ, T = 2π/|Ω|: the x, y parts
    average out over a full turn, whatever the start phase and the sign of Ω.

    Args:
        d_gx, d_gy, d_fz, tilt_gs, c_f_b: as :func:`case1`.
        omega: table rate Ω, rad/s (non-zero).

    Returns:
        The integral in b, rad (m/s for accelerometer errors), shape (3,).

    Raises:
        ValueError: Ω = 0 or not finite (no period).
    """
    return _core.eq_case1_period(d_gx, d_gy, d_fz, tilt_gs, omega, c_f_b)


def case1_period_linear(
    d_gx: float, d_gy: float, d_fz: float, tilt_gs: Vec3, omega: float
) -> np.ndarray:
    """Eq. (9) as printed: [0, 0, (α δω_gx − β δω_gy + δω_fz)·T], T = 2π/|Ω|.

    Args as :func:`case1_period` (no C_f^b); returns rad (m/s), shape (3,).

    Raises:
        ValueError: Ω = 0 or not finite.
    """
    return _core.eq_case1_period_linear(d_gx, d_gy, d_fz, tilt_gs, omega)


# --- Case 2: s tilted against f by a, b, c (eqs. 10-12) ----------------------------------------


def case2(
    d_gx: float,
    d_gy: float,
    d_fz: float,
    omega_t: ArrayLike,
    tilt_sf: Vec3,
    c_f_b: Optional[Any] = None,
) -> np.ndarray:
    """Eq. (10), exact: δω^b = C_f^b (C(a, b, c) R_z(Ωt) [δω_gx, δω_gy, 0]ᵀ + [0, 0, δω_fz]ᵀ).

    The tilt acts after the rotation.

    Args:
        d_gx, d_gy, d_fz: as :func:`case1`, rad/s (m/s²).
        omega_t: table angle Ωt, rad.
        tilt_sf: [a, b, c], rad (the tilt matrix printed in eq. 10).
        c_f_b: C_f^b (3×3), None for the identity.

    Returns:
        δω^b, rad/s (m/s²), shape ``omega_t.shape + (3,)``.
    """
    return _core.eq_case2(d_gx, d_gy, d_fz, omega_t, tilt_sf, c_f_b)


def case2_linear(
    d_gx: float, d_gy: float, d_fz: float, omega_t: ArrayLike, tilt_sf: Vec3
) -> np.ndarray:
    """Eq. (11), the paper's linearization of eq. (10) (C_f^b = I), exactly as printed.

    Args and units as :func:`case2`; its error is at most :func:`linearization_bound`.
    """
    return _core.eq_case2_linear(d_gx, d_gy, d_fz, omega_t, tilt_sf)


def case2_period(d_fz: float, omega: float, c_f_b: Optional[Any] = None) -> np.ndarray:
    """The exact one-period integral of eq. (10): C_f^b [0, 0, δω_fz·T]ᵀ, T = 2π/|Ω|.

    A tilt after the rotation adds no drift at any order, so d_gx, d_gy and the tilts do
    not appear (the x, y integrals are exactly zero).

    Args:
        d_fz: error of the fixed-layer z sensor, rad/s (m/s²).
        omega: table rate Ω, rad/s (non-zero).
        c_f_b: C_f^b (3×3), None for the identity.

    Returns:
        The integral in b, rad (m/s), shape (3,).

    Raises:
        ValueError: Ω = 0 or not finite.
    """
    return _core.eq_case2_period(d_fz, omega, c_f_b)


def case2_period_linear(d_fz: float, omega: float) -> np.ndarray:
    """Eq. (12) as printed: [0, 0, δω_fz·T], T = 2π/|Ω|; rad (m/s), shape (3,).

    Raises:
        ValueError: Ω = 0 or not finite.
    """
    return _core.eq_case2_period_linear(d_fz, omega)


# --- The general model: both tilts, either structure -------------------------------------------


def general(
    structure: str,
    tilt_gs: Vec3,
    tilt_sf: Vec3,
    err: Vec3,
    rate_error: float,
    theta: ArrayLike,
    fixed_to_body: Vec3 = (0.0, 0.0, 0.0),
) -> np.ndarray:
    """The general exact equivalent error at table angle θ (eqs. 2, 4, 7, 10 combined).

    δ^b(θ) = C_f^b C_r^f(a, b, c) R_z(θ) C_g^s(α, β, γ) δ^g_rot + C_f^b δ^f_fixed
    + C_f^b C_r^f e_z δΩ. Modified structure: δ^g_rot = [δ_x, δ_y, 0], δ^f_fixed =
    [0, 0, δ_z], no δΩ term. Traditional: δ^g_rot = [δ_x, δ_y, δ_z], δ^f_fixed = 0, δΩ about
    the spin axis.

    Args:
        structure: "modified" or "traditional".
        tilt_gs: [α, β, γ], rad.
        tilt_sf: [a, b, c], rad.
        err: [δ_x, δ_y, δ_z] of the x, y, z sensors, rad/s (gyros) or m/s² (accelerometers).
        rate_error: δΩ, rad/s (traditional gyros only; pass 0 otherwise).
        theta: table angle θ = Ωt, rad.
        fixed_to_body: the fixed layer's mounting [x, y, z], rad.

    Returns:
        δ^b, rad/s (m/s²), shape ``theta.shape + (3,)``.

    Raises:
        ScenarioError: an unknown structure (a ``ValueError``).
    """
    return _core.eq_general(structure, tilt_gs, tilt_sf, err, rate_error, theta, fixed_to_body)


def general_terms(
    structure: str,
    tilt_gs: Vec3,
    tilt_sf: Vec3,
    err: Vec3,
    rate_error: float,
    fixed_to_body: Vec3 = (0.0, 0.0, 0.0),
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The general model as δ^b(θ) = mean + cos θ·cos_coef + sin θ·sin_coef.

    Args as :func:`general`. Returns (mean, cos_coef, sin_coef), each shape (3,) in b, in the
    unit of ``err``; T·mean is the one-period integral.
    """
    return _core.eq_general_terms(structure, tilt_gs, tilt_sf, err, rate_error, fixed_to_body)


def general_period(
    structure: str,
    tilt_gs: Vec3,
    tilt_sf: Vec3,
    err: Vec3,
    rate_error: float,
    omega: float,
    fixed_to_body: Vec3 = (0.0, 0.0, 0.0),
) -> np.ndarray:
    """The exact integral of :func:`general` over one full turn at rate Ω: T·mean.

    Args as :func:`general`, with ``omega`` = Ω in rad/s (non-zero) instead of θ. Returns rad
    (gyro) or m/s (accelerometer), shape (3,).

    Raises:
        ScenarioError: an unknown structure (a ``ValueError``).
        ValueError: Ω = 0 or not finite.
    """
    return _core.eq_general_period(
        structure, tilt_gs, tilt_sf, err, rate_error, omega, fixed_to_body
    )


def rotation_period(omega: float) -> float:
    """T = 2π/|Ω|, s, for a table rate Ω in rad/s.

    Raises:
        ValueError: Ω = 0 or not finite (no period).
    """
    return _core.eq_rotation_period(omega)


def linearization_bound(tilt: Vec3, d_gx: float, d_gy: float) -> float:
    """(s²/2)(1 + s/3)·√(d_gx² + d_gy²), s = |t₀| + |t₁| + |t₂| (rad).

    Bounds |exact − linearized| of eqs. (8) and (11) with C_f^b = I, in the unit of the
    errors (rad/s or m/s²); times T it bounds the difference of the period integrals.
    """
    return _core.eq_linearization_bound(tilt, d_gx, d_gy)


# --- What a rotation scheme cancels over a cycle ----------------------------------------------


def scheme_cycle_mean(
    scheme: str, outer_axis: str = "y", max_accel_dps2: Optional[float] = None
) -> np.ndarray:
    """(1/T)∫ C_g^f dt over one cycle of a preset scheme, shape (3, 3), dimensionless.

    The nominal chain C_g^f = R_o(θ_o)·R_z(θ_i) (outer axis along f's ``outer_axis``, "x" or
    "y"); times a constant bias of g it is what the bias leaves per cycle (zero for the
    dual-axis presets, diag(0, 0, 1) for the single-axis ones). ``max_accel_dps2`` (°/s²)
    ramps every turn; None is a step in rate.

    Raises:
        ValueError: an unknown scheme or outer axis, an acceleration outside (0, 1000] °/s²
            (the message names the argument and what is allowed), or a scheme that never
            repeats (``dual-continuous``).
    """
    return _core.eq_scheme_cycle_mean(scheme, outer_axis, max_accel_dps2)


def scheme_cycle_scale_misalignment(
    scheme: str,
    delta_k: Any,
    outer_axis: str = "y",
    max_accel_dps2: Optional[float] = None,
) -> np.ndarray:
    """(1/T)∫ C_g^f δK ω_fg^g dt over one cycle of a preset scheme, shape (3,), rad/s in f.

    What scale-factor (diagonal of ``delta_k``, dimensionless) and axis-misalignment errors
    (off-diagonal, rad) of the gyro triad on g leave per cycle of the table's own rate
    ω_fg^g; the other arguments as :func:`scheme_cycle_mean`.
    """
    return _core.eq_scheme_cycle_scale_misalignment(scheme, delta_k, outer_axis, max_accel_dps2)
