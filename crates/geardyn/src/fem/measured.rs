//! Measured modes (UFF 55, UFF 58 by peak picking, or CSV) and their comparison with
//! FE modes in the layout of seed 001's Tables 1–2 (frequency errors, MAC).
//!
//! ```text
//! CSV layout: a header  mode,frequency_hz,<point>:<dir>,…   (dir x, y or z; point a
//!             sensor name of the housing file, or a UFF node number)
//!             then one row per mode: its number, frequency [Hz] and shape values
//! comparison: order by order   ε_k = |f_test,k − f_FE,k| / f_FE,k   (seed 001 Table 1)
//!             MAC[i, j] = (φ_test,iᵀ φ_FE,j)² / (|φ_test,i|² |φ_FE,j|²)  at the measured
//!             coordinates (Table 2 is the test auto-MAC; here test × FE as well)
//! ```
use super::uff::UffFile;
use crate::modal::{frequency_pairs_relative, mac_matrix, pair_by_mac, RelativeTo};
use crate::{Error, Result};

/// Measured (or any reference) modes at a set of coordinates.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeasuredModes {
    /// Natural frequencies [Hz].
    pub frequencies_hz: Vec<f64>,
    /// Measurement points (sensor names or `node N`), one per coordinate.
    pub points: Vec<String>,
    /// Direction of each coordinate: 0 x, 1 y, 2 z (global).
    pub directions: Vec<usize>,
    /// Shapes, `coordinates × modes` column-major.
    pub shapes: Vec<f64>,
}

impl MeasuredModes {
    /// Number of coordinates.
    pub fn coordinates(&self) -> usize {
        self.points.len()
    }

    /// From UFF dataset 55 shapes; `name_of(node)` gives the point name of a UFF node.
    /// Every mode must list the same nodes.
    pub fn from_uff55(file: &UffFile, name_of: &dyn Fn(i64) -> String) -> Result<Self> {
        let Some(first) = file.modes.first() else {
            return Err(Error::fem("the UFF file has no dataset 55 (mode shapes)"));
        };
        let mut points = Vec::new();
        let mut directions = Vec::new();
        for &n in &first.nodes {
            for d in 0..3 {
                points.push(name_of(n));
                directions.push(d);
            }
        }
        let mut shapes = Vec::new();
        for m in &file.modes {
            if m.nodes != first.nodes {
                return Err(Error::fem(format!(
                    "UFF mode {} lists other nodes than mode {}",
                    m.mode, first.mode
                )));
            }
            for v in &m.values {
                shapes.extend_from_slice(v);
            }
        }
        Ok(Self {
            frequencies_hz: file.modes.iter().map(|m| m.frequency_hz).collect(),
            points,
            directions,
            shapes,
        })
    }

    /// From UFF dataset 58 FRFs by peak picking ([`super::uff::pick_modes`]).
    pub fn from_uff58(
        file: &UffFile,
        count: usize,
        name_of: &dyn Fn(i64) -> String,
    ) -> Result<Self> {
        let (frequencies_hz, coords, shapes) = super::uff::pick_modes(&file.functions, count)?;
        let mut directions = Vec::new();
        for &(_, d) in &coords {
            if !(1..=3).contains(&d) {
                return Err(Error::fem(format!(
                    "FRF response direction {d} is not a translation (1, 2, 3)"
                )));
            }
            directions.push(d as usize - 1);
        }
        Ok(Self {
            frequencies_hz,
            points: coords.iter().map(|c| name_of(c.0)).collect(),
            directions,
            shapes,
        })
    }

    /// From the CSV layout of the module docs; `file` labels errors (with the line).
    pub fn from_csv(text: &str, file: &str) -> Result<Self> {
        let e = |line: usize, m: String| Error::Scenario {
            file: file.to_string(),
            message: format!("line {line}: {m}"),
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
        let (hl, header) = lines.next().ok_or_else(|| e(1, "empty file".into()))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        if cols.len() < 3 || cols[0] != "mode" || cols[1] != "frequency_hz" {
            return Err(e(
                hl + 1,
                "the header must start with mode,frequency_hz and name at least one coordinate"
                    .into(),
            ));
        }
        let mut points = Vec::new();
        let mut directions = Vec::new();
        for c in &cols[2..] {
            let (p, d) = c
                .rsplit_once(':')
                .ok_or_else(|| e(hl + 1, format!("column \"{c}\" is not <point>:<x|y|z>")))?;
            let d = match d {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => {
                    return Err(e(
                        hl + 1,
                        format!("column \"{c}\": direction must be x, y or z"),
                    ))
                }
            };
            points.push(p.to_string());
            directions.push(d);
        }
        let mut frequencies_hz = Vec::new();
        let mut shapes = Vec::new();
        for (k, l) in lines {
            let v: Vec<&str> = l.split(',').map(str::trim).collect();
            if v.len() != cols.len() {
                return Err(e(
                    k + 1,
                    format!("{} fields, the header has {}", v.len(), cols.len()),
                ));
            }
            let num = |s: &str, what: &str| {
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| e(k + 1, format!("{what} \"{s}\" is not a finite number")))
            };
            let f = num(v[1], "frequency_hz")?;
            if !(f > 0.0) {
                return Err(e(k + 1, format!("frequency_hz = {f} Hz must be > 0")));
            }
            frequencies_hz.push(f);
            for (j, s) in v[2..].iter().enumerate() {
                shapes.push(num(s, cols[2 + j])?);
            }
        }
        if frequencies_hz.is_empty() {
            return Err(e(hl + 2, "no mode rows".into()));
        }
        Ok(Self {
            frequencies_hz,
            points,
            directions,
            shapes,
        })
    }
}

/// One row of the frequency table (seed 001 Table 1 layout).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrequencyRow {
    /// 1-based order.
    pub order: usize,
    /// Test frequency [Hz].
    pub test_hz: f64,
    /// FE frequency [Hz].
    pub fe_hz: f64,
    /// Relative error [%] (divided by the FE frequency, as the seed prints it).
    pub error_percent: f64,
}

/// A test mode paired with the FE mode of highest MAC.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MacRow {
    /// 1-based test mode.
    pub test_mode: usize,
    /// 1-based FE mode (counting elastic modes).
    pub fe_mode: usize,
    /// MAC [-].
    pub mac: f64,
    /// Test frequency [Hz].
    pub test_hz: f64,
    /// FE frequency [Hz].
    pub fe_hz: f64,
    /// Relative error [%] (divided by the FE frequency).
    pub error_percent: f64,
}

/// Test against FE: Table 1 rows, the MAC matrix (test × FE) and the MAC pairing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeComparison {
    /// Order-by-order table over the first `min(test, FE)` modes.
    pub frequencies: Vec<FrequencyRow>,
    /// MAC, row-major `test modes × FE modes` [-].
    pub mac: Vec<f64>,
    /// Number of FE modes in the MAC matrix.
    pub fe_modes: usize,
    /// Each test mode with its best FE mode.
    pub pairs: Vec<MacRow>,
    /// Auto-MAC of the test shapes (Table 2), row-major.
    pub test_auto_mac: Vec<f64>,
}

/// Compares `test` modes with FE modes given at the same coordinates
/// (`fe_shapes`: `coordinates × fe_hz.len()` column-major).
pub fn compare(test: &MeasuredModes, fe_hz: &[f64], fe_shapes: &[f64]) -> Result<ModeComparison> {
    let nc = test.coordinates();
    let nt = test.frequencies_hz.len();
    let nf = fe_hz.len();
    let modal = |e: crate::modal::ModalError| Error::fem(format!("mode comparison: {e}"));
    let k = nt.min(nf);
    let pairs = frequency_pairs_relative(&test.frequencies_hz[..k], &fe_hz[..k], RelativeTo::Model)
        .map_err(modal)?;
    let mac = mac_matrix(&test.shapes, nt, fe_shapes, nf, nc).map_err(modal)?;
    let best = pair_by_mac(&mac, &test.frequencies_hz, fe_hz, RelativeTo::Model).map_err(modal)?;
    let auto = mac_matrix(&test.shapes, nt, &test.shapes, nt, nc).map_err(modal)?;
    Ok(ModeComparison {
        frequencies: pairs
            .iter()
            .map(|p| FrequencyRow {
                order: p.order,
                test_hz: p.reference_hz,
                fe_hz: p.model_hz,
                error_percent: p.percent(),
            })
            .collect(),
        mac,
        fe_modes: nf,
        pairs: best
            .iter()
            .map(|p| MacRow {
                test_mode: p.reference_mode + 1,
                fe_mode: p.model_mode + 1,
                mac: p.mac,
                test_hz: p.reference_hz,
                fe_hz: p.model_hz,
                error_percent: 100.0 * p.rel_error,
            })
            .collect(),
        test_auto_mac: auto,
    })
}

/// Modes picked from a UFF file of FRFs only (dataset 58) when the caller gives no
/// count: the six of seed 001's Table 1.
pub const DEFAULT_PICKED_MODES: usize = 6;

/// Which layout a mode file is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ModeFileFormat {
    /// Universal File Format, datasets 55 (shapes) or 58 (FRFs, peak-picked).
    Uff,
    /// CSV with a column `hz` (geardyn's `modes.csv`, `modes-compare`'s layout).
    CsvHz,
    /// CSV `mode,frequency_hz,<point>:<x|y|z>,…` (the measured-mode layout above).
    CsvMeasured,
}

/// The format of a mode file, by extension (`.uff`, `.unv`: UFF; `.csv`: CSV)
/// and else by content (a line holding only `-1`, the UFF dataset delimiter,
/// before any comma: UFF). A CSV whose header starts `mode,frequency_hz` is the
/// measured layout, any other the `hz` layout.
pub fn mode_file_format(path: Option<&std::path::Path>, text: &str) -> ModeFileFormat {
    let ext = path
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let csv_kind = || {
        let h: Vec<&str> = first.split(',').map(|c| c.trim()).collect();
        if h.len() >= 2 && h[0] == "mode" && h[1] == "frequency_hz" {
            ModeFileFormat::CsvMeasured
        } else {
            ModeFileFormat::CsvHz
        }
    };
    match ext.as_deref() {
        Some("uff") | Some("unv") => ModeFileFormat::Uff,
        Some("csv") => csv_kind(),
        _ => {
            for l in text.lines() {
                let t = l.trim();
                if t == "-1" {
                    return ModeFileFormat::Uff;
                }
                if t.contains(',') {
                    break;
                }
            }
            csv_kind()
        }
    }
}

/// Measured modes as a [`crate::modal::ModeTable`] (frequencies and shapes over
/// named coordinates `<point>:<x|y|z>`).
pub fn to_mode_table(m: &MeasuredModes) -> crate::modal::ModeTable {
    let c = m.coordinates();
    let dir = ["x", "y", "z"];
    crate::modal::ModeTable {
        hz: m.frequencies_hz.clone(),
        coordinates: m
            .points
            .iter()
            .zip(&m.directions)
            .map(|(p, &d)| format!("{p}:{}", dir[d.min(2)]))
            .collect(),
        shapes: (0..m.frequencies_hz.len())
            .map(|j| m.shapes[j * c..(j + 1) * c].to_vec())
            .collect(),
    }
}

/// Parses a mode file of any supported format ([`mode_file_format`]) into a
/// [`crate::modal::ModeTable`]: UFF 55 shapes, or UFF 58 FRFs peak-picked to `count`
/// modes (default [`DEFAULT_PICKED_MODES`]), with coordinates `<node>:<x|y|z>` (UFF
/// node numbers); the measured CSV layout with coordinates `<point>:<x|y|z>`; or a
/// CSV with a column `hz` ([`crate::modal::parse_mode_csv`]). `label` names the input in errors.
pub fn parse_mode_table(
    text: &str,
    label: &str,
    path: Option<&std::path::Path>,
    count: Option<usize>,
) -> Result<crate::modal::ModeTable> {
    let in_file = |e: Error| crate::scenario::in_file(e, label);
    match mode_file_format(path, text) {
        ModeFileFormat::CsvHz => crate::modal::parse_mode_csv(text, label),
        ModeFileFormat::CsvMeasured => Ok(to_mode_table(&MeasuredModes::from_csv(text, label)?)),
        ModeFileFormat::Uff => {
            let u = super::uff::read(text, label)?;
            let name = |n: i64| n.to_string();
            let m = if !u.modes.is_empty() {
                MeasuredModes::from_uff55(&u, &name).map_err(in_file)?
            } else if !u.functions.is_empty() {
                MeasuredModes::from_uff58(&u, count.unwrap_or(DEFAULT_PICKED_MODES), &name)
                    .map_err(in_file)?
            } else {
                return Err(Error::Scenario {
                    file: label.to_string(),
                    message: "no UFF dataset 55 (mode shapes) or 58 (FRFs) in the file".into(),
                });
            };
            Ok(to_mode_table(&m))
        }
    }
}

/// Reads a mode file (UFF 55/58 or CSV, by extension or content) into a
/// [`crate::modal::ModeTable`] for `modes-compare` (see [`parse_mode_table`]).
pub fn read_mode_table(
    path: &std::path::Path,
    count: Option<usize>,
) -> Result<crate::modal::ModeTable> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
        file: label.clone(),
        message: format!("cannot read: {e}"),
    })?;
    parse_mode_table(&text, &label, Some(path), count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_reads_and_reports_bad_fields() {
        let text = "mode,frequency_hz,p4:y,p5:y\n1,1200.54,1.0,0.5\n2,1618.75,-0.3,1.0\n";
        let m = MeasuredModes::from_csv(text, "t.csv").unwrap();
        assert_eq!(m.frequencies_hz, vec![1200.54, 1618.75]);
        assert_eq!(m.points, vec!["p4", "p5"]);
        assert_eq!(m.directions, vec![1, 1]);
        assert_eq!(m.shapes, vec![1.0, 0.5, -0.3, 1.0]);
        let e = MeasuredModes::from_csv("mode,frequency_hz,p4:q\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv: line 1") && e.contains("x, y or z"),
            "{e}"
        );
        let e = MeasuredModes::from_csv("mode,frequency_hz,p:x\n1,-3,1\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("> 0"), "{e}");
    }

    #[test]
    fn comparison_reproduces_seed_table_1_errors() {
        // Seed 001 Table 1: test vs FE frequencies and the printed errors (3.02 % … 5.84 %),
        // which divide by the FE frequency.
        let test = [1200.54, 1618.75, 1771.29, 2280.14, 2540.37, 3014.78];
        let fe = [1165.32, 1725.21, 1823.56, 2108.96, 2395.41, 3201.83];
        let printed = [3.02, 6.17, 2.87, 8.12, 6.05, 5.84];
        // Orthogonal unit shapes on 6 coordinates: MAC = identity.
        let mut shapes = vec![0.0; 36];
        for j in 0..6 {
            shapes[j * 6 + j] = 1.0;
        }
        let m = MeasuredModes {
            frequencies_hz: test.to_vec(),
            points: (0..6).map(|i| format!("p{i}")).collect(),
            directions: vec![0; 6],
            shapes: shapes.clone(),
        };
        let c = compare(&m, &fe, &shapes).unwrap();
        for (row, p) in c.frequencies.iter().zip(printed) {
            assert!((row.error_percent - p).abs() < 0.005, "{row:?} vs {p}");
        }
        assert!(c
            .pairs
            .iter()
            .all(|p| p.test_mode == p.fe_mode && (p.mac - 1.0).abs() < 1e-12));
    }

    #[test]
    fn mode_files_read_by_extension_or_content_into_a_mode_table() {
        use super::super::uff::{write55, write58, UffFunction, UffMode};
        // UFF 55: two modes at nodes 4 and 5, read back with coordinates `<node>:<dir>`.
        let modes: Vec<UffMode> = (0..2)
            .map(|j| UffMode {
                mode: j + 1,
                frequency_hz: [1200.54, 1618.75][j as usize],
                damping_ratio: 0.0,
                nodes: vec![4, 5],
                values: vec![[1.0, 0.5 * j as f64, 0.0], [0.0, 1.0, -0.25]],
            })
            .collect();
        let text = write55(&modes, "test");
        for path in [Some(std::path::Path::new("t.uff")), None] {
            assert_eq!(mode_file_format(path, &text), ModeFileFormat::Uff);
            let t = parse_mode_table(&text, "t.uff", path, None).unwrap();
            assert_eq!(t.hz, vec![1200.54, 1618.75]);
            assert_eq!(t.coordinates[..4], ["4:x", "4:y", "4:z", "5:x"]);
            assert_eq!(t.shapes[1][1], 0.5);
            assert_eq!(t.shapes[0][5], -0.25);
        }
        // UFF 58 only: receptances of two modes (modal superposition, closed form),
        // H_i(ω) = Σ_r φ_r,i φ_r,ref / (ω_r² − ω² + 2 i ζ ω_r ω), peak-picked to 2 modes.
        let (f_r, zeta) = ([100.0, 250.0], 0.01);
        let phi = [[1.0, 0.6], [0.8, -1.0]];
        let abscissa: Vec<f64> = (0..1001).map(|k| 50.0 + 0.25 * k as f64).collect();
        let functions: Vec<UffFunction> = (0..2)
            .map(|i| UffFunction {
                function_type: 4,
                name: format!("H{i}"),
                response: (i as i64 + 1, 2),
                reference: (1, 2),
                abscissa: abscissa.clone(),
                data: abscissa
                    .iter()
                    .map(|&f| {
                        let w = std::f64::consts::TAU * f;
                        let mut h = (0.0, 0.0);
                        for r in 0..2 {
                            let wr = std::f64::consts::TAU * f_r[r];
                            let (a, b) = (wr * wr - w * w, 2.0 * zeta * wr * w);
                            let g = phi[r][i] * phi[r][0] / (a * a + b * b);
                            h.0 += g * a;
                            h.1 -= g * b;
                        }
                        h
                    })
                    .collect(),
            })
            .collect();
        let text = write58(&functions);
        let path = std::path::Path::new("frf.unv");
        let t = parse_mode_table(&text, "frf.unv", Some(path), Some(2)).unwrap();
        assert_eq!(t.coordinates, ["1:y", "2:y"]);
        for (a, b) in t.hz.iter().zip(f_r) {
            assert!((a - b).abs() <= 0.25, "{a} vs {b} Hz");
        }
        // CSV, both layouts, by extension and by content.
        let measured = "mode,frequency_hz,point_4:y\n1,1200.54,1.0\n";
        let t = parse_mode_table(measured, "m.csv", None, None).unwrap();
        assert_eq!((t.hz[0], t.coordinates[0].as_str()), (1200.54, "point_4:y"));
        let hz = "order,hz,q1\n1,10,1\n";
        let t = parse_mode_table(hz, "m.csv", Some(std::path::Path::new("m.csv")), None).unwrap();
        assert_eq!((t.hz[0], t.coordinates[0].as_str()), (10.0, "q1"));
        let e = parse_mode_table("    -1\n   151\n    -1\n", "x.uff", None, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.uff") && e.contains("55"), "{e}");
    }
}
