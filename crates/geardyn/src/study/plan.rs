//! A [`Plan`]: the study file expanded into runs. Run `r` is a pure function
//! of the plan and `r`: its overrides, its run seed and so its row never
//! depend on the thread, the shard or the order runs are computed in.
//!
//! ```text
//! groups g = 0 … G−1 crossed, the last one fastest:  r = Σ_g i_g s_g,  s_{G−1} = 1,  s_g = n_{g+1} s_{g+1}
//! grid group        point i: the i-th value of every field (zipped)
//!   linear [a, b]   a + (b − a) i/(n − 1)         (the last point is b exactly)
//!   log [a, b]      exp(ln a + (ln b − ln a) i/(n − 1))
//! random group      point i, field k: u = k-th draw of stream (seed, g·2^40 + i)
//! latin-hypercube   u = (π_k(i) + v)/N,  v = k-th draw of stream (seed, g·2^40 + i),
//!                   π_k a permutation of 0…N−1 drawn from stream (seed, 2^63 + g·2^40 + k)
//! uniform [lo, hi]  lo + u (hi − lo);   log_uniform: exp(ln lo + u (ln hi − ln lo))
//! run seed          first draw of stream (seed, 2^62 + r), shifted right by one bit (0 ≤ s < 2^63)
//! draws             ChaCha8 (rand_chacha) seeded with `seed`, `set_stream(stream)`;
//!                   u = (next_u64 >> 11) · 2^−53 ∈ [0, 1)
//! ```
use super::file::{Field, Sampling, StudyFile};
use crate::analysis::registry::Scenario;
use crate::scenario::load::{merge_scenario, Override};
use crate::{Error, Result};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::path::Path;

/// The kind of a varied field's values (its column type).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ValueKind {
    /// Numbers: a float64 column.
    Number,
    /// Strings: a string column.
    Text,
    /// Booleans: a boolean column.
    Boolean,
}

/// A varied field as a column of the result table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VariedColumn {
    /// Column name.
    pub name: String,
    /// Dotted path in the scenario.
    pub path: String,
    /// Value kind.
    pub kind: ValueKind,
    /// Group index.
    pub group: usize,
}

/// The study expanded into runs.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The study file.
    pub file: StudyFile,
    /// Its label in messages (the file name).
    pub label: String,
    /// The base scenario: model defaults ← scenario file ← `[base]` ← `study.set`.
    pub base: Scenario,
    /// The varied fields, group by group, in file order.
    pub columns: Vec<VariedColumn>,
    /// Per group, per point, the value of each of the group's fields.
    points: Vec<Vec<Vec<toml::Value>>>,
    /// Stride of each group in the run index.
    strides: Vec<usize>,
    runs: usize,
    fingerprint: String,
}

impl Plan {
    /// Reads and expands the study file at `path` (a `scenario` it names is
    /// read relative to the study file's folder).
    pub fn from_file(path: &Path) -> Result<Self> {
        let label = path.display().to_string();
        let text = read_text(path, &label)?;
        Self::from_text(&text, &label, path.parent())
    }

    /// Expands a study given as text, labelled `label` in errors; a
    /// `scenario` it names is read relative to `base_dir` (the current folder
    /// when `None`).
    pub fn from_text(text: &str, label: &str, base_dir: Option<&Path>) -> Result<Self> {
        let file = StudyFile::parse(text, label)?;
        let scenario = match &file.study.scenario {
            Some(name) => {
                let p = base_dir.unwrap_or(Path::new("")).join(name);
                let l = p.display().to_string();
                Some((read_text(&p, &format!("{label}: study.scenario"))?, l))
            }
            None => None,
        };
        Self::new(
            file,
            label,
            scenario.as_ref().map(|(t, l)| (t.as_str(), l.as_str())),
        )
    }

    /// Expands a parsed study; `scenario` is the base scenario's `(text,
    /// label)` when the study names one.
    pub fn new(file: StudyFile, label: &str, scenario: Option<(&str, &str)>) -> Result<Self> {
        file.validate()
            .map_err(|e| crate::scenario::in_file(e, label))?;
        let s = &file.study;
        let in_study = |e: Error| crate::scenario::in_file(e, label);
        let mut base = match scenario {
            Some((text, l)) => Scenario::from_text(&s.model, text, l),
            None => Scenario::example(&s.model),
        }
        .map_err(|e| match e {
            Error::Unsupported {
                value, expected, ..
            } => in_study(Error::Unsupported {
                field: "study.model".into(),
                value,
                expected,
            }),
            e => e,
        })?;
        if !base.model.analyses.contains(&s.analysis.as_str()) {
            return Err(in_study(Error::Unsupported {
                field: "study.analysis".into(),
                value: s.analysis.clone(),
                expected: format!(
                    "one of {} for the {} model",
                    base.model.analyses.join(", "),
                    base.model.name
                ),
            }));
        }
        merge_scenario(&mut base.document, file.base.clone());
        for o in &s.set {
            let o = Override::parse(o)?;
            base.set(&o.path, o.value)?;
        }
        base.label = format!("{label} (base scenario)");
        let mut columns = Vec::new();
        let mut points = Vec::new();
        for (g, group) in file.vary.iter().enumerate() {
            for f in &group.fields {
                columns.push(VariedColumn {
                    name: f.column(),
                    path: f.path.clone(),
                    kind: match &f.values {
                        Some(v) => match v[0] {
                            toml::Value::String(_) => ValueKind::Text,
                            toml::Value::Boolean(_) => ValueKind::Boolean,
                            _ => ValueKind::Number,
                        },
                        None => ValueKind::Number,
                    },
                    group: g,
                });
            }
            points.push(expand_group(group, g, s.seed));
        }
        let mut strides = vec![1; points.len()];
        for g in (0..points.len().saturating_sub(1)).rev() {
            strides[g] = strides[g + 1] * points[g + 1].len();
        }
        let runs = points.iter().map(|p| p.len()).product::<usize>();
        let fingerprint = fingerprint(&file, &base);
        let plan = Plan {
            file,
            label: label.to_string(),
            base,
            columns,
            points,
            strides,
            runs,
            fingerprint,
        };
        // Bad input fails here, before any work: the base and the first run
        // are checked against the model's schema and ranges (a misspelt path
        // is an unknown field).
        plan.base.validate()?;
        plan.scenario(0)?.validate()?;
        Ok(plan)
    }

    /// Number of runs.
    pub fn runs(&self) -> usize {
        self.runs
    }

    /// A hash of everything the rows depend on (model, analysis, the base
    /// document, the varied fields, metrics, series, seed and the geardyn
    /// version), as 16 hex digits: a resumed or merged study must match it.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// The study's name (or its label when unnamed).
    pub fn name(&self) -> &str {
        if self.file.study.name.is_empty() {
            &self.label
        } else {
            &self.file.study.name
        }
    }

    /// The values of the varied fields of run `index`, in column order.
    pub fn values(&self, index: usize) -> Vec<toml::Value> {
        let mut out = Vec::with_capacity(self.columns.len());
        for (g, pts) in self.points.iter().enumerate() {
            let i = (index / self.strides[g]) % pts.len();
            out.extend(pts[i].iter().cloned());
        }
        out
    }

    /// The run's own seed (`study.run_seed_path`), drawn from the stream
    /// `(seed, 2^62 + index)`.
    pub fn run_seed(&self, index: usize) -> u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(self.file.study.seed);
        rng.set_stream((1u64 << 62) + index as u64);
        rng.next_u64() >> 1
    }

    /// The scenario of run `index`: the base with its varied values (and its
    /// run seed) set.
    pub fn scenario(&self, index: usize) -> Result<Scenario> {
        if index >= self.runs {
            return Err(Error::out_of_range(
                "run",
                index as f64,
                "",
                &format!("in [0, {})", self.runs),
            ));
        }
        let mut s = self.base.clone();
        for (c, v) in self.columns.iter().zip(self.values(index)) {
            s.set(&c.path, v)?;
        }
        if let Some(p) = &self.file.study.run_seed_path {
            s.set(p, toml::Value::Integer(self.run_seed(index) as i64))?;
        }
        s.label = format!("{} run {index}", self.label);
        Ok(s)
    }
}

/// Reads a text file of at most 16 MiB.
fn read_text(path: &Path, what: &str) -> Result<String> {
    use std::io::Read;
    let err = |m: String| Error::Scenario {
        file: path.display().to_string(),
        message: m,
    };
    let f = std::fs::File::open(path).map_err(|e| err(format!("cannot read {what}: {e}")))?;
    let mut text = String::new();
    f.take(16 * 1024 * 1024 + 1)
        .read_to_string(&mut text)
        .map_err(|e| err(format!("cannot read {what}: {e}")))?;
    if text.len() > 16 * 1024 * 1024 {
        return Err(err(format!("{what} larger than 16 MiB")));
    }
    Ok(text)
}

/// `u ∈ [0, 1)` from 53 random bits.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn stream(g: usize, i: usize) -> u64 {
    ((g as u64) << 40) + i as u64
}

/// The points of group `g`: per point, the value of each field.
fn expand_group(group: &super::file::Group, g: usize, seed: u64) -> Vec<Vec<toml::Value>> {
    let fields = &group.fields;
    let number = |f: &Field, x: f64| {
        if f.integer {
            toml::Value::Integer(x.round() as i64)
        } else {
            toml::Value::Float(x)
        }
    };
    match group.sampling {
        Sampling::Grid => {
            let n = fields
                .iter()
                .map(|f| f.values.as_ref().map_or(f.points.unwrap_or(2), |v| v.len()))
                .next()
                .unwrap_or(1);
            (0..n)
                .map(|i| {
                    fields
                        .iter()
                        .map(|f| {
                            let m = f.points.unwrap_or(2);
                            let frac = |i: usize| i as f64 / (m - 1) as f64;
                            if let Some(v) = &f.values {
                                match &v[i] {
                                    toml::Value::Integer(k) if !f.integer => {
                                        toml::Value::Integer(*k)
                                    }
                                    toml::Value::Float(x) if f.integer => number(f, *x),
                                    other => other.clone(),
                                }
                            } else if let Some([a, b]) = f.linear {
                                number(f, if i + 1 == m { b } else { a + (b - a) * frac(i) })
                            } else if let Some([a, b]) = f.log {
                                let x = if i + 1 == m {
                                    b
                                } else if i == 0 {
                                    a
                                } else {
                                    (a.ln() + (b.ln() - a.ln()) * frac(i)).exp()
                                };
                                number(f, x)
                            } else {
                                toml::Value::Float(f64::NAN)
                            }
                        })
                        .collect()
                })
                .collect()
        }
        Sampling::Random | Sampling::LatinHypercube => {
            let n = group.samples.unwrap_or(1);
            let permutations: Vec<Vec<usize>> = if group.sampling == Sampling::LatinHypercube {
                (0..fields.len())
                    .map(|k| {
                        let mut rng = ChaCha8Rng::seed_from_u64(seed);
                        rng.set_stream((1u64 << 63) + stream(g, k));
                        let mut p: Vec<usize> = (0..n).collect();
                        // Fisher–Yates with an unbiased bounded draw.
                        for i in (1..n).rev() {
                            let j = bounded(&mut rng, i as u64 + 1) as usize;
                            p.swap(i, j);
                        }
                        p
                    })
                    .collect()
            } else {
                Vec::new()
            };
            (0..n)
                .map(|i| {
                    let mut rng = ChaCha8Rng::seed_from_u64(seed);
                    rng.set_stream(stream(g, i));
                    fields
                        .iter()
                        .enumerate()
                        .map(|(k, f)| {
                            let v = unit(&mut rng);
                            let u = match permutations.get(k) {
                                Some(p) => (p[i] as f64 + v) / n as f64,
                                None => v,
                            };
                            let x = match (f.uniform, f.log_uniform) {
                                (Some([lo, hi]), _) => lo + u * (hi - lo),
                                (_, Some([lo, hi])) => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
                                _ => f64::NAN,
                            };
                            number(f, x)
                        })
                        .collect()
                })
                .collect()
        }
    }
}

/// An unbiased draw in `[0, n)` (rejection of the incomplete last block).
fn bounded(rng: &mut ChaCha8Rng, n: u64) -> u64 {
    let zone = u64::MAX - (u64::MAX % n);
    loop {
        let x = rng.next_u64();
        if x < zone {
            return x % n;
        }
    }
}

/// FNV-1a (64 bit) of the canonical description of the rows.
fn fingerprint(file: &StudyFile, base: &Scenario) -> String {
    let description = serde_json::json!({
        "geardyn": env!("CARGO_PKG_VERSION"),
        "name": file.study.name,
        "model": base.model.name,
        "analysis": file.study.analysis,
        "seed": file.study.seed,
        "run_seed_path": file.study.run_seed_path,
        "base": toml::to_string(&base.document).unwrap_or_default(),
        "vary": file.vary,
        "metric": file.metric,
        "series": file.series,
    });
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in description.to_string().bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: &str = r#"
[study]
model = "spur-pair"
analysis = "time"
seed = 7
[[vary]]
fields = [
  { path = "mesh.half_backlash_um", values = [0.0, 5.0, 10.0] },
  { path = "mesh.transmission_error_um", linear = [1.0, 3.0], points = 3 },
]
[[vary]]
fields = [{ path = "load.pinion_torque", log = [1.0, 100.0], points = 3 }]
[[metric]]
path = "dynamic_factor"
"#;

    #[test]
    fn groups_are_zipped_inside_and_crossed_outside_last_fastest() {
        let p = Plan::from_text(GRID, "g.toml", None).unwrap();
        assert_eq!(p.runs(), 9);
        let f =
            |r: usize| -> Vec<f64> { p.values(r).iter().map(|v| v.as_float().unwrap()).collect() };
        // run 4 = group 0 point 1, group 1 point 1; log midpoint of [1, 100] is 10.
        assert_eq!(f(0), vec![0.0, 1.0, 1.0]);
        assert_eq!(f(2)[2], 100.0);
        let r4 = f(4);
        assert_eq!(&r4[..2], &[5.0, 2.0]);
        assert!((r4[2] - 10.0).abs() < 1e-12, "{r4:?}");
        assert_eq!(f(8), vec![10.0, 3.0, 100.0]);
        let s = p.scenario(4).unwrap();
        assert_eq!(s.document["mesh"]["half_backlash_um"].as_float(), Some(5.0));
        assert!(p.scenario(9).is_err());
    }

    #[test]
    fn latin_hypercube_puts_one_sample_in_every_stratum_and_is_reproducible() {
        let text = r#"
[study]
model = "spur-pair"
analysis = "time"
seed = 11
[[vary]]
sampling = "latin-hypercube"
samples = 50
fields = [
  { path = "mesh.damping_ratio", uniform = [0.02, 0.08] },
  { path = "mesh.stiffness_mean", log_uniform = [2e8, 4e8] },
]
"#;
        let p = Plan::from_text(text, "lhs.toml", None).unwrap();
        let q = Plan::from_text(text, "lhs.toml", None).unwrap();
        assert_eq!(p.fingerprint(), q.fingerprint());
        let mut strata = [vec![false; 50], vec![false; 50]];
        for r in 0..50 {
            let v = p.values(r);
            assert_eq!(v, q.values(r));
            let zeta = v[0].as_float().unwrap();
            let k = v[1].as_float().unwrap();
            let u0 = (zeta - 0.02) / 0.06;
            let u1 = (k / 2e8).ln() / 2f64.ln();
            for (s, u) in strata.iter_mut().zip([u0, u1]) {
                assert!((0.0..1.0).contains(&u));
                let j = (u * 50.0) as usize;
                assert!(!s[j], "stratum {j} twice");
                s[j] = true;
            }
        }
        // Another seed gives other samples.
        let other = Plan::from_text(&text.replace("seed = 11", "seed = 12"), "l", None).unwrap();
        assert_ne!(other.values(0), p.values(0));
        assert_ne!(other.fingerprint(), p.fingerprint());
    }

    #[test]
    fn random_samples_are_uniform_on_average() {
        // Mean of N uniform draws on [0, 1): 1/2 ± sqrt(1/12/N) (CLT); N = 4000, 5σ.
        let text = r#"
[study]
model = "spur-pair"
analysis = "time"
seed = 3
[[vary]]
sampling = "random"
samples = 4000
fields = [{ path = "mesh.damping_ratio", uniform = [0.0, 1.0] }]
"#;
        let p = Plan::from_text(text, "r.toml", None).unwrap();
        let mean = (0..4000)
            .map(|r| p.values(r)[0].as_float().unwrap())
            .sum::<f64>()
            / 4000.0;
        assert!(
            (mean - 0.5).abs() < 5.0 * (1.0 / 12.0 / 4000.0_f64).sqrt(),
            "{mean}"
        );
        assert_ne!(p.run_seed(0), p.run_seed(1));
    }

    #[test]
    fn bad_studies_name_the_field() {
        let cases = [
            (
                GRID.replace("points = 3 },\n]", "points = 4 },\n]"),
                "vary[0].fields[1]",
            ),
            (GRID.replace("\"time\"", "\"nope\""), "study.analysis"),
            (GRID.replace("\"spur-pair\"", "\"gearbox\""), "study.model"),
            (
                GRID.replace("log = [1.0, 100.0]", "log = [0.0, 100.0]"),
                "vary[1].fields[0].log[0]",
            ),
            (
                GRID.replace("mesh.half_backlash_um", "mesh.half_backlash"),
                "half_backlash",
            ),
            (
                GRID.replace("[0.0, 5.0, 10.0]", "[-1.0, 5.0, 10.0]"),
                "half_backlash_um",
            ),
            (
                GRID.replace("seed = 7", "seed = 7\nchunk_runs = 0"),
                "study.chunk_runs",
            ),
            (
                GRID.replace(
                    "path = \"dynamic_factor\"",
                    "path = \"dynamic_factor\"\nname = \"status\"",
                ),
                "metric[0].name",
            ),
            (GRID.replace("seed = 7", "sed = 7"), "sed"),
        ];
        for (text, needle) in cases {
            let e = Plan::from_text(&text, "bad.toml", None).unwrap_err();
            assert!(e.is_input());
            let m = e.to_string();
            assert!(
                m.contains(needle) && m.contains("bad.toml"),
                "{needle}: {m}"
            );
        }
    }
}
