//! The paper's equivalent-error functions (`sins_core::equivalent`, eqs. 2-12) mapped over
//! NumPy arrays of table angle θ = Ωt. SI units throughout: rad, rad/s (gyro errors) or m/s²
//! (accelerometer errors), s. `sinsrot.equivalent` wraps these with shapes and docstrings.

use crate::args::{array, matrix3, read_word, vec3, word};
use nalgebra::Vector3;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray1, PyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sins_core::equivalent as eq;
use sins_core::{Geometry, Structure};

/// Three (3,) vectors: mean, cos θ and sin θ coefficients.
type Terms<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// `f(θ)` for every θ of the array-like `theta` (argument `name`): an array of shape
/// `theta.shape + (3,)`, the x, y, z components last.
fn map3<'py>(
    name: &str,
    theta: &Bound<'py, PyAny>,
    f: impl Fn(f64) -> Vector3<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let angles = array(name, theta)?;
    let view = angles.as_array();
    let mut shape = view.shape().to_vec();
    shape.push(3);
    // Logical (row-major) order, whatever the input's strides: the output's layout.
    let mut out = Vec::with_capacity(3 * view.len());
    for &th in view.iter() {
        let v = f(th);
        out.extend([v.x, v.y, v.z]);
    }
    let out = ArrayD::from_shape_vec(IxDyn(&shape), out)
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    Ok(out.into_pyarray(theta.py()))
}

fn vec_out<'py>(py: Python<'py>, v: Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, &[v.x, v.y, v.z])
}

fn no_period(omega: f64) -> PyErr {
    PyValueError::new_err(format!(
        "omega = {omega} rad/s: a period needs a non-zero, finite table rate"
    ))
}

/// The sensor placement, a word of `Structure`. A word that is not one goes through the
/// scenario reader for its message (the one `turntable.structure` gives in a file); the
/// common case parses directly, since the reader costs tens of µs per call.
fn structure_of(v: &Bound<'_, PyAny>) -> PyResult<Structure> {
    let w = word("structure", v)?;
    match w.parse() {
        Ok(s) => Ok(s),
        Err(_) => read_word("turntable.structure", &w, |s| s.turntable.structure),
    }
}

/// Eq. (2): traditional structure, coincident frames; rad/s in b.
#[pyfunction]
pub fn eq_traditional_gyro<'py>(
    dw_s: &Bound<'py, PyAny>,
    d_omega: f64,
    omega_t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let w = vec3("dw_s", dw_s)?;
    map3("omega_t", omega_t, |th| {
        eq::traditional_gyro(w, d_omega, th)
    })
}

/// Eq. (3): traditional structure accelerometers; m/s² in b.
#[pyfunction]
pub fn eq_traditional_accel<'py>(
    df_s: &Bound<'py, PyAny>,
    omega_t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let f = vec3("df_s", df_s)?;
    map3("omega_t", omega_t, |th| eq::traditional_accel(f, th))
}

/// Eq. (4): modified structure gyros; rad/s in b.
#[pyfunction]
pub fn eq_modified_gyro<'py>(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map3("omega_t", omega_t, |th| {
        eq::modified_gyro(d_gx, d_gy, d_fz, th)
    })
}

/// Eq. (5): modified structure accelerometers; m/s² in b.
#[pyfunction]
pub fn eq_modified_accel<'py>(
    df_gx: f64,
    df_gy: f64,
    df_fz: f64,
    omega_t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map3("omega_t", omega_t, |th| {
        eq::modified_accel(df_gx, df_gy, df_fz, th)
    })
}

/// Eq. (7), exact; in b.
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, omega_t, tilt_gs, c_f_b = None))]
pub fn eq_case1<'py>(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: &Bound<'py, PyAny>,
    tilt_gs: &Bound<'py, PyAny>,
    c_f_b: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let tilt = vec3("tilt_gs", tilt_gs)?;
    let m = matrix3("c_f_b", c_f_b)?;
    map3("omega_t", omega_t, |th| {
        eq::case1_exact(d_gx, d_gy, d_fz, th, tilt, m.as_ref())
    })
}

/// Eq. (8), the paper's linearization; in b.
#[pyfunction]
pub fn eq_case1_linear<'py>(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: &Bound<'py, PyAny>,
    tilt_gs: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let tilt = vec3("tilt_gs", tilt_gs)?;
    map3("omega_t", omega_t, |th| {
        eq::case1_linear(d_gx, d_gy, d_fz, th, tilt)
    })
}

/// Exact one-period integral of eq. (7); (3,) in b, rad (m/s for accelerometers).
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, tilt_gs, omega, c_f_b = None))]
pub fn eq_case1_period<'py>(
    py: Python<'py>,
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    tilt_gs: &Bound<'py, PyAny>,
    omega: f64,
    c_f_b: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let tilt = vec3("tilt_gs", tilt_gs)?;
    let m = matrix3("c_f_b", c_f_b)?;
    eq::case1_period_exact(d_gx, d_gy, d_fz, tilt, omega, m.as_ref())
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
    tilt_gs: &Bound<'py, PyAny>,
    omega: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let tilt = vec3("tilt_gs", tilt_gs)?;
    eq::case1_period_linear(d_gx, d_gy, d_fz, tilt, omega)
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// Eq. (10), exact; in b.
#[pyfunction]
#[pyo3(signature = (d_gx, d_gy, d_fz, omega_t, tilt_sf, c_f_b = None))]
pub fn eq_case2<'py>(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: &Bound<'py, PyAny>,
    tilt_sf: &Bound<'py, PyAny>,
    c_f_b: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let tilt = vec3("tilt_sf", tilt_sf)?;
    let m = matrix3("c_f_b", c_f_b)?;
    map3("omega_t", omega_t, |th| {
        eq::case2_exact(d_gx, d_gy, d_fz, th, tilt, m.as_ref())
    })
}

/// Eq. (11), the paper's linearization; in b.
#[pyfunction]
pub fn eq_case2_linear<'py>(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: &Bound<'py, PyAny>,
    tilt_sf: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let tilt = vec3("tilt_sf", tilt_sf)?;
    map3("omega_t", omega_t, |th| {
        eq::case2_linear(d_gx, d_gy, d_fz, th, tilt)
    })
}

/// Exact one-period integral of eq. (10); (3,) in b.
#[pyfunction]
#[pyo3(signature = (d_fz, omega, c_f_b = None))]
pub fn eq_case2_period<'py>(
    py: Python<'py>,
    d_fz: f64,
    omega: f64,
    c_f_b: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = matrix3("c_f_b", c_f_b)?;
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

/// The general model's inputs: structure, geometry (all angles rad) and the error vector.
fn general_inputs(
    structure: &Bound<'_, PyAny>,
    tilt_gs: &Bound<'_, PyAny>,
    tilt_sf: &Bound<'_, PyAny>,
    err: &Bound<'_, PyAny>,
    fixed_to_body: &Bound<'_, PyAny>,
) -> PyResult<(Structure, Geometry, [f64; 3])> {
    let structure = structure_of(structure)?;
    let geometry = Geometry {
        tilt_gs: vec3("tilt_gs", tilt_gs)?,
        tilt_sf: vec3("tilt_sf", tilt_sf)?,
        fixed_to_body: vec3("fixed_to_body", fixed_to_body)?,
    };
    Ok((structure, geometry, vec3("err", err)?))
}

/// The general exact model (eqs. 2, 4, 7, 10 combined) at each θ; in b.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn eq_general<'py>(
    structure: &Bound<'py, PyAny>,
    tilt_gs: &Bound<'py, PyAny>,
    tilt_sf: &Bound<'py, PyAny>,
    err: &Bound<'py, PyAny>,
    rate_error: f64,
    theta: &Bound<'py, PyAny>,
    fixed_to_body: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (st, geometry, err) = general_inputs(structure, tilt_gs, tilt_sf, err, fixed_to_body)?;
    let m = geometry.matrices();
    map3("theta", theta, |th| {
        eq::general_exact(st, &m, err, rate_error, th)
    })
}

/// The general model as mean + cos θ·cos_coef + sin θ·sin_coef: the three (3,) vectors in b.
#[pyfunction]
pub fn eq_general_terms<'py>(
    py: Python<'py>,
    structure: &Bound<'py, PyAny>,
    tilt_gs: &Bound<'py, PyAny>,
    tilt_sf: &Bound<'py, PyAny>,
    err: &Bound<'py, PyAny>,
    rate_error: f64,
    fixed_to_body: &Bound<'py, PyAny>,
) -> PyResult<Terms<'py>> {
    let (st, geometry, err) = general_inputs(structure, tilt_gs, tilt_sf, err, fixed_to_body)?;
    let e = eq::EquivalentError::from_geometry(st, &geometry, err, rate_error);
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
    structure: &Bound<'py, PyAny>,
    tilt_gs: &Bound<'py, PyAny>,
    tilt_sf: &Bound<'py, PyAny>,
    err: &Bound<'py, PyAny>,
    rate_error: f64,
    omega: f64,
    fixed_to_body: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (st, geometry, err) = general_inputs(structure, tilt_gs, tilt_sf, err, fixed_to_body)?;
    eq::EquivalentError::from_geometry(st, &geometry, err, rate_error)
        .period_integral(omega)
        .map(|v| vec_out(py, v))
        .ok_or_else(|| no_period(omega))
}

/// The profiles of preset `scheme` on a table whose outer axis lies along f's `outer_axis`,
/// with the acceleration limit `max_accel_dps2` (None = unbounded); a bad argument is a
/// ValueError naming it, the value and what is allowed.
fn scheme_profiles(
    scheme: &str,
    outer_axis: &str,
    max_accel_dps2: Option<f64>,
) -> PyResult<([sins_core::AxisProfile; 2], sins_core::OuterAxis)> {
    use sins_core::{OuterAxis, SchemePreset, MAX_TABLE_ACCEL_DPS2};
    let p: SchemePreset = scheme
        .parse()
        .map_err(|e| PyValueError::new_err(format!("scheme: {e}")))?;
    let axis: OuterAxis = outer_axis
        .parse()
        .map_err(|e| PyValueError::new_err(format!("outer_axis: {e}")))?;
    let accel = match max_accel_dps2 {
        None => f64::INFINITY,
        Some(a) if a.is_finite() && a > 0.0 && a <= MAX_TABLE_ACCEL_DPS2 => a.to_radians(),
        Some(a) => {
            return Err(PyValueError::new_err(format!(
                "max_accel_dps2: {a} is not allowed: expected a number in (0, {MAX_TABLE_ACCEL_DPS2}] °/s², or None"
            )))
        }
    };
    let profiles = sins_core::preset(p, axis)
        .profiles([accel; 2], [0.0; 2])
        .map_err(|e| PyValueError::new_err(format!("scheme {scheme}: {e}")))?;
    Ok((profiles, axis))
}

/// The cycle mean of the nominal C_g^f of a preset scheme, (3, 3).
#[pyfunction]
#[pyo3(signature = (scheme, outer_axis = "y", max_accel_dps2 = None))]
pub fn eq_scheme_cycle_mean<'py>(
    py: Python<'py>,
    scheme: &str,
    outer_axis: &str,
    max_accel_dps2: Option<f64>,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let (profiles, axis) = scheme_profiles(scheme, outer_axis, max_accel_dps2)?;
    let m = eq::cycle_mean_c_g_f(&profiles, axis)
        .map_err(|e| PyValueError::new_err(format!("scheme {scheme}: {e}")))?;
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    numpy::PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The cycle mean of C_g^f δK ω_fg^g of a preset scheme, (3,) in f.
#[pyfunction]
#[pyo3(signature = (scheme, delta_k, outer_axis = "y", max_accel_dps2 = None))]
pub fn eq_scheme_cycle_scale_misalignment<'py>(
    py: Python<'py>,
    scheme: &str,
    delta_k: &Bound<'py, PyAny>,
    outer_axis: &str,
    max_accel_dps2: Option<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let dk = matrix3("delta_k", Some(delta_k))?.unwrap_or_else(nalgebra::Matrix3::zeros);
    let (profiles, axis) = scheme_profiles(scheme, outer_axis, max_accel_dps2)?;
    let v = eq::cycle_mean_scale_misalignment(&profiles, axis, dk)
        .map_err(|e| PyValueError::new_err(format!("scheme {scheme}: {e}")))?;
    Ok(vec![v.x, v.y, v.z].into_pyarray(py))
}

/// T = 2π/|Ω|, s.
#[pyfunction]
pub fn eq_rotation_period(omega: f64) -> PyResult<f64> {
    eq::rotation_period(omega).ok_or_else(|| no_period(omega))
}

/// The bound on |exact − linearized| of eqs. (8) and (11), same unit as the errors.
#[pyfunction]
pub fn eq_linearization_bound(tilt: &Bound<'_, PyAny>, d_gx: f64, d_gy: f64) -> PyResult<f64> {
    Ok(eq::linearization_bound(vec3("tilt", tilt)?, d_gx, d_gy))
}
