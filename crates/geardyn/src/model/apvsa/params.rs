//! Parameters of the APVSA (seed 000, Table 2 and the choices of `docs/models/apvsa.md`).
use crate::check::Checker;
use crate::Result;

/// Sign of the planet term in the ring–planet mesh deflection (issue 13, item 1).
///
/// ```text
/// Willis     δ_n = r_nn θ_nn + r_xx θ_xi − e_xn    sun and ring turn opposite ways about the
///                                                   grounded carrier: ω_nn/ω_m = −z_ty/z_nn
/// AsPrinted  δ_n = r_nn θ_nn − r_xx θ_xi − e_xn    the reconstruction of the printed Eq. 3 with
///                                                   the sun side's sign: sun and ring turn the
///                                                   same way (kinematically wrong)
/// ```
/// Planet angles `θ_xi` count positive in the sense a positive sun rotation
/// drives them (the sun mesh reads `δ_t = r_ty θ_m − r_xx θ_xi − e_xt` either
/// way); sun, ring and housing angles are absolute, in one common sense.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RingMeshSign {
    /// Kinematically consistent (the default).
    #[default]
    Willis,
    /// As first reconstructed from the printed Eq. 3 (kept to reproduce the earlier numbers).
    AsPrinted,
}

impl RingMeshSign {
    /// Coefficient `s` of `r_xx θ_xi` in `δ_n = r_nn θ_nn + s r_xx θ_xi − e_xn` [-].
    #[inline]
    pub fn planet_coefficient(self) -> f64 {
        match self {
            RingMeshSign::Willis => 1.0,
            RingMeshSign::AsPrinted => -1.0,
        }
    }
}

/// How Table 2's mesh stiffnesses (printed `K_tyxx = 1.613 × 10³ kg/m`,
/// `K_nnxx = 1.774 × 10³ N/m`) are read (issue 13, item 2). The printed number
/// `K` becomes the line-of-action stiffness `k` [N/m]:
/// ```text
/// NewtonPerMetre        k = K                       as printed (N/m)
/// NewtonPerMillimetre   k = 1000 K                  a kN/m ↔ kN/mm misprint (the default)
/// NewtonMetrePerDegree  k = K (180/π) / r_g²        Table A1's unit N·m/°, a torsional stiffness
///                                                   referred to the central gear's radius r_g
///                                                   (r_ty for K_tyxx, r_nn for K_nnxx)
/// ```
/// Why the default is N/mm: read as N/m the meshes are the actuator's spring
/// and their damping ratios (Table 2's C) are 0.85 and 1.23, overdamped gear
/// meshes; as N/mm they are 0.027 and 0.039 (gear meshes: 0.02–0.1), and the
/// designed 4 N/mm spring is the compliance (`docs/models/apvsa.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshStiffnessUnit {
    /// N/m, as printed in Table 2 (the default: the reading under which
    /// the model reproduces the seed's stiffness against H, Fig. 9).
    #[default]
    NewtonPerMetre,
    /// N/mm (mesh damping ratios 0.027/0.039 instead of 0.85/1.23).
    NewtonPerMillimetre,
    /// N·m/° of Table A1 at the central gear's radius.
    NewtonMetrePerDegree,
}

impl MeshStiffnessUnit {
    /// Every reading, in report order.
    pub const ALL: [MeshStiffnessUnit; 3] = [
        MeshStiffnessUnit::NewtonPerMetre,
        MeshStiffnessUnit::NewtonPerMillimetre,
        MeshStiffnessUnit::NewtonMetrePerDegree,
    ];

    /// Line-of-action stiffness `k` [N/m] of a printed value `printed` in this
    /// unit, for a mesh whose central gear has radius `gear_radius` [m].
    pub fn to_si(self, printed: f64, gear_radius: f64) -> f64 {
        match self {
            MeshStiffnessUnit::NewtonPerMetre => printed,
            MeshStiffnessUnit::NewtonPerMillimetre => 1e3 * printed,
            MeshStiffnessUnit::NewtonMetrePerDegree => {
                printed.to_degrees() / (gear_radius * gear_radius)
            }
        }
    }

    /// Short label for reports (`"N/m (as printed)"`, ...).
    pub fn label(self) -> &'static str {
        match self {
            MeshStiffnessUnit::NewtonPerMetre => "Table 2 as printed (N/m)",
            MeshStiffnessUnit::NewtonPerMillimetre => "Table 2 in N/mm",
            MeshStiffnessUnit::NewtonMetrePerDegree => "Table A1 N·m/° at the gear radius",
        }
    }
}

/// Table 2's printed mesh stiffness numbers `(K_tyxx, K_nnxx)` (the unit is
/// the reading, [`MeshStiffnessUnit`]).
pub const TABLE_2_MESH_STIFFNESS: (f64, f64) = (1.613e3, 1.774e3);

/// Physical parameters of the active–passive variable stiffness actuator, SI units.
///
/// Defaults ([`ApvsaParams::table2`]) are seed 000 Table 2; the values Table 2
/// lacks are chosen and documented field by field (marked *chosen*).
#[derive(Debug, Clone, PartialEq)]
pub struct ApvsaParams {
    /// Number of planets `n_p` (seed: 2) [-], `≥ 1`.
    pub planets: usize,
    /// Sun-gear (input-shaft) inertia `J_ty` [kg·m²] (Table 2: 8.858e-4).
    pub sun_inertia: f64,
    /// Internal-gear (ring) inertia `J_nn` [kg·m²] (Table 2: 1.669e-3).
    pub ring_inertia: f64,
    /// Inertia of each planet with its grooved cam `J_xx` [kg·m²] (Table 2: 9.724e-4).
    pub planet_inertia: f64,
    /// Sun base radius `r_ty` \[m\] (Table 2: 0.0255).
    pub sun_radius: f64,
    /// Planet base radius `r_xx` \[m\] (Table 2: 0.0388).
    pub planet_radius: f64,
    /// Ring base radius `r_nn` \[m\] (Table 2: 0.1095).
    pub ring_radius: f64,
    /// Sun teeth `z_ty` (Table 2: 17).
    pub sun_teeth: u32,
    /// Ring teeth `z_nn` (Table 2: 73).
    pub ring_teeth: u32,
    /// Planet teeth `z_xx` (Table 2: 28).
    pub planet_teeth: u32,
    /// Mean sun–planet mesh stiffness `K_tyxx` [N/m] (Table 2: 1.613 × 10³ printed
    /// "kg/m"; default reading N/mm, 1.613e6 N/m, see [`MeshStiffnessUnit`]).
    pub sun_mesh_stiffness: f64,
    /// Mean ring–planet mesh stiffness `K_nnxx` [N/m] (Table 2: 1.774 × 10³ printed
    /// "N/m"; default reading N/mm, 1.774e6 N/m).
    pub ring_mesh_stiffness: f64,
    /// Sign of the planet term of the ring–planet mesh (default [`RingMeshSign::Willis`]).
    pub ring_mesh_sign: RingMeshSign,
    /// Relative tooth-pass variation `κ` of both mesh stiffnesses,
    /// `k(ψ) = K (1 + κ cos ψ)` [-] (*chosen*: 0, Table 2 gives one value per mesh; set > 0 to switch the tooth-pass variation on).
    pub mesh_stiffness_variation: f64,
    /// Sun–planet mesh damping `C_tyxx` [N·s/m] (Table 2: 45, printed "kg·s/m").
    pub sun_mesh_damping: f64,
    /// Ring–planet mesh damping `C_nnxx` [N·s/m] (Table 2: 35).
    pub ring_mesh_damping: f64,
    /// Sun–planet transmission-error amplitude `e_xt` \[m\] (Table 2: 0.01 mm).
    pub sun_error_amplitude: f64,
    /// Ring–planet transmission-error amplitude `e_xn` \[m\] (Table 2: 0.01 mm).
    pub ring_error_amplitude: f64,
    /// Sun–planet backlash (half clearance of the dead zone) `b_xt` \[m\] (Table 2: 0.001 mm).
    pub sun_backlash: f64,
    /// Ring–planet backlash `b_xn` \[m\] (Table 2: 0.001 mm).
    pub ring_backlash: f64,
    /// Switching mesh damping `f_1, f_2` of Eqs. 5 and 11 on (`false`: linear damping).
    pub switching_damping: bool,
    /// Elastic backlash dead zone of Eqs. 4 and 10 on (`false`: linear elastic mesh
    /// force `K δ`; the damping switch keeps its gap `b`, so the two nonlinearities
    /// of Figures 15–17 can be studied apart).
    pub backlash_dead_zone: bool,
    /// Equivalent stiffness of each rack spring `k` [N/m] (Table 2: 4 N/mm).
    pub spring_stiffness: f64,
    /// Viscous damping of the spring pair `B_k` [N·s/m] (*chosen*: 5).
    pub spring_damping: f64,
    /// Distance from the input-shaft centre to the rack `l_s` \[m\] (Table 2: 0.045).
    pub rack_arm: f64,
    /// Pitch radius of the rack pinion `r_m` \[m\] (*chosen*: 0.010, a 20-tooth module-1 pinion).
    pub pinion_radius: f64,
    /// Half-length of the variable lever `ℓ` \[m\] (*chosen*: 0.100): slider `i` sits at
    /// `H/2` from the planet-cam axis and `ℓ − H/2` from the housing contact.
    pub lever_half_length: f64,
    /// Contact stiffness of slider–cam–guide-plate `k_hk` [N/m] (*chosen*: 1e6).
    pub slider_contact_stiffness: f64,
    /// Contact damping of the slider `c_hk` [N·s/m] (*chosen*: 50).
    pub slider_contact_damping: f64,
    /// Slider mass `m_hk` \[kg\] (*chosen*: 0.05).
    pub slider_mass: f64,
    /// Ball-screw lead `l` [m/rev] (*chosen*: 0.004).
    pub screw_lead: f64,
    /// Torque constant of the stiffness-adjustment motor `K_t` [N·m/A] (*chosen*: 0.05).
    pub motor_torque_constant: f64,
    /// Output-housing inertia `J_wk` [kg·m²] (*chosen*: 2e-3, an aluminium shell of ~0.5 kg at 63 mm).
    pub housing_inertia: f64,
    /// Output-housing bearing damping `C_wk` [N·m·s/rad] (*chosen*: 0.02).
    pub housing_damping: f64,
    /// Output-housing stiffness to ground `K_wk` [N·m/rad] (*chosen*: 0, a free output).
    pub housing_stiffness: f64,
    /// Main-motor position-servo stiffness on the input shaft `k_d` [N·m/rad]
    /// (*chosen*: 1e4; 0 makes the input a pure torque input).
    pub drive_stiffness: f64,
    /// Main-motor servo damping `c_d` [N·m·s/rad] (*chosen*: 4, ζ ≈ 0.7 on the sun).
    pub drive_damping: f64,
}

impl Default for ApvsaParams {
    fn default() -> Self {
        Self::table2()
    }
}

impl ApvsaParams {
    /// Seed 000 Table 2 plus the documented choices, in the physically
    /// consistent reading: mesh stiffnesses in N/mm, Willis ring-mesh sign.
    pub fn table2() -> Self {
        Self::table2_in(MeshStiffnessUnit::default())
    }

    /// Table 2 with its mesh stiffnesses read in `unit` (Willis ring-mesh sign).
    pub fn table2_in(unit: MeshStiffnessUnit) -> Self {
        let mut p = Self::table2_printed();
        let (kt, kn) = TABLE_2_MESH_STIFFNESS;
        p.sun_mesh_stiffness = unit.to_si(kt, p.sun_radius);
        p.ring_mesh_stiffness = unit.to_si(kn, p.ring_radius);
        p
    }

    /// The reading geardyn used before issue 13: stiffnesses in N/m as printed
    /// and the ring-mesh sign as first reconstructed ([`RingMeshSign::AsPrinted`]).
    pub fn table2_as_printed() -> Self {
        ApvsaParams {
            ring_mesh_sign: RingMeshSign::AsPrinted,
            ..Self::table2_printed()
        }
    }

    /// Mesh damping ratios `(ζ_t, ζ_n)` of the sun and ring meshes [-]: each
    /// mesh as a two-inertia oscillator along its line of action,
    /// ```text
    /// ζ = c / (2 sqrt(k m_e)),   1/m_e = r_g²/J_g + r_xx²/J_xx     (g: sun or ring)
    /// ```
    pub fn mesh_damping_ratios(&self) -> (f64, f64) {
        let planet = self.planet_radius.powi(2) / self.planet_inertia;
        let zeta = |c: f64, k: f64, r: f64, j: f64| {
            let me = 1.0 / (r * r / j + planet);
            c / (2.0 * (k * me).sqrt())
        };
        (
            zeta(
                self.sun_mesh_damping,
                self.sun_mesh_stiffness,
                self.sun_radius,
                self.sun_inertia,
            ),
            zeta(
                self.ring_mesh_damping,
                self.ring_mesh_stiffness,
                self.ring_radius,
                self.ring_inertia,
            ),
        )
    }

    /// Table 2 with the stiffness numbers in N/m as printed, Willis sign.
    fn table2_printed() -> Self {
        ApvsaParams {
            planets: 2,
            sun_inertia: 8.858e-4,
            ring_inertia: 1.669e-3,
            planet_inertia: 9.724e-4,
            sun_radius: 0.0255,
            planet_radius: 0.0388,
            ring_radius: 0.1095,
            sun_teeth: 17,
            ring_teeth: 73,
            planet_teeth: 28,
            sun_mesh_stiffness: TABLE_2_MESH_STIFFNESS.0,
            ring_mesh_stiffness: TABLE_2_MESH_STIFFNESS.1,
            ring_mesh_sign: RingMeshSign::Willis,
            mesh_stiffness_variation: 0.0,
            sun_mesh_damping: 45.0,
            ring_mesh_damping: 35.0,
            sun_error_amplitude: 1e-5,
            ring_error_amplitude: 1e-5,
            sun_backlash: 1e-6,
            ring_backlash: 1e-6,
            switching_damping: true,
            backlash_dead_zone: true,
            spring_stiffness: 4000.0,
            spring_damping: 5.0,
            rack_arm: 0.045,
            pinion_radius: 0.010,
            lever_half_length: 0.100,
            slider_contact_stiffness: 1e6,
            slider_contact_damping: 50.0,
            slider_mass: 0.05,
            screw_lead: 0.004,
            motor_torque_constant: 0.05,
            housing_inertia: 2e-3,
            housing_damping: 0.02,
            housing_stiffness: 0.0,
            drive_stiffness: 1e4,
            drive_damping: 4.0,
        }
    }

    /// Torsional stiffness of the rack-and-pinion spring pair (Eq. 1),
    /// `k_s = 2 k r_m l_s` [N·m/rad].
    pub fn spring_torsional_stiffness(&self) -> f64 {
        2.0 * self.spring_stiffness * self.pinion_radius * self.rack_arm
    }

    /// Torsional damping of the spring pair (Eq. 1), `c_s = B_k r_m l_s` [N·m·s/rad].
    pub fn spring_torsional_damping(&self) -> f64 {
        self.spring_damping * self.pinion_radius * self.rack_arm
    }

    /// Checks every field; errors name field, value, unit and range.
    pub fn validate(&self) -> Result<()> {
        Checker::new()
            .require(
                (1..=16).contains(&self.planets),
                "planets",
                self.planets as f64,
                "",
                "in [1, 16]",
            )
            .positive("sun_inertia", self.sun_inertia, "kg·m²")
            .positive("ring_inertia", self.ring_inertia, "kg·m²")
            .positive("planet_inertia", self.planet_inertia, "kg·m²")
            .positive("sun_radius", self.sun_radius, "m")
            .positive("planet_radius", self.planet_radius, "m")
            .require(
                self.ring_radius > self.sun_radius,
                "ring_radius",
                self.ring_radius,
                "m",
                "> sun_radius",
            )
            .require(
                self.sun_teeth >= 5,
                "sun_teeth",
                self.sun_teeth as f64,
                "",
                ">= 5",
            )
            .require(
                self.ring_teeth > self.sun_teeth,
                "ring_teeth",
                self.ring_teeth as f64,
                "",
                "> sun_teeth",
            )
            .require(
                self.planet_teeth >= 5,
                "planet_teeth",
                self.planet_teeth as f64,
                "",
                ">= 5",
            )
            .positive("sun_mesh_stiffness", self.sun_mesh_stiffness, "N/m")
            .positive("ring_mesh_stiffness", self.ring_mesh_stiffness, "N/m")
            .within(
                "mesh_stiffness_variation",
                self.mesh_stiffness_variation,
                "",
                0.0,
                0.9,
            )
            .non_negative("sun_mesh_damping", self.sun_mesh_damping, "N·s/m")
            .non_negative("ring_mesh_damping", self.ring_mesh_damping, "N·s/m")
            .non_negative("sun_error_amplitude", self.sun_error_amplitude, "m")
            .non_negative("ring_error_amplitude", self.ring_error_amplitude, "m")
            .non_negative("sun_backlash", self.sun_backlash, "m")
            .non_negative("ring_backlash", self.ring_backlash, "m")
            .positive("spring_stiffness", self.spring_stiffness, "N/m")
            .non_negative("spring_damping", self.spring_damping, "N·s/m")
            .positive("rack_arm", self.rack_arm, "m")
            .positive("pinion_radius", self.pinion_radius, "m")
            .positive("lever_half_length", self.lever_half_length, "m")
            .positive(
                "slider_contact_stiffness",
                self.slider_contact_stiffness,
                "N/m",
            )
            .non_negative(
                "slider_contact_damping",
                self.slider_contact_damping,
                "N·s/m",
            )
            .positive("slider_mass", self.slider_mass, "kg")
            .positive("screw_lead", self.screw_lead, "m")
            .positive("motor_torque_constant", self.motor_torque_constant, "N·m/A")
            .positive("housing_inertia", self.housing_inertia, "kg·m²")
            .non_negative("housing_damping", self.housing_damping, "N·m·s/rad")
            .non_negative("housing_stiffness", self.housing_stiffness, "N·m/rad")
            .non_negative("drive_stiffness", self.drive_stiffness, "N·m/rad")
            .non_negative("drive_damping", self.drive_damping, "N·m·s/rad")
            .finish()
    }
}
