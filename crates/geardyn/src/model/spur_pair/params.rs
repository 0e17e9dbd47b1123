use crate::check::Checker;
use crate::element::MeshStiffness;
use crate::Result;

/// Shape of the mesh-stiffness variation over one mesh cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessShape {
    /// `k_m + k_a cos ψ` (seed 001 Eq. 1).
    Harmonic,
    /// Rectangular wave of peak-to-peak `2 k_a` with mean `k_m`:
    /// `k_single = k_m − 2 k_a (ε − 1)`, `k_double = k_single + 2 k_a`.
    Rectangular,
    /// Periodic linear interpolation of [`SpurPairParams::stiffness_table`]
    /// (samples at `ψ_j = 2π j / n`); `k_m` is their mean.
    Table,
}

/// Parameters of the spur pair, SI units.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpurPairParams {
    /// Pinion teeth `z_1`.
    pub pinion_teeth: u32,
    /// Gear teeth `z_2`.
    pub gear_teeth: u32,
    /// Pinion inertia `I_1` [kg·m²].
    pub pinion_inertia: f64,
    /// Gear inertia `I_2` [kg·m²].
    pub gear_inertia: f64,
    /// Pinion base radius `r_b1` [m].
    pub pinion_base_radius: f64,
    /// Gear base radius `r_b2` [m].
    pub gear_base_radius: f64,
    /// Mean mesh stiffness `k_m` [N/m].
    pub mesh_stiffness_mean: f64,
    /// Mesh stiffness variation `k_a` [N/m].
    pub mesh_stiffness_amplitude: f64,
    /// Variation shape.
    pub stiffness_shape: StiffnessShape,
    /// Contact ratio `ε` (rectangular shape) [-].
    pub contact_ratio: f64,
    /// Mesh damping ratio `ζ` [-].
    pub damping_ratio: f64,
    /// Switch mesh damping off in the gap (seed 000 Eq. 5).
    pub switching_damping: bool,
    /// Half backlash `b` [m].
    pub half_backlash: f64,
    /// Static transmission error amplitude `e` [m].
    pub transmission_error: f64,
    /// Its phase `φ_e` [rad].
    pub transmission_error_phase: f64,
    /// Mean pinion torque `T_1` [N·m].
    pub pinion_torque: f64,
    /// Fluctuating torque amplitude `T_a` [N·m].
    pub fluctuating_torque: f64,
    /// Fluctuating torque frequency `Ω_T` [rad/s].
    pub fluctuating_frequency: f64,
    /// Pinion speed `Ω_1` [rad/s].
    pub pinion_speed: f64,
    /// Tabulated `k(ψ)` [N/m] at `ψ_j = 2π j / n`, `n ≥ 2` (the `table`
    /// shape; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stiffness_table: Vec<f64>,
}

impl SpurPairParams {
    /// A module-3 pair of 25/25 teeth, 20 mm wide steel discs, 20 N·m, 10 µm
    /// half backlash, 2 µm transmission error, ζ = 0.05 (a typical test-rig pair
    /// in the spirit of Kahraman & Blankenship 1997).
    pub fn example() -> Self {
        let radius = 0.0375; // pitch radius m·z/2 [m]
        let base = radius * 20f64.to_radians().cos();
        let inertia = 0.5 * 7850.0 * std::f64::consts::PI * radius.powi(4) * 0.020;
        SpurPairParams {
            pinion_teeth: 25,
            gear_teeth: 25,
            pinion_inertia: inertia,
            gear_inertia: inertia,
            pinion_base_radius: base,
            gear_base_radius: base,
            mesh_stiffness_mean: 3.0e8,
            mesh_stiffness_amplitude: 0.6e8,
            stiffness_shape: StiffnessShape::Harmonic,
            contact_ratio: 1.6,
            damping_ratio: 0.05,
            switching_damping: false,
            half_backlash: 10e-6,
            transmission_error: 2e-6,
            transmission_error_phase: 0.0,
            pinion_torque: 20.0,
            fluctuating_torque: 0.0,
            fluctuating_frequency: 0.0,
            pinion_speed: 9000.0 * std::f64::consts::PI / 30.0,
            stiffness_table: Vec::new(),
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        Checker::new()
            .require(
                self.pinion_teeth >= 5,
                "pinion_teeth",
                self.pinion_teeth as f64,
                "",
                ">= 5",
            )
            .require(
                self.gear_teeth >= 5,
                "gear_teeth",
                self.gear_teeth as f64,
                "",
                ">= 5",
            )
            .positive("pinion_inertia", self.pinion_inertia, "kg·m²")
            .positive("gear_inertia", self.gear_inertia, "kg·m²")
            .positive("pinion_base_radius", self.pinion_base_radius, "m")
            .positive("gear_base_radius", self.gear_base_radius, "m")
            .positive("mesh_stiffness_mean", self.mesh_stiffness_mean, "N/m")
            .non_negative(
                "mesh_stiffness_amplitude",
                self.mesh_stiffness_amplitude,
                "N/m",
            )
            .within("contact_ratio", self.contact_ratio, "", 1.0, 1.999)
            .within("damping_ratio", self.damping_ratio, "", 0.0, 1.0)
            .non_negative("half_backlash", self.half_backlash, "m")
            .non_negative("transmission_error", self.transmission_error, "m")
            .finite(
                "transmission_error_phase",
                self.transmission_error_phase,
                "rad",
            )
            .finite("pinion_torque", self.pinion_torque, "N·m")
            .non_negative("fluctuating_torque", self.fluctuating_torque, "N·m")
            .non_negative("fluctuating_frequency", self.fluctuating_frequency, "rad/s")
            .non_negative("pinion_speed", self.pinion_speed, "rad/s")
            .finish()?;
        self.mesh_stiffness().map(|_| ())
    }

    /// The stiffness law of these parameters.
    pub fn mesh_stiffness(&self) -> Result<MeshStiffness> {
        let (km, ka) = (self.mesh_stiffness_mean, self.mesh_stiffness_amplitude);
        match self.stiffness_shape {
            StiffnessShape::Harmonic => MeshStiffness::harmonic(km, ka),
            StiffnessShape::Table => MeshStiffness::tabulated(self.stiffness_table.clone()),
            StiffnessShape::Rectangular => {
                let single = km - 2.0 * ka * (self.contact_ratio - 1.0);
                if !(single > 0.0) {
                    return Err(crate::Error::out_of_range(
                        "mesh_stiffness_amplitude",
                        ka,
                        "N/m",
                        &format!(
                            "< k_m / (2 (ε − 1)) = {} for a positive single-pair stiffness",
                            km / (2.0 * (self.contact_ratio - 1.0))
                        ),
                    ));
                }
                MeshStiffness::rectangular(single, single + 2.0 * ka, self.contact_ratio)
            }
        }
    }
}
