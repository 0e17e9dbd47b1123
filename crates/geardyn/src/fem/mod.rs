//! Finite-element models of flexible housings (issue 17): Gmsh meshes in, modes,
//! Craig–Bampton bodies and test comparisons out.
//!
//! A guided tour, in the order the data flows:
//!
//! | step | file | entry points |
//! | --- | --- | --- |
//! | read a Gmsh `.msh` 4.1 mesh (ASCII/binary) with physical groups | `gmsh.rs` | [`gmsh::Mesh`] |
//! | reference elements in Gmsh node order, Gauss rules | `shape.rs`, `quadrature.rs` | [`shape::Reference`] |
//! | tet4/tet10/hex8/hex20/hex27 stiffness and consistent mass | `solid.rs` | [`solid::SolidElement`], [`solid::Material`] |
//! | sparse assembly, clamps, spring supports, area weights | `model.rs`, `sparse.rs` | [`model::FeModel`] |
//! | lowest modes, shift-invert block Lanczos | `lanczos.rs` | [`lanczos::lanczos`] |
//! | mode shapes for ParaView | `vtu.rs` | [`vtu::write_vtu`] |
//! | Craig–Bampton with distributing couplings | `craig_bampton.rs` | [`craig_bampton::craig_bampton`] |
//! | measured modes (UFF 55/58, CSV), Tables 1–2 | `uff.rs`, `measured.rs` | [`measured::compare`] |
//! | the housing scenario file → results | here | [`modes`], [`reduce`], [`compare_with_test`] |
//! | the housing coupled to a planetary train: modes, transient, housing sensors | `couple.rs` | [`couple::couple`], [`couple::couple_modes`], [`couple::couple_time`] |
//!
//! ## Conventions
//! * SI inside: m, kg, s, N, Pa; eigenvalues `λ = ω²` [rad²/s²], frequencies in Hz
//!   where the name says `_hz`. The mesh is scaled by `mesh_unit_m` once, on reading.
//! * DOFs: 3 per node (x, y, z), node-major, numbered over the nodes of solid elements
//!   in mesh order; clamped nodes carry no DOF.
//! * Mode shapes are mass-normalised (`φᵀ M φ = 1`, units 1/√kg) with their largest
//!   entry positive.
//! * Master nodes of interfaces carry `ux uy uz rx ry rz` [m, rad], global axes.
//! * Everything is deterministic: the Lanczos start block is seeded, the dense kernels
//!   are sequential, and the sparse factorisation gives the same numbers for any thread
//!   count (tested).
pub mod couple;
pub mod craig_bampton;
pub mod gmsh;
pub mod lanczos;
pub mod measured;
pub mod model;
pub mod quadrature;
pub mod sections;
pub mod shape;
pub mod solid;
pub mod sparse;
pub mod uff;
pub mod vtu;

use crate::scenario::housing::HousingFile;
use crate::{Error, Result};
use craig_bampton::{craig_bampton, Coupling, ReducedBody};
use gmsh::Mesh;
use lanczos::{lanczos, LanczosStats, SparseShiftInvert};
use measured::{MeasuredModes, ModeComparison};
use model::FeModel;
use std::path::Path;

/// A housing ready to analyse: its mesh and assembled model.
#[derive(Debug, Clone)]
pub struct Housing {
    /// The mesh as read.
    pub mesh: Mesh,
    /// The assembled model.
    pub model: FeModel,
}

/// Validates the file, reads the mesh and assembles `K` and `M`.
pub fn load(file: &HousingFile) -> Result<Housing> {
    file.validate()?;
    let path = file.resolve_mesh()?;
    let mesh = Mesh::read(&path)?;
    // Every group the file names must be a physical group of the mesh (dotted path in the error).
    let groups = file
        .material
        .iter()
        .enumerate()
        .map(|(k, m)| (format!("material[{k}].group"), &m.group))
        .chain(
            file.support
                .iter()
                .enumerate()
                .map(|(k, s)| (format!("support[{k}].group"), &s.group)),
        )
        .chain(
            file.mass
                .iter()
                .enumerate()
                .map(|(k, m)| (format!("mass[{k}].group"), &m.group)),
        )
        .chain(
            file.interface
                .iter()
                .enumerate()
                .map(|(k, i)| (format!("interface[{k}].group"), &i.group)),
        )
        .chain(
            file.sensor
                .iter()
                .enumerate()
                .map(|(k, s)| (format!("sensor[{k}].group"), &s.group)),
        );
    for (field, group) in groups {
        if mesh.physical_group(group).is_none() {
            let names: Vec<&str> = mesh
                .physical_names
                .iter()
                .map(|p| p.name.as_str())
                .collect();
            return Err(Error::Scenario {
                file: file.label.clone(),
                message: format!(
                    "{field} = \"{group}\" is not a physical group of {} (groups: {})",
                    file.mesh,
                    names.join(", ")
                ),
            });
        }
    }
    let model = FeModel::assemble(&mesh, &file.model_spec())
        .map_err(|e| crate::scenario::in_file(e, &file.label))?;
    Ok(Housing { mesh, model })
}

/// The shape of one mode at a sensor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensorShape {
    /// Sensor name.
    pub name: String,
    /// Mesh node used (0-based).
    pub node: usize,
    /// Node position [m].
    pub position_m: [f64; 3],
    /// `[φ_x, φ_y, φ_z]` per mode [1/√kg].
    pub shapes: Vec<[f64; 3]>,
}

/// How a mode moves the housing about its axis (x): the share of the nodal
/// displacement energy in each circumferential harmonic of each cylindrical component.
///
/// ```text
/// θ = atan2(z, y),  u_r = u_y cos θ + u_z sin θ,  u_t = −u_y sin θ + u_z cos θ,  u_a = u_x
/// share(c, n) = |Σ_nodes u_c e^{−i n θ}|² (2 − δ_n0) / (N_eff Σ_nodes |u|²)
/// N_eff = (Σ |u|²)² / Σ |u|⁴   (participation number: about the count of nodes that move,
///                               so a pattern confined to a wall or the casing still scores)
/// kind: the largest share, read as  (u_a, 0) axial compression,  (u_t, 0) torsion,
///       (u_r, 0) breathing,  (any, 1) bending,  (u_r or u_t, n ≥ 2) shell n;  f ≈ 0 rigid body;
///       a largest share below 0.25 means the motion is not a global pattern about the
///       axis: `local`, located by `peak_position_m` (feet, walls, ribs)
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeKind {
    /// `rigid body`, `bending`, `torsion`, `axial compression`, `breathing`, `shell n=2`, …
    pub kind: String,
    /// The largest share [-].
    pub share: f64,
    /// Position of the node with the largest displacement [m].
    pub peak_position_m: [f64; 3],
}

/// Result of [`modes`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct HousingModes {
    /// Mesh nodes.
    pub nodes: usize,
    /// DOFs.
    pub dofs: usize,
    /// Solid elements by type name.
    pub elements: Vec<(String, usize)>,
    /// Solid volume [m³].
    pub volume_m3: f64,
    /// Total mass [kg].
    pub mass_kg: f64,
    /// Shift `σ` [rad²/s²].
    pub shift: f64,
    /// Natural frequencies [Hz] (0 for rigid-body modes).
    pub frequencies_hz: Vec<f64>,
    /// Eigenvalues `λ = ω²` [rad²/s²].
    pub eigenvalues: Vec<f64>,
    /// Relative residuals `‖Kφ − λMφ‖ / (‖Kφ‖ + max(|λ|, |σ|) ‖Mφ‖)` [-].
    pub residuals: Vec<f64>,
    /// Modes with `λ ≤ 1e-6 |σ|` (rigid-body).
    pub rigid_body_modes: usize,
    /// Kind of each mode.
    pub kinds: Vec<ModeKind>,
    /// Global type of each mode by rigid cross-sections ([`sections`], [`SECTION_SLABS`] slabs).
    pub sections: Vec<sections::SectionShares>,
    /// Mode shapes at the sensors.
    pub sensors: Vec<SensorShape>,
    /// Each sensor's UFF node number, when the housing file gives one.
    pub sensor_uff_nodes: Vec<(String, Option<i64>)>,
    /// Lanczos work.
    pub lanczos: LanczosStats,
    /// Entries of the Cholesky factor of `K − σM`.
    pub factor_entries: usize,
    /// The model (for output).
    #[serde(skip)]
    pub model: FeModel,
    /// Shapes, `dofs × modes` column-major.
    #[serde(skip)]
    pub shapes: Vec<f64>,
}

impl HousingModes {
    /// Writes the mode shapes as `.vtu` (one point-data vector per mode).
    pub fn write_vtu(&self, path: &Path) -> Result<()> {
        let n = self.dofs;
        let named: Vec<(String, &[f64])> = (0..self.frequencies_hz.len())
            .map(|j| {
                (
                    vtu::mode_name(j, self.frequencies_hz[j]),
                    &self.shapes[j * n..(j + 1) * n],
                )
            })
            .collect();
        vtu::write_vtu(path, &self.model, &named)
    }

    /// The elastic modes' frequencies [Hz] and shapes at the coordinates of `test`
    /// (`coordinates × elastic modes`), by sensor name.
    pub fn at_coordinates(&self, test: &MeasuredModes) -> Result<(Vec<f64>, Vec<f64>)> {
        let elastic: Vec<usize> = (self.rigid_body_modes..self.frequencies_hz.len()).collect();
        let mut shapes = Vec::with_capacity(elastic.len() * test.coordinates());
        for &j in &elastic {
            for (p, &d) in test.points.iter().zip(&test.directions) {
                let s = self.sensors.iter().find(|s| &s.name == p).ok_or_else(|| {
                    Error::fem(format!(
                        "measured point \"{p}\" is not a [[sensor]] of the housing file (sensors: {})",
                        self.sensors.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
                    ))
                })?;
                shapes.push(s.shapes[j][d]);
            }
        }
        Ok((
            elastic.iter().map(|&j| self.frequencies_hz[j]).collect(),
            shapes,
        ))
    }
}

/// Slabs along the axis for the section decomposition of [`modes`] ([`sections`]):
/// 12 slabs of 35 mm on the 420 mm representative housing, so each end wall (25 mm) and
/// the diaphragm fall mostly in one slab.
pub const SECTION_SLABS: usize = 12;

/// The lowest `file.modes` modes of the housing (free–free, clamped or on springs).
pub fn modes(file: &HousingFile) -> Result<HousingModes> {
    let h = load(file)?;
    modes_of(&h, file)
}

/// [`modes`] of an already loaded housing.
pub fn modes_of(h: &Housing, file: &HousingFile) -> Result<HousingModes> {
    let model = &h.model;
    let options = file.lanczos(file.modes);
    let mut op = SparseShiftInvert::new(
        &model.pattern,
        &model.stiffness,
        &model.mass,
        options.shift,
        file.threads,
        options.block_size,
    )
    .map_err(|e| crate::scenario::in_file(e, &file.label))?;
    let factor_entries = op.factor_entries();
    let found = lanczos(&mut op, &options).map_err(|e| crate::scenario::in_file(e, &file.label))?;
    drop(op);
    let n = model.n_dof;
    let (mut kphi, mut mphi) = (vec![0.0; n], vec![0.0; n]);
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut residuals = Vec::new();
    for (j, &l) in found.eigenvalues.iter().enumerate() {
        let phi = &found.shapes[j * n..(j + 1) * n];
        model.stiffness_times(phi, &mut kphi);
        model.mass_times(phi, &mut mphi);
        let r: f64 = kphi
            .iter()
            .zip(&mphi)
            .map(|(k, m)| (k - l * m).powi(2))
            .sum::<f64>()
            .sqrt();
        // λ_ref = max(|λ|, |σ|) keeps the measure meaningful for rigid-body modes (λ ≈ 0).
        let lref = l.abs().max(options.shift.abs());
        residuals.push(r / (norm(&kphi) + lref * norm(&mphi)).max(f64::MIN_POSITIVE));
    }
    let rigid_tol = 1e-6 * options.shift.abs().max(1e-300);
    let rigid_body_modes = found
        .eigenvalues
        .iter()
        .filter(|&&l| l <= rigid_tol)
        .count();
    let frequencies_hz: Vec<f64> = found
        .eigenvalues
        .iter()
        .map(|&l| {
            if l <= rigid_tol {
                0.0
            } else {
                l.sqrt() / (2.0 * std::f64::consts::PI)
            }
        })
        .collect();
    let kinds = (0..found.eigenvalues.len())
        .map(|j| {
            classify(
                model,
                &found.shapes[j * n..(j + 1) * n],
                frequencies_hz[j] == 0.0,
            )
        })
        .collect();
    let basis = sections::SectionBasis::new(model, SECTION_SLABS)?;
    let sections = (0..found.eigenvalues.len())
        .map(|j| {
            basis.shares(
                model,
                &found.shapes[j * n..(j + 1) * n],
                frequencies_hz[j] == 0.0,
            )
        })
        .collect();
    drop(basis);
    let mut sensors = Vec::new();
    for s in &file.sensor {
        let node = *h
            .mesh
            .group_nodes(&s.group)
            .map_err(|e| crate::scenario::in_file(e, &file.label))?
            .first()
            .ok_or_else(|| {
                Error::fem(format!(
                    "sensor \"{}\": group \"{}\" has no node",
                    s.name, s.group
                ))
            })?;
        let d = model.dof_of[node];
        sensors.push(SensorShape {
            name: s.name.clone(),
            node,
            position_m: model.positions[node],
            shapes: (0..found.eigenvalues.len())
                .map(|j| match d {
                    Some(d) => [
                        found.shapes[j * n + d],
                        found.shapes[j * n + d + 1],
                        found.shapes[j * n + d + 2],
                    ],
                    None => [0.0; 3],
                })
                .collect(),
        });
    }
    let mut elements: Vec<(String, usize)> = Vec::new();
    for c in &model.cells {
        let name = shape::Reference::of_gmsh(c.gmsh_type)
            .map_or("?", |r| r.name)
            .to_string();
        match elements.iter_mut().find(|e| e.0 == name) {
            Some(e) => e.1 += 1,
            None => elements.push((name, 1)),
        }
    }
    Ok(HousingModes {
        nodes: model.positions.len(),
        dofs: n,
        elements,
        volume_m3: model.volume,
        mass_kg: model.total_mass,
        shift: options.shift,
        frequencies_hz,
        eigenvalues: found.eigenvalues,
        residuals,
        rigid_body_modes,
        kinds,
        sections,
        sensors,
        sensor_uff_nodes: file
            .sensor
            .iter()
            .map(|s| (s.name.clone(), s.uff_node))
            .collect(),
        lanczos: found.stats,
        factor_entries,
        model: model.clone(),
        shapes: found.shapes,
    })
}

/// The kind of a mode (see [`ModeKind`]); the axis is x through the origin.
pub fn classify(model: &FeModel, shape: &[f64], rigid: bool) -> ModeKind {
    let mut peak = (0.0f64, [0.0; 3]);
    for (v, d) in model.dof_of.iter().enumerate() {
        if let Some(d) = *d {
            let a = shape[d] * shape[d] + shape[d + 1] * shape[d + 1] + shape[d + 2] * shape[d + 2];
            if a > peak.0 {
                peak = (a, model.positions[v]);
            }
        }
    }
    if rigid {
        return ModeKind {
            kind: "rigid body".into(),
            share: 1.0,
            peak_position_m: peak.1,
        };
    }
    const HARMONICS: usize = 5;
    let mut acc = [[(0.0f64, 0.0f64); HARMONICS]; 3];
    let (mut total, mut fourth) = (0.0f64, 0.0f64);
    for (v, d) in model.dof_of.iter().enumerate() {
        let Some(d) = *d else { continue };
        let p = model.positions[v];
        let th = p[2].atan2(p[1]);
        let (c, s) = (th.cos(), th.sin());
        let u = [shape[d], shape[d + 1], shape[d + 2]];
        let comps = [u[1] * c + u[2] * s, -u[1] * s + u[2] * c, u[0]];
        for (k, &val) in comps.iter().enumerate() {
            for n in 0..HARMONICS {
                let a = n as f64 * th;
                acc[k][n].0 += val * a.cos();
                acc[k][n].1 += val * a.sin();
            }
        }
        let a2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        total += a2;
        fourth += a2 * a2;
    }
    let mut best = (0.0, 0usize, 0usize);
    let n_eff = total * total / fourth.max(f64::MIN_POSITIVE);
    for (k, row) in acc.iter().enumerate() {
        for (n, &(a, b)) in row.iter().enumerate() {
            let share = (a * a + b * b) * if n == 0 { 1.0 } else { 2.0 }
                / (n_eff * total.max(f64::MIN_POSITIVE));
            if share > best.0 {
                best = (share, k, n);
            }
        }
    }
    let kind = match (best.1, best.2) {
        _ if best.0 < 0.25 => "local".to_string(),
        (2, 0) => "axial compression".to_string(),
        (1, 0) => "torsion".to_string(),
        (0, 0) => "breathing".to_string(),
        (_, 1) => "bending".to_string(),
        (_, n) => format!("shell n={n}"),
    };
    ModeKind {
        kind,
        share: best.0,
        peak_position_m: peak.1,
    }
}

/// A sensor's recovery rows in the reduced body: `u_sensor = rows · p` (3 × r, row-major).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensorRecovery {
    /// Sensor name.
    pub name: String,
    /// Position [m].
    pub position_m: [f64; 3],
    /// Rows `[x; y; z]`, each of length `r`.
    pub rows: Vec<f64>,
}

/// Result of [`reduce`]: the Craig–Bampton body and what to check it by.
#[derive(Debug, Clone, serde::Serialize)]
pub struct HousingReduction {
    /// The reduced body (masters, DOF names, `M_r`, `K_r`, basis).
    pub body: ReducedBody,
    /// Sensor recovery rows.
    pub sensors: Vec<SensorRecovery>,
    /// Natural frequencies of the reduced body alone [Hz] (dense solve of `K_r`, `M_r`).
    pub reduced_hz: Vec<f64>,
}

/// Couplings of the file's interfaces (master at the area centroid unless given).
pub fn couplings(h: &Housing, file: &HousingFile) -> Result<Vec<Coupling>> {
    file.interface
        .iter()
        .map(|i| {
            let nodes = h.model.weighted_nodes(&h.mesh, &i.group)?;
            let master = match i.master_mm {
                Some(p) => [p[0] * 1e-3, p[1] * 1e-3, p[2] * 1e-3],
                None => {
                    let w: f64 = nodes.iter().map(|n| n.weight).sum();
                    let mut c = [0.0; 3];
                    for n in &nodes {
                        for k in 0..3 {
                            c[k] += n.weight * h.model.positions[n.node][k] / w;
                        }
                    }
                    c
                }
            };
            Ok(Coupling {
                name: i.name.clone(),
                master,
                nodes,
            })
        })
        .collect::<Result<_>>()
        .map_err(|e| crate::scenario::in_file(e, &file.label))
}

/// Craig–Bampton reduction of the housing to its interfaces.
pub fn reduce(file: &HousingFile) -> Result<HousingReduction> {
    let h = load(file)?;
    reduce_of(&h, file)
}

/// [`reduce`] of an already loaded housing.
pub fn reduce_of(h: &Housing, file: &HousingFile) -> Result<HousingReduction> {
    if file.interface.is_empty() {
        return Err(crate::scenario::in_file(
            Error::fem("interface: a reduction needs >= 1 [[interface]]"),
            &file.label,
        ));
    }
    let cps = couplings(h, file)?;
    let body = craig_bampton(&h.model, &cps, &file.craig_bampton())?;
    let mut sensors = Vec::new();
    for s in &file.sensor {
        let node = *h
            .mesh
            .group_nodes(&s.group)?
            .first()
            .ok_or_else(|| Error::fem(format!("sensor \"{}\" has no node", s.name)))?;
        let d = h.model.dof_of[node]
            .ok_or_else(|| Error::fem(format!("sensor \"{}\" sits on a clamped node", s.name)))?;
        sensors.push(SensorRecovery {
            name: s.name.clone(),
            position_m: h.model.positions[node],
            rows: body.recovery(d),
        });
    }
    let reduced = crate::modal::generalized_eigen_with(
        &body.mass,
        &body.stiffness,
        body.size,
        &crate::modal::EigenOptions {
            symmetry_rel_tol: 1e-8,
            ..Default::default()
        },
    )
    .map_err(|e| Error::fem(format!("reduced body eigen-solve: {e}")))?;
    Ok(HousingReduction {
        body,
        sensors,
        reduced_hz: reduced.frequencies_hz,
    })
}

/// Seed 001 Tables 1–2 for the housing against test modes (elastic FE modes only).
pub fn compare_with_test(modes: &HousingModes, test: &MeasuredModes) -> Result<ModeComparison> {
    let (hz, shapes) = modes.at_coordinates(test)?;
    measured::compare(test, &hz, &shapes)
}

/// Reads measured modes: a `.csv` (see [`measured`]), or a `.uff`/`.unv` with dataset 55
/// shapes or, failing that, dataset 58 FRFs (peak-picking `count` modes). UFF node numbers
/// map to the sensors' `uff_node`.
pub fn read_measured(path: &Path, file: &HousingFile, count: usize) -> Result<MeasuredModes> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
        file: label.clone(),
        message: format!("cannot read: {e}"),
    })?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
    {
        return MeasuredModes::from_csv(&text, &label);
    }
    let u = uff::read(&text, &label)?;
    let name_of = |n: i64| {
        file.sensor
            .iter()
            .find(|s| s.uff_node == Some(n))
            .map_or_else(|| format!("node {n}"), |s| s.name.clone())
    };
    if !u.modes.is_empty() {
        MeasuredModes::from_uff55(&u, &name_of)
    } else {
        MeasuredModes::from_uff58(&u, count, &name_of)
    }
}

/// Writes `K` and `M` of the model as Matrix Market files `<stem>_K.mtx`, `<stem>_M.mtx`
/// (for `scipy.io.mmread`; `tools/fem/eigsh_compare.py` solves them with ARPACK).
pub fn export_matrices(model: &FeModel, stem: &Path) -> Result<()> {
    let base = stem.to_string_lossy();
    vtu::write_atomic(
        Path::new(&format!("{base}_K.mtx")),
        sparse::matrix_market(
            &model.pattern,
            &model.stiffness,
            "geardyn housing stiffness K [N/m]",
        )
        .as_bytes(),
    )?;
    vtu::write_atomic(
        Path::new(&format!("{base}_M.mtx")),
        sparse::matrix_market(
            &model.pattern,
            &model.mass,
            "geardyn housing consistent mass M [kg]",
        )
        .as_bytes(),
    )
}

/// Numeric code of a mode kind in `modes.csv`: 0 rigid body, 1 bending, 2 torsion,
/// 3 axial compression, 4 breathing, 5 shell (any n ≥ 2), 6 local.
pub fn kind_code(kind: &str) -> f64 {
    match kind {
        "rigid body" => 0.0,
        "bending" => 1.0,
        "torsion" => 2.0,
        "axial compression" => 3.0,
        "breathing" => 4.0,
        k if k.starts_with("shell") => 5.0,
        _ => 6.0,
    }
}

impl crate::table::Tables for HousingModes {
    /// `modes`: `order, hz, kind_code, residual`, then each sensor's shape as
    /// `<point>:<x|y|z>` with `<point>` the sensor's `uff_node` when it has one (so
    /// that `modes-compare` pairs the columns with a UFF test file's node numbers),
    /// else its name.
    fn tables(&self) -> Vec<(String, crate::table::Table)> {
        let m = self.frequencies_hz.len();
        let mut cols: Vec<(String, Vec<f64>)> = vec![
            ("order".into(), (1..=m).map(|j| j as f64).collect()),
            ("hz".into(), self.frequencies_hz.clone()),
            (
                "kind_code".into(),
                self.kinds.iter().map(|k| kind_code(&k.kind)).collect(),
            ),
            ("residual".into(), self.residuals.clone()),
        ];
        for s in &self.sensors {
            let point = self
                .sensor_uff_nodes
                .iter()
                .find(|(n, _)| *n == s.name)
                .and_then(|(_, u)| *u)
                .map_or_else(|| s.name.clone(), |u| u.to_string());
            for (d, axis) in ["x", "y", "z"].iter().enumerate() {
                cols.push((
                    format!("{point}:{axis}"),
                    s.shapes.iter().map(|v| v[d]).collect(),
                ));
            }
        }
        vec![("modes".into(), crate::table::columns(cols))]
    }
}

impl crate::table::Tables for HousingReduction {
    /// `reduced`: the reduced body's own frequencies; `interface_modes`: the
    /// fixed-interface frequencies kept.
    fn tables(&self) -> Vec<(String, crate::table::Table)> {
        let col = |v: &[f64]| {
            crate::table::columns(vec![
                ("order", (1..=v.len()).map(|j| j as f64).collect()),
                ("hz", v.to_vec()),
            ])
        };
        vec![
            ("reduced".into(), col(&self.reduced_hz)),
            ("interface_modes".into(), col(&self.body.interface_mode_hz)),
        ]
    }
}

/// Writes `M_r` and `K_r` of a reduced body as dense Matrix Market files
/// `<stem>_Mr.mtx`, `<stem>_Kr.mtx` (`array real general`, column-major, for
/// `scipy.io.mmread`), with the coordinate names in the header comment.
pub fn export_reduced(body: &ReducedBody, stem: &Path) -> Result<()> {
    use std::fmt::Write as _;
    let base = stem.to_string_lossy();
    for (suffix, matrix, what) in [
        ("Mr", &body.mass, "reduced mass M_r [kg, kg·m, kg·m²]"),
        (
            "Kr",
            &body.stiffness,
            "reduced stiffness K_r [N/m, N, N·m/rad]",
        ),
    ] {
        let r = body.size;
        let mut s = String::with_capacity(24 * r * r + 256);
        let _ = writeln!(s, "%%MatrixMarket matrix array real general");
        let _ = writeln!(s, "% geardyn Craig–Bampton housing: {what}");
        let _ = writeln!(s, "% coordinates: {}", body.dof_names.join(" "));
        let _ = writeln!(s, "{r} {r}");
        for v in matrix {
            let _ = writeln!(s, "{v:e}");
        }
        vtu::write_atomic(Path::new(&format!("{base}_{suffix}.mtx")), s.as_bytes())?;
    }
    Ok(())
}
