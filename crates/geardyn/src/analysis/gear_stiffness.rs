//! Mesh stiffness of any external spur or helical pair (`geardyn mesh-stiffness
//! --teeth Z1,Z2 ...`): the potential-energy method beside ISO 6336-1 Method B.
//!
//! ```text
//! spur (β = 0):  k_pair(x)  single-pair stiffness over the path of contact     (mesh_energy)
//!                K(θ) = Σ_k k_pair(x_start + r_b1 θ + k p_b)                     meshing stiffness
//! helical (β > 0): the face is cut into N slices of width b/N, each a spur pair in the
//!                transverse plane (m_t = m_n/cos β, tan α_t = tan α_n/cos β), slice j
//!                shifted along the line of action by y_j tan β_b (y_j = (j + ½) b/N):
//!                K(θ) = Σ_j K_{b/N}(θ − y_j tan β_b / r_b1)     (slices uncoupled)
//! PE c′   = max over the single-contact zone of k_pair / b  (spur)
//! PE c_γα = mean of K(θ) over a mesh cycle / b
//! ratios  = PE / ISO 6336-1 Method B (stiffness::iso6336)
//! ```
//! Units SI: stiffness N/m, per-width stiffness N/m², angles rad, lengths m.
use crate::stiffness::iso6336::{IsoPair, IsoStiffness};
use crate::stiffness::mesh_energy::{
    FaceWidthProfile, GearKind, GearPair, GearPairParams, GearParams,
};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// An external gear pair for [`gear_pair_stiffness`] (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GearPairInput {
    /// Pinion and gear teeth `z₁, z₂`, each `≥ 5`.
    pub teeth: [u32; 2],
    /// Normal module `m_n` [m].
    pub module: f64,
    /// Normal pressure angle `α_n` [rad].
    pub pressure_angle: f64,
    /// Helix angle `β` [rad] (0: spur).
    pub helix_angle: f64,
    /// Face width `b` [m].
    pub face_width: f64,
    /// Addendum and dedendum coefficients `h_a*`, `h_f*` [-] (1, 1.25).
    pub addendum_coefficient: f64,
    /// Dedendum coefficient `h_f*` [-].
    pub dedendum_coefficient: f64,
    /// Young's modulus `E` [Pa] (both gears).
    pub youngs_modulus: f64,
    /// Poisson's ratio `ν` [-].
    pub poisson_ratio: f64,
    /// Bore radius over root radius `r_int/r_f` of both gears for the Sainsot
    /// fillet foundation; `None`: no foundation (tooth clamped on its root circle).
    pub bore_over_root: Option<f64>,
    /// Slices of a helical face (ignored for spur), `≥ 1`.
    pub slices: usize,
    /// Samples over one mesh cycle, `≥ 8`.
    pub samples: usize,
}

impl GearPairInput {
    /// A standard steel spur pair (E = 206 GPa, ν = 0.3, h_a* = 1, h_f* = 1.25,
    /// foundation with a bore 0.4 r_f, 360 samples).
    pub fn spur(teeth: [u32; 2], module: f64, face_width: f64) -> Self {
        GearPairInput {
            teeth,
            module,
            pressure_angle: 20f64.to_radians(),
            helix_angle: 0.0,
            face_width,
            addendum_coefficient: 1.0,
            dedendum_coefficient: 1.25,
            youngs_modulus: crate::stiffness::iso6336::STEEL_MODULUS,
            poisson_ratio: 0.3,
            bore_over_root: Some(0.4),
            slices: 20,
            samples: 360,
        }
    }
}

/// Potential-energy and ISO 6336-1 stiffness of one pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GearPairStiffness {
    /// The input.
    pub input: GearPairInput,
    /// Transverse contact ratio of the PE geometry `ε_α` [-].
    pub contact_ratio: f64,
    /// Largest single-pair stiffness over the single-contact zone [N/m] (spur; the
    /// largest slice sum for a helical pair is not a single-pair value: `None`).
    pub single_pair_max: Option<f64>,
    /// Meshing stiffness over a cycle: mean, max, min [N/m].
    pub mesh_mean: f64,
    /// Largest meshing stiffness [N/m].
    pub mesh_max: f64,
    /// Smallest meshing stiffness [N/m].
    pub mesh_min: f64,
    /// PE single stiffness per width `c′ = single_pair_max / b` [N/m²] (spur).
    pub pe_c_prime: Option<f64>,
    /// PE mesh stiffness per width `c_γα = mesh_mean / b` [N/m²].
    pub pe_c_gamma_alpha: f64,
    /// ISO 6336-1 Method B for the same pair.
    pub iso: IsoStiffness,
    /// `pe_c_prime / iso.c_prime` [-] (spur).
    pub c_prime_ratio: Option<f64>,
    /// `pe_c_gamma_alpha / iso.c_gamma_alpha` [-].
    pub c_gamma_alpha_ratio: f64,
    /// `pinion_angle_rad`, `mesh_stiffness` [N/m], and for a spur pair
    /// `single_pair_stiffness` [N/m] (of the pair that enters at θ = 0;
    /// 0 once it has left) over one mesh cycle.
    #[serde(skip)]
    pub cycle: Table,
}

impl Tables for GearPairStiffness {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![("mesh_stiffness".into(), self.cycle.clone())]
    }
}

fn bad(field: &str, value: f64, unit: &str, range: &str) -> Error {
    Error::out_of_range(field, value, unit, range)
}

fn stiffness_error(e: crate::stiffness::StiffnessError) -> Error {
    Error::from(e).context("gear pair stiffness")
}

/// The pair's PE stiffness over a mesh cycle beside ISO 6336-1 Method B
/// (module doc for the equations).
pub fn gear_pair_stiffness(input: &GearPairInput) -> Result<GearPairStiffness> {
    let i = input;
    if !(i.helix_angle >= 0.0 && i.helix_angle <= 45f64.to_radians()) {
        return Err(bad(
            "helix_angle",
            i.helix_angle.to_degrees(),
            "deg",
            "in [0, 45]",
        ));
    }
    if !(1..=200).contains(&i.slices) {
        return Err(bad("slices", i.slices as f64, "", "in [1, 200]"));
    }
    if !(8..=100_000).contains(&i.samples) {
        return Err(bad("samples", i.samples as f64, "", "in [8, 100000]"));
    }
    if let Some(f) = i.bore_over_root {
        if !(f > 0.0 && f < 1.0) {
            return Err(bad("bore_over_root", f, "", "in (0, 1)"));
        }
    }
    let iso = IsoPair {
        module: i.module,
        pressure_angle: i.pressure_angle,
        helix_angle: i.helix_angle,
        teeth: i.teeth,
        profile_shift: [0.0; 2],
        addendum_coefficient: [i.addendum_coefficient; 2],
        dedendum_coefficient: [i.dedendum_coefficient; 2],
        face_width: i.face_width,
        center_distance: None,
        youngs_modulus: [i.youngs_modulus; 2],
    }
    .stiffness()
    .map_err(stiffness_error)?;
    let beta = i.helix_angle;
    let mt = i.module / beta.cos();
    let at = (i.pressure_angle.tan() / beta.cos()).atan();
    let helical = beta > 0.0;
    let n_slices = if helical { i.slices } else { 1 };
    let gear = |z: u32| GearParams {
        teeth: z,
        kind: GearKind::External,
        addendum_coefficient: i.addendum_coefficient * i.module / mt,
        dedendum_coefficient: i.dedendum_coefficient * i.module / mt,
        youngs_modulus: i.youngs_modulus,
        poisson: i.poisson_ratio,
        bore_radius: i
            .bore_over_root
            .map(|f| f * (0.5 * mt * z as f64 - i.dedendum_coefficient * i.module)),
    };
    let slice = GearPair::new(GearPairParams {
        module: mt,
        pressure_angle: at,
        face_width: i.face_width / n_slices as f64,
        face_width_profile: FaceWidthProfile::Constant,
        pinion: gear(i.teeth[0]),
        gear: gear(i.teeth[1]),
    })
    .map_err(stiffness_error)?;
    let period = std::f64::consts::TAU / i.teeth[0] as f64;
    let rb1 = slice.pinion_geometry().base_radius;
    let beta_b = (beta.sin() * i.pressure_angle.cos()).asin();
    let n = i.samples;
    let mut angle = Vec::with_capacity(n);
    let mut mesh = Vec::with_capacity(n);
    for j in 0..n {
        let th = period * j as f64 / n as f64;
        let mut k = 0.0;
        for s in 0..n_slices {
            let y = (s as f64 + 0.5) * i.face_width / n_slices as f64;
            let shift = if helical { y * beta_b.tan() / rb1 } else { 0.0 };
            k += slice
                .mesh_stiffness_at((th - shift).rem_euclid(period))
                .map_err(stiffness_error)?;
        }
        angle.push(th);
        mesh.push(k);
    }
    let mean = mesh.iter().sum::<f64>() / n as f64;
    let max = mesh.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = mesh.iter().copied().fold(f64::INFINITY, f64::min);
    let b = i.face_width;
    let (single_pair_max, single) = if helical {
        (None, None)
    } else {
        let (xs, xe) = slice.path_of_contact();
        let pb = slice.base_pitch();
        // The single-contact zone [x_end − p_b, x_start + p_b] (ε_α < 2).
        let (lo, hi) = (xe - pb, xs + pb);
        let mut kmax = 0.0f64;
        for j in 0..=200 {
            let x = lo + (hi - lo) * j as f64 / 200.0;
            kmax = kmax.max(slice.pair_stiffness(x).map_err(stiffness_error)?.total);
        }
        let mut col = Vec::with_capacity(n);
        for th in &angle {
            let x = xs + rb1 * th;
            // The pair entering at θ = 0 over its first mesh period.
            col.push(if x <= xe {
                slice.pair_stiffness(x).map_err(stiffness_error)?.total
            } else {
                0.0
            });
        }
        (Some(kmax), Some(col))
    };
    let pe_c_prime = single_pair_max.map(|k| k / b);
    let pe_c_gamma_alpha = mean / b;
    let mut cols = vec![("pinion_angle_rad", angle), ("mesh_stiffness", mesh)];
    if let Some(c) = single {
        cols.push(("single_pair_stiffness", c));
    }
    Ok(GearPairStiffness {
        input: input.clone(),
        contact_ratio: slice.contact_ratio(),
        single_pair_max,
        mesh_mean: mean,
        mesh_max: max,
        mesh_min: min,
        pe_c_prime,
        pe_c_gamma_alpha,
        c_prime_ratio: pe_c_prime.map(|c| c / iso.c_prime),
        c_gamma_alpha_ratio: pe_c_gamma_alpha / iso.c_gamma_alpha,
        iso,
        cycle: columns(cols),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 19/48 pair of docs/models/stiffness.md (m = 3.2 mm, b = 16 mm,
    /// E = 206.8 GPa there; ISO c′ = 12.83, c_γα = 19.05 N/(mm·µm)): PE with the
    /// foundation (bore 0.4 r_f) within the ±20 % band of Method B; without it
    /// 1.9–2.5 × (the tooth clamped on its root circle, the same doc).
    #[test]
    fn spur_pair_against_iso_in_the_documented_band() {
        let mut p = GearPairInput::spur([19, 48], 3.2e-3, 0.016);
        p.samples = 120;
        let r = gear_pair_stiffness(&p).unwrap();
        assert!(
            (r.iso.c_prime * 1e-9 - 12.83).abs() < 0.01,
            "{}",
            r.iso.c_prime
        );
        let cr = r.c_prime_ratio.unwrap();
        assert!((cr - 1.0).abs() < 0.2, "c′ PE/ISO = {cr}");
        assert!((r.c_gamma_alpha_ratio - 1.0).abs() < 0.2);
        // The meshing stiffness alternates between one and two pairs.
        assert!(r.mesh_max > 1.5 * r.mesh_min);
        assert!((r.contact_ratio - r.iso.contact_ratio).abs() < 1e-9);
        p.bore_over_root = None;
        let bare = gear_pair_stiffness(&p).unwrap();
        let c = bare.c_prime_ratio.unwrap();
        assert!(c > 1.5 && c < 3.0, "no foundation: {c}");
    }

    /// Helical slices: the mean is the spur mean of the transverse section
    /// (every slice sees a full mesh cycle on average), and the ripple falls:
    /// with an overlap ratio ε_β = b sin β/(π m_n) = 1 it nearly vanishes.
    #[test]
    fn helical_slices_smooth_the_mesh() {
        let m = 3e-3;
        let b = 0.03;
        let beta = (std::f64::consts::PI * m / b).asin(); // ε_β = 1
        let mut p = GearPairInput::spur([25, 50], m, b);
        p.samples = 90;
        p.slices = 30;
        p.helix_angle = beta;
        let r = gear_pair_stiffness(&p).unwrap();
        assert!((r.iso.overlap_ratio - 1.0).abs() < 1e-12);
        let ripple = (r.mesh_max - r.mesh_min) / r.mesh_mean;
        assert!(ripple < 0.05, "ripple {ripple}");
        assert!(r.single_pair_max.is_none());
        let e = gear_pair_stiffness(&GearPairInput {
            slices: 0,
            ..p.clone()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("slices"), "{e}");
    }
}
