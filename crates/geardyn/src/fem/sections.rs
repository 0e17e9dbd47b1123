//! Global mode types of a housing by rigid cross-sections (issue 17, seed 001 §4.4.2:
//! "axial bending", "axial torsion", "axial compression").
//!
//! The housing is cut into `S` slabs of equal length along its axis (x). Every slab `s`
//! gets the six rigid motions of its own cross-section about the point `c_s = (x_s, 0, 0)`
//! on the axis (`x_s` the slab's mid-plane):
//!
//! ```text
//! R_s,k(a) = 1[a ∈ s] e_k                 k = 0, 1, 2  (ux, uy, uz)
//! R_s,k(a) = 1[a ∈ s] e_(k−3) × (x_a − c_s)   k = 3, 4, 5  (rx, ry, rz)
//! ```
//!
//! A mode `φ` is projected on the span of all `6S` fields in the mass inner product
//! (`⟨u, v⟩_M = uᵀ M v`, the kinetic-energy norm):
//!
//! ```text
//! G q = b,   G = Rᵀ M R  (6S × 6S),   b = Rᵀ M φ,   φ_sec = R q
//! section share  = ‖φ_sec‖²_M / ‖φ‖²_M = bᵀ q / φᵀ M φ        (1: every section moves rigidly)
//! compression    = ‖R q|_(ux)‖²_M / ‖φ‖²_M      (each slab's axial translation)
//! torsion        = ‖R q|_(rx)‖²_M / ‖φ‖²_M      (each slab's rotation about the axis)
//! bending        = ‖R q|_(uy, uz, ry, rz)‖²_M / ‖φ‖²_M   (transverse translation + section tilt)
//! ```
//!
//! (`q|_(ux)` keeps the `ux` entries of `q` and zeroes the rest.) A beam-like mode of the
//! whole housing has a large section share: axial compression has `ux_s` linear-like in
//! `x_s`, torsion `rx_s` growing along the axis, bending `uy_s`/`uz_s` linear or quadratic
//! with tilts. Plate modes of the walls, ovalling (shell `n ≥ 2`) and other local modes
//! deform the cross-sections and have a small section share. The three type shares need not
//! add to the section share (the fields of one slab are not M-orthogonal when the slab's
//! mass centre is off the axis, e.g. the feet); each is reported.
//!
//! Kind: `global <type>` when the section share is ≥ 0.5 and the largest type share is at
//! least twice the second, `global mixed` when the section share is ≥ 0.5 otherwise, and
//! `sectional` (the sections deform: local, plate or shell) below 0.5.
use super::model::FeModel;
use crate::linalg::{cholesky_in_place, solve_lower_in_place, solve_lower_transpose_in_place};
use crate::{Error, Result};

/// The section decomposition of one mode (see the module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SectionShares {
    /// `global bending`, `global torsion`, `global axial compression`, `global mixed`,
    /// `sectional`, or `rigid body`.
    pub kind: String,
    /// `‖φ_sec‖²_M / ‖φ‖²_M` [-].
    pub section: f64,
    /// Axial-translation share [-].
    pub compression: f64,
    /// Rotation-about-the-axis share [-].
    pub torsion: f64,
    /// Transverse translation and tilt share [-].
    pub bending: f64,
    /// Slab mid-planes `x_s` [m] (the reference points of the rotations).
    pub slab_x_m: Vec<f64>,
    /// Slab mass centres along the axis `x̄_s = ξᵀ M R_s,ux / 1_xᵀ M R_s,ux` [m]
    /// (`ξ` the x coordinate field, `1_x` unit x translation), the abscissa of the profiles.
    pub slab_centroid_x_m: Vec<f64>,
    /// Each slab's axial translation `ux_s` [1/√kg · m/m: the mode's units].
    pub ux: Vec<f64>,
    /// Each slab's rotation about the axis `rx_s` [1/√kg per m].
    pub rx: Vec<f64>,
    /// Each slab's transverse translation `(uy_s, uz_s)`.
    pub uyz: Vec<[f64; 2]>,
}

/// The slab fields and the factor of their Gram matrix `G = Rᵀ M R`, made once per model.
#[derive(Debug, Clone)]
pub struct SectionBasis {
    slabs: usize,
    slab_of: Vec<Option<usize>>,
    centres: Vec<f64>,
    centroids: Vec<f64>,
    /// Lower Cholesky factor of `G` (`6S × 6S`, column-major).
    factor: Vec<f64>,
    /// `G` itself, to evaluate the type shares.
    gram: Vec<f64>,
}

fn field(
    model: &FeModel,
    slab_of: &[Option<usize>],
    centres: &[f64],
    s: usize,
    k: usize,
) -> Vec<f64> {
    let mut r = vec![0.0; model.n_dof];
    for (v, d) in model.dof_of.iter().enumerate() {
        let (Some(d), Some(sv)) = (*d, slab_of[v]) else {
            continue;
        };
        if sv != s {
            continue;
        }
        let p = model.positions[v];
        let x = [p[0] - centres[s], p[1], p[2]];
        match k {
            0..=2 => r[d + k] = 1.0,
            // e_x × x = (0, −z, y), e_y × x = (z, 0, −x), e_z × x = (−y, x, 0)
            3 => {
                r[d + 1] = -x[2];
                r[d + 2] = x[1];
            }
            4 => {
                r[d] = x[2];
                r[d + 2] = -x[0];
            }
            _ => {
                r[d] = -x[1];
                r[d + 1] = x[0];
            }
        }
    }
    r
}

impl SectionBasis {
    /// Cuts the model into `slabs` slabs of equal length between its smallest and largest
    /// node x and factorises `G`. Errors if `slabs` is 0 or a slab's six fields are
    /// linearly dependent (a slab without three non-collinear nodes).
    pub fn new(model: &FeModel, slabs: usize) -> Result<SectionBasis> {
        if slabs == 0 {
            return Err(Error::fem("section decomposition: slabs must be ≥ 1"));
        }
        let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
        for (v, d) in model.dof_of.iter().enumerate() {
            if d.is_some() {
                x0 = x0.min(model.positions[v][0]);
                x1 = x1.max(model.positions[v][0]);
            }
        }
        let h = (x1 - x0) / slabs as f64;
        let slab_of: Vec<Option<usize>> = model
            .dof_of
            .iter()
            .enumerate()
            .map(|(v, d)| {
                d.map(|_| {
                    (((model.positions[v][0] - x0) / h).floor().max(0.0) as usize).min(slabs - 1)
                })
            })
            .collect();
        let centres: Vec<f64> = (0..slabs).map(|s| x0 + (s as f64 + 0.5) * h).collect();
        let m = 6 * slabs;
        let mut gram = vec![0.0; m * m];
        let mut y = vec![0.0; model.n_dof];
        let fields: Vec<Vec<f64>> = (0..m)
            .map(|c| field(model, &slab_of, &centres, c / 6, c % 6))
            .collect();
        let mut centroids = vec![0.0; slabs];
        for (c, f) in fields.iter().enumerate() {
            model.mass_times(f, &mut y);
            if c % 6 == 0 {
                let (mut first, mut mass) = (0.0, 0.0);
                for (v, d) in model.dof_of.iter().enumerate() {
                    if let Some(d) = *d {
                        first += model.positions[v][0] * y[d];
                        mass += y[d];
                    }
                }
                centroids[c / 6] = first / mass;
            }
            for (r, g) in fields.iter().enumerate() {
                gram[c * m + r] = g.iter().zip(&y).map(|(a, b)| a * b).sum();
            }
        }
        let mut factor = gram.clone();
        cholesky_in_place(&mut factor, m).map_err(|p| {
            Error::fem(format!(
                "section decomposition: slab {} has dependent rigid fields (pivot {:e}); use fewer slabs",
                p.pivot / 6,
                p.value
            ))
        })?;
        Ok(SectionBasis {
            slabs,
            slab_of,
            centres,
            centroids,
            factor,
            gram,
        })
    }

    /// The decomposition of `shape` (a vector on the model's DOFs).
    pub fn shares(&self, model: &FeModel, shape: &[f64], rigid: bool) -> SectionShares {
        let m = 6 * self.slabs;
        let mut mphi = vec![0.0; model.n_dof];
        model.mass_times(shape, &mut mphi);
        let norm: f64 = shape.iter().zip(&mphi).map(|(a, b)| a * b).sum();
        // b = Rᵀ M φ, slab by slab.
        let mut b = vec![0.0; m];
        for (v, d) in model.dof_of.iter().enumerate() {
            let (Some(d), Some(s)) = (*d, self.slab_of[v]) else {
                continue;
            };
            let p = model.positions[v];
            let x = [p[0] - self.centres[s], p[1], p[2]];
            let f = [mphi[d], mphi[d + 1], mphi[d + 2]];
            let q = &mut b[6 * s..6 * s + 6];
            q[0] += f[0];
            q[1] += f[1];
            q[2] += f[2];
            // (e_k × x)·f = e_k · (x × f)
            q[3] += x[1] * f[2] - x[2] * f[1];
            q[4] += x[2] * f[0] - x[0] * f[2];
            q[5] += x[0] * f[1] - x[1] * f[0];
        }
        let mut q = b.clone();
        solve_lower_in_place(&self.factor, m, &mut q);
        solve_lower_transpose_in_place(&self.factor, m, &mut q);
        let section = b.iter().zip(&q).map(|(a, c)| a * c).sum::<f64>() / norm;
        let part = |keep: &dyn Fn(usize) -> bool| -> f64 {
            let mut e = 0.0;
            for c in (0..m).filter(|&c| keep(c % 6)) {
                for r in (0..m).filter(|&r| keep(r % 6)) {
                    e += q[r] * self.gram[c * m + r] * q[c];
                }
            }
            e / norm
        };
        let compression = part(&|k| k == 0);
        let torsion = part(&|k| k == 3);
        let bending = part(&|k| matches!(k, 1 | 2 | 4 | 5));
        let kind = if rigid {
            "rigid body".to_string()
        } else if section < 0.5 {
            "sectional".to_string()
        } else {
            let mut t = [
                (compression, "global axial compression"),
                (torsion, "global torsion"),
                (bending, "global bending"),
            ];
            t.sort_by(|a, b| b.0.total_cmp(&a.0));
            if t[0].0 >= 2.0 * t[1].0 {
                t[0].1.to_string()
            } else {
                "global mixed".to_string()
            }
        };
        SectionShares {
            kind,
            section,
            compression,
            torsion,
            bending,
            slab_x_m: self.centres.clone(),
            slab_centroid_x_m: self.centroids.clone(),
            ux: (0..self.slabs).map(|s| q[6 * s]).collect(),
            rx: (0..self.slabs).map(|s| q[6 * s + 3]).collect(),
            uyz: (0..self.slabs)
                .map(|s| [q[6 * s + 1], q[6 * s + 2]])
                .collect(),
        }
    }
}
