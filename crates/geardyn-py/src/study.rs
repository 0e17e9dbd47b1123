//! `geardyn._geardyn.Study`: a study file expanded into its plan
//! ([`geardyn::study::Plan`]), run locally on threads or one shard at a
//! time ([`geardyn::study::run_shard`]), and shard folders merged
//! ([`geardyn::study::merge`]). The Ray backend of `geardyn.study.run` ships
//! a `Study` to its tasks by pickling the study's text (and its base
//! scenario's text), so every worker expands the very same plan: the
//! fingerprint, the runs and therefore the table's bytes are the driver's.
use crate::convert::{dict_to_table, json_to_py, toml_to_py};
use crate::errors::to_py;
use crate::scenario::run_monitored;
use geardyn::study::{self, Plan, Shard, StudyFile};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use std::path::{Path, PathBuf};

/// A study: the base scenario, the analysis, the varied fields and the
/// metrics (the study file of `geardyn study run`, see `docs/studies.md`),
/// expanded into runs. Run `r` is a pure function of the study and `r`.
#[pyclass(module = "geardyn.study", name = "Study", frozen)]
pub struct PyStudy {
    plan: Plan,
    /// The study file's text as given.
    text: String,
    /// Its name in messages.
    label: String,
    /// The base scenario `(text, label)`, when `study.scenario` names one.
    scenario: Option<(String, String)>,
}

impl PyStudy {
    /// Parses `text`, reads the scenario file it names relative to
    /// `base_dir` (or takes `scenario` as given), and expands the plan.
    fn build(
        text: String,
        label: String,
        base_dir: Option<&Path>,
        scenario: Option<(String, String)>,
    ) -> geardyn::Result<Self> {
        let file = StudyFile::parse(&text, &label)?;
        let scenario = match (scenario, &file.study.scenario) {
            (Some(s), _) => Some(s),
            (None, Some(name)) => {
                let p = base_dir.unwrap_or(Path::new("")).join(name);
                let l = p.display().to_string();
                let t = std::fs::read_to_string(&p).map_err(|e| geardyn::Error::Scenario {
                    file: l.clone(),
                    message: format!("cannot read {label}: study.scenario: {e}"),
                })?;
                Some((t, l))
            }
            (None, None) => None,
        };
        let plan = Plan::new(
            file,
            &label,
            scenario.as_ref().map(|(t, l)| (t.as_str(), l.as_str())),
        )?;
        Ok(PyStudy {
            plan,
            text,
            label,
            scenario,
        })
    }
}

fn shard_of(py: Python<'_>, shard: &str) -> PyResult<Shard> {
    Shard::parse(shard).map_err(|e| to_py(py, e))
}

fn summary_to_py<'py>(py: Python<'py>, s: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    json_to_py(py, &serde_json::to_value(s).unwrap_or_default())
}

#[pymethods]
impl PyStudy {
    /// `Study(document, label="dict", base_dir=None)`: a study given as a
    /// dict shaped like the study file (`{"study": {...}, "vary": [...],
    /// "metric": [...]}`); a `study.scenario` file is read relative to
    /// `base_dir` (default: the current folder).
    #[new]
    #[pyo3(signature = (document, label = None, base_dir = None))]
    fn new(
        py: Python<'_>,
        document: &Bound<'_, PyDict>,
        label: Option<String>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let table = dict_to_table(document, "")?;
        let text = toml::to_string(&table).map_err(|e| {
            crate::errors::InputError::new_err(format!(
                "study dict: not representable as TOML: {e}"
            ))
        })?;
        Self::build(
            text,
            label.unwrap_or_else(|| "dict".into()),
            base_dir.as_deref(),
            None,
        )
        .map_err(|e| to_py(py, e))
    }

    /// The study file's TOML `text` (called `label` in messages); a
    /// `study.scenario` file is read relative to `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, label = "string", base_dir = None))]
    fn loads(
        py: Python<'_>,
        text: String,
        label: &str,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        Self::build(text, label.into(), base_dir.as_deref(), None).map_err(|e| to_py(py, e))
    }

    /// The study file at `path` (`geardyn study run PATH`); its
    /// `study.scenario` is read relative to the file's folder.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            to_py(
                py,
                geardyn::Error::Scenario {
                    file: label.clone(),
                    message: format!("cannot read the study file: {e}"),
                },
            )
        })?;
        Self::build(text, label, path.parent(), None).map_err(|e| to_py(py, e))
    }

    /// Rebuilds a pickled study (the text and base scenario it was made from).
    #[staticmethod]
    #[pyo3(signature = (text, label, scenario_text = None, scenario_label = None))]
    fn _from_parts(
        py: Python<'_>,
        text: String,
        label: String,
        scenario_text: Option<String>,
        scenario_label: Option<String>,
    ) -> PyResult<Self> {
        let scenario = scenario_text.map(|t| (t, scenario_label.unwrap_or_default()));
        Self::build(text, label, None, scenario).map_err(|e| to_py(py, e))
    }

    /// Pickling: the study's text and base scenario (a Ray task rebuilds
    /// the same plan from them; its fingerprint is checked on merge).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let ctor = slf.get_type().getattr("_from_parts")?;
        let (st, sl) = match &me.scenario {
            Some((t, l)) => (Some(t.clone()), Some(l.clone())),
            None => (None, None),
        };
        let args = (me.text.clone(), me.label.clone(), st, sl).into_pyobject(py)?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }

    /// `study.name`.
    #[getter]
    fn name(&self) -> &str {
        self.plan.name()
    }

    /// What the study came from, as messages name it.
    #[getter]
    fn label(&self) -> &str {
        &self.label
    }

    /// `study.model`.
    #[getter]
    fn model(&self) -> &str {
        &self.plan.file.study.model
    }

    /// `study.analysis`.
    #[getter]
    fn analysis(&self) -> &str {
        &self.plan.file.study.analysis
    }

    /// Number of runs (the product of the group sizes).
    #[getter]
    fn runs(&self) -> usize {
        self.plan.runs()
    }

    /// The plan's fingerprint (hex): equal fingerprints, equal rows.
    #[getter]
    fn fingerprint(&self) -> &str {
        self.plan.fingerprint()
    }

    /// The study file's text as given.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The result table's columns: a list of dicts with `name`, `kind`
    /// (`uint64`, `float64`, `string`, `boolean`), `nullable`, `unit` and
    /// `description` (as `DIR/schema.json`).
    #[getter]
    fn schema<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        summary_to_py(py, &self.plan.schema())
    }

    /// The varied values of run `index`, in column order (units as the
    /// fields' names say).
    fn values<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Vec<Bound<'py, PyAny>>> {
        if index >= self.plan.runs() {
            return Err(crate::errors::InputError::new_err(format!(
                "run index = {index} is out of range: must be in [0, {})",
                self.plan.runs()
            )));
        }
        self.plan
            .values(index)
            .iter()
            .map(|v| toml_to_py(py, v))
            .collect()
    }

    /// Runs `shard` (`"i/K"`: the runs `r ≡ i (mod K)`; `"0/1"` the whole
    /// study) on `threads` threads (0: all cores) into the folder `out`,
    /// resuming from the finished chunks already there
    /// ([`geardyn::study::run_shard`], `geardyn study run --shard`). The GIL
    /// is released; Ctrl-C stops it (finished chunks stay for a resume).
    /// Returns the summary (`runs`, `reused_runs`, `computed_runs`,
    /// `status` counts, `table`, `csv`, `series`, `elapsed_s` [s]).
    #[pyo3(signature = (out, shard = "0/1", threads = 0))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        shard: &str,
        threads: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let shard = shard_of(py, shard)?;
        let what = format!("study {}", self.plan.name());
        let summary = run_monitored(py, &what, |m| {
            study::run_shard(&self.plan, shard, threads, &out, m)
        })?;
        summary_to_py(py, &summary)
    }

    /// The Parquet bytes of the table of runs `indices` computed on
    /// `threads` threads (0: all cores), without touching any folder
    /// ([`geardyn::study::compute_rows`] then `Plan::table`): the pure
    /// function of (study, run) a distributed worker can call.
    #[pyo3(signature = (indices, threads = 0))]
    fn table_bytes<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<usize>,
        threads: usize,
    ) -> PyResult<Bound<'py, PyBytes>> {
        if let Some(bad) = indices.iter().find(|&&r| r >= self.plan.runs()) {
            return Err(crate::errors::InputError::new_err(format!(
                "run index = {bad} is out of range: must be in [0, {})",
                self.plan.runs()
            )));
        }
        let bytes = run_monitored(py, "study rows", |m| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| geardyn::Error::Model {
                    context: "study".into(),
                    message: format!("thread pool: {e}"),
                })?;
            let rows = pool.install(|| study::compute_rows(&self.plan, &indices, m));
            self.plan
                .table(rows.into_iter().map(|o| o.row).collect())
                .to_parquet()
        })?;
        Ok(PyBytes::new(py, &bytes))
    }

    fn __repr__(&self) -> String {
        format!(
            "Study(name={:?}, model={:?}, analysis={:?}, runs={})",
            self.plan.name(),
            self.plan.file.study.model,
            self.plan.file.study.analysis,
            self.plan.runs()
        )
    }
}

/// Joins the finished shard folders `dirs` (every shard of one `K` of one
/// study) into `out`: the table an unsharded run writes, byte for byte
/// ([`geardyn::study::merge`], `geardyn study merge`). Returns the summary.
#[pyfunction]
pub fn merge_shards<'py>(
    py: Python<'py>,
    dirs: Vec<PathBuf>,
    out: PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    let summary = run_monitored(py, "study merge", |_| study::merge(&dirs, &out))?;
    summary_to_py(py, &summary)
}
