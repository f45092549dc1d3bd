//! The paper's equivalent-error functions (`sins_core::equivalent`, eqs. 2-12) mapped over
//! NumPy arrays of table angle θ = Ωt. SI units throughout: rad, rad/s (gyro errors) or m/s²
//! (accelerometer errors), s. `sinsrot.equivalent` wraps these with shapes and docstrings.

use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sins_core::equivalent as eq;
use sins_core::turntable::{Geometry, Structure};

type Mat3 = [[f64; 3]; 3];

/// Three (3,) vectors: mean, cos θ and sin θ coefficients.
type Terms<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// `f(θ)` for every θ of `theta` as an (N, 3) array.
fn map3<'py>(
    py: Python<'py>,
    theta: &PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64) -> Vector3<f64>,
) -> Bound<'py, PyArray2<f64>> {
    let view = theta.as_array();
    let mut out = Array2::<f64>::zeros((view.len(), 3));
    for (mut row, &th) in out.rows_mut().into_iter().zip(view.iter()) {
        let v = f(th);
        row[0] = v.x;
        row[1] = v.y;
        row[2] = v.z;
    }
    out.into_pyarray(py)
}

fn vec_out<'py>(py: Python<'py>, v: Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, &[v.x, v.y, v.z])
}

/// C_f^b from its rows, `None` for the identity.
fn c_f_b(rows: Option<Mat3>) -> Option<Matrix3<f64>> {
    rows.map(|r| {
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        )
    })
}

fn no_period(omega: f64) -> PyErr {
    PyValueError::new_err(format!(
        "omega = {omega} rad/s: a period needs a non-zero, finite table rate"
    ))
}

fn structure_of(word: &str) -> PyResult<Structure> {
    word.parse().map_err(|e: sins_core::words::UnknownWord| {
        PyValueError::new_err(format!(
            "structure `{word}` is not allowed: expected {}",
            e.expected()
        ))
    })
}

/// Eq. (2): traditional structure, coincident frames; (N, 3) in b, rad/s.
#[pyfunction]
pub fn eq_traditional_gyro<'py>(
    py: Python<'py>,
    dw_s: [f64; 3],
    d_omega: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| eq::traditional_gyro(dw_s, d_omega, th))
}

/// Eq. (3): traditional structure accelerometers; (N, 3) in b, m/s².
#[pyfunction]
pub fn eq_traditional_accel<'py>(
    py: Python<'py>,
    df_s: [f64; 3],
    omega_t: PyReadonlyArray1<'py, f64>,
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| eq::traditional_accel(df_s, th))
}

/// Eq. (4): modified structure gyros; (N, 3) in b, rad/s.
#[pyfunction]
pub fn eq_modified_gyro<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| eq::modified_gyro(d_gx, d_gy, d_fz, th))
}

/// Eq. (5): modified structure accelerometers; (N, 3) in b, m/s².
#[pyfunction]
pub fn eq_modified_accel<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| eq::modified_accel(d_gx, d_gy, d_fz, th))
}

/// Eq. (7), exact; (N, 3) in b.
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, omega_t, tilt_gs, c_f_b_rows = None))]
pub fn eq_case1<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
    tilt_gs: [f64; 3],
    c_f_b_rows: Option<Mat3>,
) -> Bound<'py, PyArray2<f64>> {
    let m = c_f_b(c_f_b_rows);
    map3(py, &omega_t, |th| {
        eq::case1_exact(d_gx, d_gy, d_fz, th, tilt_gs, m.as_ref())
    })
}

/// Eq. (8), the paper's linearization; (N, 3) in b.
#[pyfunction]
pub fn eq_case1_linear<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
    tilt_gs: [f64; 3],
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| {
        eq::case1_linear(d_gx, d_gy, d_fz, th, tilt_gs)
    })
}

/// Exact one-period integral of eq. (7); (3,) in b, rad (m/s for accelerometers).
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, tilt_gs, omega, c_f_b_rows = None))]
pub fn eq_case1_period<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    tilt_gs: [f64; 3],
    omega: f64,
    c_f_b_rows: Option<Mat3>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = c_f_b(c_f_b_rows);
    eq::case1_period_exact(d_gx, d_gy, d_fz, tilt_gs, omega, m.as_ref())
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// Eq. (9) as printed; (3,) in b.
#[pyfunction]
pub fn eq_case1_period_linear<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    tilt_gs: [f64; 3],
    omega: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    eq::case1_period_linear(d_gx, d_gy, d_fz, tilt_gs, omega)
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// Eq. (10), exact; (N, 3) in b.
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, omega_t, tilt_sf, c_f_b_rows = None))]
pub fn eq_case2<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
    tilt_sf: [f64; 3],
    c_f_b_rows: Option<Mat3>,
) -> Bound<'py, PyArray2<f64>> {
    let m = c_f_b(c_f_b_rows);
    map3(py, &omega_t, |th| {
        eq::case2_exact(d_gx, d_gy, d_fz, th, tilt_sf, m.as_ref())
    })
}

/// Eq. (11), the paper's linearization; (N, 3) in b.
#[pyfunction]
pub fn eq_case2_linear<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: PyReadonlyArray1<'py, f64>,
    tilt_sf: [f64; 3],
) -> Bound<'py, PyArray2<f64>> {
    map3(py, &omega_t, |th| {
        eq::case2_linear(d_gx, d_gy, d_fz, th, tilt_sf)
    })
}

/// Exact one-period integral of eq. (10); (3,) in b.
#[pyfunction]
#[pyo3(signature = (d_fz, omega, c_f_b_rows = None))]
pub fn eq_case2_period<'py>(
    py: Python<'py>,
    d_fz: f64,
    omega: f64,
    c_f_b_rows: Option<Mat3>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = c_f_b(c_f_b_rows);
    eq::case2_period_exact(d_fz, omega, m.as_ref())
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// Eq. (12) as printed; (3,) in b.
#[pyfunction]
pub fn eq_case2_period_linear<'py>(
    py: Python<'py>,
    d_fz: f64,
    omega: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    eq::case2_period_linear(d_fz, omega)
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// The general model's geometry (all angles rad).
fn geometry(tilt_gs: [f64; 3], tilt_sf: [f64; 3], fixed_to_body: [f64; 3]) -> Geometry {
    Geometry {
        tilt_gs,
        tilt_sf,
        fixed_to_body,
    }
}

/// The general exact model (eqs. 2, 4, 7, 10 combined) at each θ; (N, 3) in b.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn eq_general<'py>(
    py: Python<'py>,
    structure: &str,
    tilt_gs: [f64; 3],
    tilt_sf: [f64; 3],
    err: [f64; 3],
    rate_error: f64,
    theta: PyReadonlyArray1<'py, f64>,
    fixed_to_body: [f64; 3],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let st = structure_of(structure)?;
    let m = geometry(tilt_gs, tilt_sf, fixed_to_body).matrices();
    Ok(map3(py, &theta, |th| {
        eq::general_exact(st, &m, err, rate_error, th)
    }))
}

/// The general model as mean + cos θ·cos_coef + sin θ·sin_coef: the three (3,) vectors in b.
#[pyfunction]
pub fn eq_general_terms<'py>(
    py: Python<'py>,
    structure: &str,
    tilt_gs: [f64; 3],
    tilt_sf: [f64; 3],
    err: [f64; 3],
    rate_error: f64,
    fixed_to_body: [f64; 3],
) -> PyResult<Terms<'py>> {
    let st = structure_of(structure)?;
    let e = eq::EquivalentError::from_geometry(
        st,
        &geometry(tilt_gs, tilt_sf, fixed_to_body),
        err,
        rate_error,
    );
    Ok((
        vec_out(py, e.mean),
        vec_out(py, e.cos_coef),
        vec_out(py, e.sin_coef),
    ))
}

/// The exact one-period integral of the general model at rate `omega` (rad/s); (3,) in b.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn eq_general_period<'py>(
    py: Python<'py>,
    structure: &str,
    tilt_gs: [f64; 3],
    tilt_sf: [f64; 3],
    err: [f64; 3],
    rate_error: f64,
    omega: f64,
    fixed_to_body: [f64; 3],
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let st = structure_of(structure)?;
    eq::EquivalentError::from_geometry(
        st,
        &geometry(tilt_gs, tilt_sf, fixed_to_body),
        err,
        rate_error,
    )
    .period_integral(omega)
    .map(|v| vec_out(py, v))
    .ok_or_else(|| no_period(omega))
}

/// T = 2π/|Ω|, s.
#[pyfunction]
pub fn eq_rotation_period(omega: f64) -> PyResult<f64> {
    eq::rotation_period(omega).ok_or_else(|| no_period(omega))
}

/// The bound on |exact − linearized| of eqs. (8) and (11), same unit as the errors.
#[pyfunction]
pub fn eq_linearization_bound(tilt: [f64; 3], d_gx: f64, d_gy: f64) -> f64 {
    eq::linearization_bound(tilt, d_gx, d_gy)
}
