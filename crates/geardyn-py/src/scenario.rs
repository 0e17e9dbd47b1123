//! `geardyn.Scenario`: the library's registry scenario (a model's defaults ←
//! a partial file or dict ← dotted-path overrides) and its runs.
use crate::convert::{dict_to_table, json_to_py, table_to_py, tables_to_dict, to_toml};
use crate::errors::{detached, to_py};
use crate::monitor::SignalMonitor;
use geardyn::analysis::registry::{self, AnalysisResult};
use geardyn::table::Table;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple};

/// The Python class results are wrapped in (`geardyn.Result`, registered at import).
static RESULT_CLASS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// Registers the Python class that wraps results: `cls(model, analysis, summary, tables)`.
#[pyfunction]
pub fn _register_result_class(py: Python<'_>, cls: Bound<'_, PyAny>) -> PyResult<()> {
    let _ = RESULT_CLASS.set(py, cls.unbind());
    Ok(())
}

/// A result's two faces computed without the GIL: its JSON summary and tables.
pub struct Raw {
    pub summary: serde_json::Value,
    pub tables: Vec<(String, Table)>,
}

impl Raw {
    /// Both faces of a typed result.
    pub fn of(r: &dyn AnalysisResult) -> Self {
        Raw {
            summary: r.summary(),
            tables: r.tables(),
        }
    }

    /// The `geardyn.Result` of `model`'s `analysis` (a tuple before registration).
    pub fn into_py<'py>(
        self,
        py: Python<'py>,
        model: &str,
        analysis: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let summary = json_to_py(py, &self.summary)?;
        let tables = tables_to_dict(py, self.tables)?;
        let args = PyTuple::new(
            py,
            [
                model.into_pyobject(py)?.into_any(),
                analysis.into_pyobject(py)?.into_any(),
                summary,
                tables.into_any(),
            ],
        )?;
        match RESULT_CLASS.get(py) {
            Some(cls) => cls.bind(py).call1(args),
            None => Ok(args.into_any()),
        }
    }
}

/// Runs `f` without the GIL under a [`SignalMonitor`]; a signal's exception
/// (Ctrl-C: `KeyboardInterrupt`) wins over the run's own outcome, a library
/// error becomes `InputError`/`RunError`, a panic `InternalError`.
pub fn run_monitored<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce(&SignalMonitor) -> geardyn::Result<T> + Send,
) -> PyResult<T> {
    let monitor = SignalMonitor::new(py)?;
    let out = detached(py, what, || f(&monitor));
    if let Some(e) = monitor.take_raised() {
        // The stopped run (a RunError with status "cancelled" and the time
        // reached) is the exception's cause.
        if let Ok(Err(run)) = out {
            e.set_cause(py, Some(to_py(py, run)));
        }
        return Err(e);
    }
    // Ctrl-C during an analysis that does not poll the monitor: raise it now.
    py.check_signals()?;
    out?.map_err(|e| to_py(py, e))
}

/// A scenario of one model: its built-in defaults with a file, a TOML
/// string or a dict merged on (a mechanism document replaces the default
/// mechanism instead), then dotted-path overrides. Units as the field names
/// say: SI unless a name ends in `_um`, `_mm`, `_deg`, `_rpm`, `_hz`.
#[pyclass(module = "geardyn", name = "Scenario", eq)]
#[derive(Clone, PartialEq)]
pub struct PyScenario {
    pub inner: registry::Scenario,
}

#[pymethods]
impl PyScenario {
    /// `Scenario(model, document=None, label="dict")`: the defaults of
    /// `model` with `document` (a dict shaped like the TOML file, any subset
    /// of it) merged on.
    #[new]
    #[pyo3(signature = (model, document = None, label = None))]
    fn new(
        py: Python<'_>,
        model: &str,
        document: Option<&Bound<'_, PyDict>>,
        label: Option<String>,
    ) -> PyResult<Self> {
        let label = label.unwrap_or_else(|| "dict".into());
        let inner = match document {
            None => registry::Scenario::example(model),
            Some(d) => registry::Scenario::from_document(model, dict_to_table(d, "")?, &label),
        };
        inner
            .map(|inner| PyScenario { inner })
            .map_err(|e| to_py(py, e))
    }

    /// The built-in scenario of `model` (what `geardyn example` prints).
    #[staticmethod]
    fn example(py: Python<'_>, model: &str) -> PyResult<Self> {
        crate::example(model)
            .map(|inner| PyScenario { inner })
            .map_err(|e| to_py(py, e))
    }

    /// The defaults of `model` with TOML `text` (a whole or partial
    /// scenario file, called `label` in messages) merged on.
    #[staticmethod]
    #[pyo3(signature = (model, text, label = "string"))]
    fn loads(py: Python<'_>, model: &str, text: &str, label: &str) -> PyResult<Self> {
        registry::Scenario::from_text(model, text, label)
            .map(|inner| PyScenario { inner })
            .map_err(|e| to_py(py, e))
    }

    /// The model's name (`"spur-pair"`, `"apvsa"`, `"planetary"`, `"roller-screw"`, `"mechanism"`).
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model.name
    }

    /// The model's analyses, by name.
    #[getter]
    fn analyses(&self) -> Vec<&'static str> {
        self.inner.model.analyses.to_vec()
    }

    /// What the scenario came from, as error messages name it.
    #[getter]
    fn label(&self) -> &str {
        &self.inner.label
    }

    /// Sets one field by its dotted path (`"mesh.half_backlash_um"`,
    /// `"stage[1].planets"`), in place; returns the scenario.
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        path: &str,
        value: &Bound<'py, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let py = slf.py();
        let v = to_toml(value, path)?;
        slf.inner.set(path, v).map_err(|e| to_py(py, e))?;
        Ok(slf)
    }

    /// A new scenario with `overrides` (`{"dotted.path": value}`, applied in order).
    fn with_overrides(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut s = self.clone();
        for (k, v) in overrides.iter() {
            let path: String = k.extract()?;
            let value = to_toml(&v, &path)?;
            s.inner.set(&path, value).map_err(|e| to_py(py, e))?;
        }
        Ok(s)
    }

    /// A copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// The document as TOML text (a whole scenario file).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The document as a dict (shaped like the TOML file).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        table_to_py(py, &self.inner.document)
    }

    /// Checks the document against the model's schema and ranges without
    /// running anything; raises `InputError` naming the field.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.inner.validate().map_err(|e| to_py(py, e))
    }

    /// Runs `analysis` (one of `analyses`) and returns its `geardyn.Result`.
    /// The GIL is released meanwhile; Ctrl-C stops a time-domain run
    /// (`KeyboardInterrupt`); a failed run raises `RunError`, bad input `InputError`.
    fn run<'py>(&self, py: Python<'py>, analysis: &str) -> PyResult<Bound<'py, PyAny>> {
        let s = self.inner.clone();
        let what = format!("{} {analysis}", s.model.name);
        let raw = run_monitored(py, &what, |m| {
            s.run(analysis, m).map(|r| Raw::of(r.as_ref()))
        })?;
        raw.into_py(py, self.inner.model.name, analysis)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(model={:?}, label={:?})",
            self.inner.model.name, self.inner.label
        )
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }
}
