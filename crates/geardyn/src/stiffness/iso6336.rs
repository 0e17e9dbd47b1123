//! ISO 6336-1 Method B tooth stiffness of an external cylindrical (spur or
//! helical) gear pair: the single stiffness `c′` and the mesh stiffness `c_γα`.
//!
//! ```text
//! m_t = m_n / cos β,  tan α_t = tan α_n / cos β,  d = z m_t,  d_b = d cos α_t
//! sin β_b = sin β cos α_n,  z_n = z / (cos² β_b cos β)                    (virtual teeth)
//! q′ = C₁ + C₂/z_n1 + C₃/z_n2 + C₄ x₁ + C₅ x₁/z_n1 + C₆ x₂ + C₇ x₂/z_n2 + C₈ x₁² + C₉ x₂²   [mm·µm/N]
//!      C₁…C₉ = 0.04723, 0.15551, 0.25791, −0.00635, −0.11654, −0.00193, −0.24188, 0.00529, 0.00182
//! c′_th = 1/q′                                              theoretical single stiffness
//! C_B = ½ Σ_i [1 + 0.5 (1.2 − h_fP,i/m_n)] [1 − 0.02 (20° − α_Pn)]       basic-rack factor
//! c′ = c′_th C_M C_R C_B cos β · E/E_st,   C_M = 0.8, C_R = 1 (solid blank)
//!      E = 2 E₁E₂/(E₁+E₂),  E_st = 206 GPa (material other than steel)
//! c_γα = c′ (0.75 ε_α + 0.25),   c_γβ = 0.85 c_γα
//! ε_α = [√(d_a1² − d_b1²) + √(d_a2² − d_b2²) − 2 a_w sin α_wt] / (2π m_t cos α_t)
//!      d_a = d + 2 m_n (h_aP* + x),  cos α_wt = a cos α_t / a_w,  a = (d₁ + d₂)/2
//!      a_w given, or from inv α_wt = inv α_t + 2 tan α_n (x₁ + x₂)/(z₁ + z₂)
//! k_single = c′ b,   k_mesh = c_γα b                                      [N/m]
//! ```
//! Units: the per-width stiffnesses are SI, N/m² (1 N/(mm·µm) = 10⁹ N/m²);
//! lengths m; angles rad.
//!
//! Sources: the coefficients C₁…C₉, C_M = 0.8, C_R = 1, the C_B formula and
//! `c_γα = c′(0.75 ε_α + 0.25)`, `c_γβ = 0.85 c_γα` as implemented in the stored
//! public `gfsReboucas/Drivetrain` `Gear_Set.m` (citing ISO 6336-1:2006); the
//! ISO text itself is not stored. The material ratio `E/E_st` is ISO 6336-1's
//! rule for other materials as we know it, not checked against a stored text.
//! Not applied: Method B's reduction of `c′` at specific loads below
//! 100 N/mm and the webbed-blank `C_R` (the result reports the inputs so a
//! user can apply them). External pairs only.
use super::StiffnessError;

/// ISO 6336-1 Method B coefficients C₁…C₉ of `q′` [mm·µm/N].
pub const Q_COEFFICIENTS: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// Young's modulus of steel in ISO 6336-1, `E_st` = 206 GPa [Pa].
pub const STEEL_MODULUS: f64 = 2.06e11;

/// ISO 6336-1's theoretical-to-measured correction `C_M` [-].
pub const C_M: f64 = 0.8;

/// An external cylindrical gear pair for ISO 6336-1 Method B (SI units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsoPair {
    /// Normal module `m_n` [m], `> 0`.
    pub module: f64,
    /// Normal pressure angle of the basic rack `α_n = α_Pn` [rad], in (0, 45°).
    pub pressure_angle: f64,
    /// Helix angle `β` [rad], in [0, 45°] (0: spur).
    pub helix_angle: f64,
    /// Pinion and gear teeth `z₁, z₂`, each `≥ 5`.
    pub teeth: [u32; 2],
    /// Profile shift coefficients `x₁, x₂` [-].
    pub profile_shift: [f64; 2],
    /// Addendum coefficients `h_aP*/m_n` [-] (1.0 standard).
    pub addendum_coefficient: [f64; 2],
    /// Dedendum coefficients of the basic rack `h_fP/m_n` [-] (1.25 standard).
    pub dedendum_coefficient: [f64; 2],
    /// Face width `b` [m], `> 0`.
    pub face_width: f64,
    /// Working centre distance `a_w` [m]; `None`: the zero-backlash distance
    /// of the profile shifts.
    pub center_distance: Option<f64>,
    /// Young's moduli `E₁, E₂` [Pa].
    pub youngs_modulus: [f64; 2],
}

/// ISO 6336-1 Method B stiffness of an [`IsoPair`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IsoStiffness {
    /// Virtual numbers of teeth `z_n1, z_n2` [-].
    pub virtual_teeth: [f64; 2],
    /// Minimum flexibility of a tooth pair `q′` [m/(N/m)·m = m²/N] (SI of mm·µm/N).
    pub q_prime: f64,
    /// Theoretical single stiffness `c′_th = 1/q′` [N/m²].
    pub c_prime_theoretical: f64,
    /// Basic-rack factor `C_B` [-].
    pub c_b: f64,
    /// Correction factor `C_M` [-].
    pub c_m: f64,
    /// Gear-blank factor `C_R` [-] (1, solid).
    pub c_r: f64,
    /// Material factor `E/E_st` [-].
    pub material_factor: f64,
    /// Single stiffness `c′` [N/m²].
    pub c_prime: f64,
    /// Transverse contact ratio `ε_α` [-].
    pub contact_ratio: f64,
    /// Overlap ratio `ε_β = b sin β / (π m_n)` [-].
    pub overlap_ratio: f64,
    /// Mesh stiffness `c_γα = c′ (0.75 ε_α + 0.25)` [N/m²].
    pub c_gamma_alpha: f64,
    /// Mesh stiffness for the face load factors `c_γβ = 0.85 c_γα` [N/m²].
    pub c_gamma_beta: f64,
    /// Working centre distance `a_w` [m].
    pub center_distance: f64,
    /// Working transverse pressure angle `α_wt` [rad].
    pub working_pressure_angle: f64,
    /// Single-pair stiffness `c′ b` [N/m] along the line of action.
    pub single_stiffness: f64,
    /// Mean mesh stiffness `c_γα b` [N/m] along the line of action.
    pub mesh_stiffness: f64,
}

fn bad(field: &'static str, value: f64, unit: &'static str, range: &'static str) -> StiffnessError {
    StiffnessError::OutOfRange {
        field,
        value,
        unit,
        range,
    }
}

fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// Inverse involute by Newton's method (`inv α = tan α − α`, `d inv/dα = tan² α`).
fn inverse_involute(target: f64) -> f64 {
    let mut a = (3.0 * target).cbrt().min(1.5); // inv α ≈ α³/3
    for _ in 0..60 {
        let f = involute(a) - target;
        let t = a.tan();
        let step = f / (t * t).max(1e-300);
        a = (a - step).clamp(1e-9, 1.55);
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

impl IsoPair {
    /// A standard spur pair (h_aP* = 1, h_fP/m = 1.25, x = 0, steel, a_w from the geometry).
    pub fn spur(module: f64, pressure_angle: f64, teeth: [u32; 2], face_width: f64) -> Self {
        IsoPair {
            module,
            pressure_angle,
            helix_angle: 0.0,
            teeth,
            profile_shift: [0.0; 2],
            addendum_coefficient: [1.0; 2],
            dedendum_coefficient: [1.25; 2],
            face_width,
            center_distance: None,
            youngs_modulus: [STEEL_MODULUS; 2],
        }
    }

    fn validate(&self) -> Result<(), StiffnessError> {
        let deg = |x: f64| x.to_radians();
        if !(self.module > 0.0 && self.module < 1.0) {
            return Err(bad("module", self.module, "m", "(0, 1)"));
        }
        if !(self.pressure_angle > 0.0 && self.pressure_angle < deg(45.0)) {
            return Err(bad(
                "pressure_angle",
                self.pressure_angle,
                "rad",
                "(0, 45°)",
            ));
        }
        if !(self.helix_angle >= 0.0 && self.helix_angle <= deg(45.0)) {
            return Err(bad("helix_angle", self.helix_angle, "rad", "[0, 45°]"));
        }
        for i in 0..2 {
            if self.teeth[i] < 5 {
                return Err(bad("teeth", self.teeth[i] as f64, "-", ">= 5"));
            }
            if !(self.profile_shift[i].abs() <= 2.0) {
                return Err(bad("profile_shift", self.profile_shift[i], "-", "[-2, 2]"));
            }
            if !(self.addendum_coefficient[i] > 0.0 && self.addendum_coefficient[i] <= 2.0) {
                return Err(bad(
                    "addendum_coefficient",
                    self.addendum_coefficient[i],
                    "-",
                    "(0, 2]",
                ));
            }
            if !(self.dedendum_coefficient[i] > 0.0 && self.dedendum_coefficient[i] <= 2.0) {
                return Err(bad(
                    "dedendum_coefficient",
                    self.dedendum_coefficient[i],
                    "-",
                    "(0, 2]",
                ));
            }
            if !(self.youngs_modulus[i] > 0.0 && self.youngs_modulus[i] < 1e13) {
                return Err(bad(
                    "youngs_modulus",
                    self.youngs_modulus[i],
                    "Pa",
                    "(0, 1e13)",
                ));
            }
        }
        if !(self.face_width > 0.0 && self.face_width < 10.0) {
            return Err(bad("face_width", self.face_width, "m", "(0, 10)"));
        }
        if let Some(a) = self.center_distance {
            if !(a > 0.0 && a.is_finite()) {
                return Err(bad("center_distance", a, "m", "finite, > 0"));
            }
        }
        Ok(())
    }

    /// Method B stiffness of this pair (module doc for the equations).
    pub fn stiffness(&self) -> Result<IsoStiffness, StiffnessError> {
        self.validate()?;
        let (an, b) = (self.pressure_angle, self.helix_angle);
        let mn = self.module;
        let mt = mn / b.cos();
        let at = (an.tan() / b.cos()).atan();
        let z = [self.teeth[0] as f64, self.teeth[1] as f64];
        let x = self.profile_shift;
        let d = [z[0] * mt, z[1] * mt];
        let db = [d[0] * at.cos(), d[1] * at.cos()];
        let bb = (b.sin() * an.cos()).asin();
        let zn = [
            z[0] / (bb.cos().powi(2) * b.cos()),
            z[1] / (bb.cos().powi(2) * b.cos()),
        ];
        let a0 = 0.5 * (d[0] + d[1]);
        let (aw, awt) = match self.center_distance {
            Some(aw) => {
                let c = a0 * at.cos() / aw;
                if !(c.abs() < 1.0) {
                    return Err(StiffnessError::Geometry(format!(
                        "center_distance = {aw} m: must exceed a cos α_t = {} m",
                        a0 * at.cos()
                    )));
                }
                (aw, c.acos())
            }
            None => {
                let inv = involute(at) + 2.0 * an.tan() * (x[0] + x[1]) / (z[0] + z[1]);
                if !(inv > 0.0) {
                    return Err(bad(
                        "profile_shift",
                        x[0] + x[1],
                        "-",
                        "a sum giving a positive working pressure angle",
                    ));
                }
                let awt = inverse_involute(inv);
                (a0 * at.cos() / awt.cos(), awt)
            }
        };
        let da = [
            d[0] + 2.0 * mn * (self.addendum_coefficient[0] + x[0]),
            d[1] + 2.0 * mn * (self.addendum_coefficient[1] + x[1]),
        ];
        let side = |i: usize| (da[i] * da[i] - db[i] * db[i]).max(0.0).sqrt();
        let eps_a = (side(0) + side(1) - 2.0 * aw * awt.sin())
            / (2.0 * std::f64::consts::PI * mt * at.cos());
        if !(eps_a > 0.0 && eps_a.is_finite()) {
            return Err(bad(
                "center_distance",
                aw,
                "m",
                "a distance with the teeth in contact (ε_α > 0)",
            ));
        }
        let c = Q_COEFFICIENTS;
        // [mm·µm/N]
        let q = c[0]
            + c[1] / zn[0]
            + c[2] / zn[1]
            + c[3] * x[0]
            + c[4] * x[0] / zn[0]
            + c[5] * x[1]
            + c[6] * x[1] / zn[1]
            + c[7] * x[0] * x[0]
            + c[8] * x[1] * x[1];
        if !(q > 0.0) {
            return Err(bad("profile_shift", x[0], "-", "shifts giving q′ > 0"));
        }
        let alpha_pn_deg = an.to_degrees();
        let cb = |hf: f64| (1.0 + 0.5 * (1.2 - hf)) * (1.0 - 0.02 * (20.0 - alpha_pn_deg));
        let c_b = 0.5 * (cb(self.dedendum_coefficient[0]) + cb(self.dedendum_coefficient[1]));
        let (e1, e2) = (self.youngs_modulus[0], self.youngs_modulus[1]);
        let material_factor = 2.0 * e1 * e2 / (e1 + e2) / STEEL_MODULUS;
        // 1 N/(mm·µm) = 1e9 N/m².
        let c_th = 1e9 / q;
        let c_r = 1.0;
        let c_prime = c_th * C_M * c_r * c_b * b.cos() * material_factor;
        let c_ga = c_prime * (0.75 * eps_a + 0.25);
        Ok(IsoStiffness {
            virtual_teeth: zn,
            q_prime: q * 1e-9,
            c_prime_theoretical: c_th,
            c_b,
            c_m: C_M,
            c_r,
            material_factor,
            c_prime,
            contact_ratio: eps_a,
            overlap_ratio: self.face_width * b.sin() / (std::f64::consts::PI * mn),
            c_gamma_alpha: c_ga,
            c_gamma_beta: 0.85 * c_ga,
            center_distance: aw,
            working_pressure_angle: awt,
            single_stiffness: c_prime * self.face_width,
            mesh_stiffness: c_ga * self.face_width,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worked example: m_n = 8 mm, α_n = 20°, z = 17/103, b = 100 mm,
    /// x = 0.145/0, β = 15.8°, a_w = 500 mm, basic rack D (h_fP = 1.4 m_n),
    /// steel. Reference values: the "Reference" column of `example_01` in the
    /// stored `gfsReboucas/Drivetrain` `ISO_6336.m` (a KISSsoft calculation of
    /// the same pair): c′_th = 17.85584, c′ = 12.37047, c_γα = 17.46485,
    /// c_γβ = 14.84512 N/(mm·µm), z_n = 18.905 / 114.543.
    fn kisssoft_pair() -> IsoPair {
        IsoPair {
            module: 8e-3,
            pressure_angle: 20f64.to_radians(),
            helix_angle: 15.8f64.to_radians(),
            teeth: [17, 103],
            profile_shift: [0.145, 0.0],
            addendum_coefficient: [1.0; 2],
            dedendum_coefficient: [1.4; 2],
            face_width: 0.1,
            center_distance: Some(0.5),
            youngs_modulus: [STEEL_MODULUS; 2],
        }
    }

    #[test]
    fn worked_helical_example() {
        let s = kisssoft_pair().stiffness().unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(
            rel(s.virtual_teeth[0], 18.905) < 1e-4,
            "{:?}",
            s.virtual_teeth
        );
        assert!(rel(s.virtual_teeth[1], 114.543) < 1e-4);
        assert!(rel(s.c_prime_theoretical * 1e-9, 17.85584) < 1e-5, "{s:?}");
        assert!(rel(s.c_prime * 1e-9, 12.37047) < 1e-5, "{s:?}");
        // ε_α from our geometry (tip diameters with k = 0) is 1.54934; the
        // reference implies 1.54909: 2e-4 relative on c_γα.
        assert!(rel(s.c_gamma_alpha * 1e-9, 17.46485) < 5e-4, "{s:?}");
        assert!(rel(s.c_gamma_beta * 1e-9, 14.84512) < 5e-4, "{s:?}");
        assert!((s.c_b - 0.9).abs() < 1e-12);
    }

    /// The textbook value: c′ ≈ 14 N/(mm·µm) for standard solid steel spur
    /// gears (ISO 6336-1 Method B's usual approximation for x = 0, β = 0,
    /// basic rack 1/1.25/20°; also DIN 3990's c′ ≈ 14). Method B gives
    /// c′ = 0.8 · 0.975/q′ → 0.78/0.04723 = 16.5 as z → ∞ and 12.8 for 19/48;
    /// we check 25/50 … 50/100 lie within ±10 % of 14 (25/25 gives 12.2, outside).
    #[test]
    fn textbook_single_stiffness() {
        for teeth in [[25, 50], [30, 60], [40, 80], [50, 100]] {
            let s = IsoPair::spur(3e-3, 20f64.to_radians(), teeth, 0.02)
                .stiffness()
                .unwrap();
            let c = s.c_prime * 1e-9;
            assert!((c / 14.0 - 1.0).abs() < 0.1, "{teeth:?}: c′ = {c}");
            // Standard spur contact ratio, closed form for x = 0 (ε_α ≈ 1.6–1.8).
            assert!(s.contact_ratio > 1.5 && s.contact_ratio < 1.9);
            assert!((s.working_pressure_angle - 20f64.to_radians()).abs() < 1e-9);
        }
    }

    #[test]
    fn aluminium_scales_by_the_modulus_and_bad_input_is_named() {
        let mut p = IsoPair::spur(3e-3, 20f64.to_radians(), [25, 50], 0.02);
        let steel = p.stiffness().unwrap().c_prime;
        p.youngs_modulus = [0.7e11; 2];
        let al = p.stiffness().unwrap().c_prime;
        assert!((al / steel - 0.7e11 / STEEL_MODULUS).abs() < 1e-12);
        p.face_width = -1.0;
        let e = p.stiffness().unwrap_err().to_string();
        assert!(e.contains("face_width"), "{e}");
    }
}
