//! `sinsrot.Scenario`: a validated scenario and the label its summary rows carry.

use crate::convert::override_pairs;
use crate::error::scenario_error;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyType};
use sins_core::limits::{read_bounded_to_string, InputKind};
use sins_core::scenario::{Scenario, ScenarioError, Shipped};
use std::hash::{Hash, Hasher};
use std::path::PathBuf;

/// A validated sinsrot scenario (the TOML file format of `scenarios/README.md`, in its file
/// units: degrees, °/h, µg, ppm, arcsec, seconds, metres).
///
/// Build one with `Scenario.from_file(path)`, `Scenario.from_toml(text)` or
/// `Scenario.shipped(name)`; `with_overrides({...})` returns a modified copy. Scenarios are
/// immutable, comparable and picklable.
///
/// The `label` fills the `motion` column of summary rows and prefixes the run id, as in the
/// CLI: the file stem for `from_file`, the shipped name for `shipped`, and the scenario's
/// `name` for `from_toml`. Overrides keep the label.
#[pyclass(name = "Scenario", module = "sinsrot", frozen)]
#[derive(Clone, Debug)]
pub struct PyScenario {
    /// The validated scenario.
    pub inner: Scenario,
    /// The label; `None` means the scenario's current `name`.
    pub label: Option<String>,
}

impl PyScenario {
    /// The label summary rows use.
    pub fn effective_label(&self) -> String {
        self.label
            .clone()
            .unwrap_or_else(|| self.inner.name.clone())
    }
}

/// What `__reduce__` returns: the restoring callable and its arguments (TOML, label).
type Reduced<'py> = (Bound<'py, PyAny>, (String, Option<String>));

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario file (TOML). The label is the file stem, as for
    /// `sinsrot run FILE`. Raises `sinsrot.ScenarioError` (a ValueError) with the CLI's
    /// message, which names the file, the key, the value and what is allowed;
    /// `sinsrot.InputLimitError` (a ValueError) for a file past `MAX_SCENARIO_BYTES`, a
    /// device or a directory.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        // Read once (a pipe can be read only once), within MAX_SCENARIO_BYTES, with the GIL
        // released (a FIFO waits for its writer, which may be another Python thread).
        let text = match py.detach(|| read_bounded_to_string(&path, InputKind::Scenario)) {
            Ok(text) => text,
            Err(e) if e.limit().is_some() => return Err(crate::error::input_error(e)),
            Err(e) => return Err(scenario_error(ScenarioError::input(&e))),
        };
        let inner = Scenario::from_toml_str(&text).map_err(|e| scenario_error(e.in_file(&path)))?;
        let label = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        Ok(Self {
            inner,
            label: Some(label),
        })
    }

    /// Parses and validates scenario text (TOML). The label is the scenario's `name`.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let inner = Scenario::from_toml_str(text).map_err(scenario_error)?;
        Ok(Self { inner, label: None })
    }

    /// One of the shipped scenarios, the paper's three cases: "static", "land" or "air"
    /// (the same text as `sinsrot run static`). The label is the name.
    #[staticmethod]
    fn shipped(name: &str) -> PyResult<Self> {
        let which: Shipped = name.parse().map_err(|_| {
            PyValueError::new_err(format!(
                "`{name}` is not a shipped scenario; allowed: {}",
                Shipped::WORDS.join(", ")
            ))
        })?;
        let inner = which.scenario().map_err(scenario_error)?;
        Ok(Self {
            inner,
            label: Some(name.to_string()),
        })
    }

    /// The names of the shipped scenarios.
    #[staticmethod]
    fn shipped_names() -> Vec<&'static str> {
        Shipped::WORDS.to_vec()
    }

    /// A copy with keys replaced, in order, then validated as a whole (as `--set` does).
    ///
    /// `overrides` maps dotted key paths (`"duration_s"`, `"imu.gyro.bias_dph"`,
    /// `"segment[1].duration_s"`, `"imu.gyro.bias_dph.2"`) to Python values: bool, int,
    /// float, str, (nested) list or tuple, dict (an inline table), NumPy numbers and arrays.
    /// A str is always a TOML string. Values are in the file's units (the unit is in the key's
    /// name). Raises `sinsrot.ScenarioError` (a ValueError) with the CLI's message for an
    /// unknown key or a bad value.
    fn with_overrides(&self, overrides: &Bound<'_, PyAny>) -> PyResult<Self> {
        let pairs = override_pairs(Some(overrides))?;
        let inner = self.inner.with_overrides(&pairs).map_err(scenario_error)?;
        Ok(Self {
            inner,
            label: self.label.clone(),
        })
    }

    /// The fully resolved scenario as TOML text: the IMU preset expanded and every key
    /// written. `Scenario.from_toml(s.to_toml())` gives back the same scenario.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Every key and its value as `{dotted key: value text}`, in file order (values in the
    /// override syntax: numbers in shortest exact form, words unquoted).
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.inner.parameters() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The scenario's `name` key.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The label of its summary rows (`motion` column, run-id prefix).
    #[getter]
    fn label(&self) -> String {
        self.effective_label()
    }

    /// Duration of the run, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s
    }

    /// IMU sample rate, Hz.
    #[getter]
    fn imu_rate_hz(&self) -> f64 {
        self.inner.imu.rate_hz
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let name = PyString::new(py, &self.inner.name).repr()?;
        let label = PyString::new(py, &self.effective_label()).repr()?;
        Ok(format!(
            "Scenario(name={name}, label={label}, duration_s={:?})",
            self.inner.duration_s
        ))
    }

    /// Equal scenarios have the same resolved TOML and label.
    fn __eq__(&self, other: PyRef<'_, Self>) -> bool {
        self.label == other.label && self.inner.to_toml() == other.inner.to_toml()
    }

    fn __hash__(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.inner.to_toml().hash(&mut h);
        self.label.hash(&mut h);
        h.finish()
    }

    /// Pickling: the resolved TOML and the label.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let me = slf.get();
        let restore = slf.get_type().getattr("_restore")?;
        Ok((restore, (me.inner.to_toml(), me.label.clone())))
    }

    /// Rebuilds a pickled scenario.
    #[classmethod]
    fn _restore(_cls: &Bound<'_, PyType>, toml: &str, label: Option<String>) -> PyResult<Self> {
        let inner = Scenario::from_toml_str(toml).map_err(scenario_error)?;
        Ok(Self { inner, label })
    }
}
