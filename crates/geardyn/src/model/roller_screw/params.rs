//! Parameters of the planetary roller screw, SI units.
use crate::check::Checker;
use crate::element::MeshStiffness;
use crate::Result;

/// How the gear-mesh phases of the rollers are staggered (seed §4.1,
/// "staggered by Δγ_c = 2π/n_r").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshPhasing {
    /// Physical phasing of equally spaced planets: roller i meshes with the
    /// ring at orbit angle 2π(i−1)/n_r, so its mesh phase leads by
    /// ```text
    /// γ_i = Z_N · 2π (i−1) / n_r   (mod 2π)       [rad of mesh cycle]
    /// ```
    /// (all rollers in phase when n_r divides Z_N, as for Z_N = 65, n_r = 5).
    Physical,
    /// The seed's literal reading: mesh phase of roller i leads by `2π(i−1)/n_r`.
    Sequential,
}

/// A chipped roller-gear tooth: the mesh stiffness of one roller falls by a
/// fraction while that tooth is in mesh (one mesh cycle per roller revolution
/// relative to the carrier).
///
/// ```text
/// k_i(t) = (1 − loss) k(ψ_i)   while floor(ψ_i / 2π) mod Z_c = tooth,   k(ψ_i) otherwise
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChippedTooth {
    /// Index of the faulty roller, 0-based [-].
    pub roller: usize,
    /// Index of the chipped tooth on that roller, `< Z_c` [-].
    pub tooth: usize,
    /// Fractional stiffness loss while it meshes, in `[0, 1)` [-].
    pub stiffness_loss: f64,
}

/// A pitted screw thread flank: the screw–roller thread stiffness of a roller
/// falls by a fraction while its contact passes the pit.
///
/// ```text
/// K_sca,i = (1 − loss) K_sca   while (φ_i − θ_s − ψ_pit) mod 2π < width
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PittedFlank {
    /// Angular position of the pit on the screw ψ_pit \[rad\].
    pub angle: f64,
    /// Angular width of the pit \[rad\], in `(0, 2π)`.
    pub width: f64,
    /// Fractional stiffness loss in the pit, in `[0, 1)` [-].
    pub stiffness_loss: f64,
}

/// Initial state of a run (scenario `[initial]`): a base state and offsets
/// added to it, coordinate by coordinate.
///
/// ```text
/// (q0, v0) = base(θ_p(0)) + (Δq, Δv)
/// base: rolling  static deflection under F_a, rigid-body rolling at ω_s (see `RollerScrew::initial_state`)
///       rest     static deflection under F_a, only the screw turning at ω_s
/// ```
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct InitialConditions {
    /// `Some(true)` rolling, `Some(false)` rest, `None` the analysis's own base
    /// (kinematics: rest, seed §5.1; vibration, clearance sweep, fault: rolling).
    pub rolling: Option<bool>,
    /// Carrier angle `θ_p(0)` \[rad\].
    pub carrier_angle: f64,
    /// `(coordinate index, Δq)` added to the base positions \[m or rad\].
    pub displacement: Vec<(usize, f64)>,
    /// `(coordinate index, Δv)` added to the base velocities \[m/s or rad/s\].
    pub velocity: Vec<(usize, f64)>,
}

/// Parameters of the planetary roller screw (seed 002), SI units. Symbols are
/// the seed's (Section 1 table).
#[derive(Debug, Clone, PartialEq)]
pub struct RollerScrewParams {
    /// Number of rollers `n_r` [-], `≥ 1`.
    pub rollers: usize,
    /// Screw thread pitch radius `r_s` \[m\].
    pub screw_radius: f64,
    /// Roller thread pitch radius `r_c` \[m\].
    pub roller_radius: f64,
    /// Nut thread pitch radius `r_N` \[m\].
    pub nut_radius: f64,
    /// Carrier radius `r_pb` (roller axis to screw axis) \[m\].
    pub carrier_radius: f64,
    /// Screw lead `L_p` (axial travel per screw revolution) \[m\].
    pub lead: f64,
    /// Thread profile angle `β` \[rad\], in (0, π).
    pub profile_angle: f64,
    /// Lead angle at the screw–roller contact `λ_s` \[rad\].
    pub screw_lead_angle: f64,
    /// Lead angle at the roller–nut contact `λ_N` \[rad\].
    pub nut_lead_angle: f64,
    /// Gear pressure angle `α_0` \[rad\].
    pub pressure_angle: f64,
    /// Roller end-gear teeth `Z_c` [-].
    pub roller_teeth: u32,
    /// Ring-gear teeth `Z_N` [-].
    pub ring_teeth: u32,
    /// Roller gear base radius `r_cb` \[m\].
    pub roller_base_radius: f64,
    /// Ring gear base radius `r_Nb` \[m\].
    pub ring_base_radius: f64,
    /// Screw mass `m_s` \[kg\].
    pub screw_mass: f64,
    /// Screw inertia `J_s` [kg·m²].
    pub screw_inertia: f64,
    /// Carrier mass `m_p` \[kg\].
    pub carrier_mass: f64,
    /// Carrier inertia `J_p` [kg·m²].
    pub carrier_inertia: f64,
    /// Nut (with ring gear) mass `m_N` \[kg\].
    pub nut_mass: f64,
    /// Nut inertia `J_N` [kg·m²].
    pub nut_inertia: f64,
    /// Payload moved axially with the nut `m_L` \[kg\], `≥ 0`: rigidly fixed to
    /// the nut flange and guided, it adds to the nut's axial mass only
    /// (`m_N + m_L` on `z_N`; `x_N`, `y_N` keep `m_N`). 0 is the seed's bare nut.
    pub payload_mass: f64,
    /// Roller mass `m_c` \[kg\].
    pub roller_mass: f64,
    /// Roller inertia `J_c` [kg·m²].
    pub roller_inertia: f64,
    /// Screw radial support stiffness `K_s` [N/m].
    pub screw_radial_stiffness: f64,
    /// Screw radial support damping `C_s` [N·s/m].
    pub screw_radial_damping: f64,
    /// Screw axial support stiffness `K_sa` [N/m] (the seed has no z_s equation; see docs).
    pub screw_axial_stiffness: f64,
    /// Screw axial support damping `C_sa` [N·s/m].
    pub screw_axial_damping: f64,
    /// Screw torsional bearing damping `C_sd` [N·m·s/rad].
    pub screw_torsional_damping: f64,
    /// Nut radial support stiffness `K_N` [N/m].
    pub nut_radial_stiffness: f64,
    /// Nut radial support damping `C_N` [N·s/m].
    pub nut_radial_damping: f64,
    /// Nut anti-rotation stiffness `K_Nd` [N·m/rad].
    pub nut_torsional_stiffness: f64,
    /// Nut anti-rotation damping `C_Nd` [N·m·s/rad].
    pub nut_torsional_damping: f64,
    /// Nut axial guide damping `C_Na` [N·s/m].
    pub nut_axial_damping: f64,
    /// Carrier–nut bearing radial stiffness `K_pN` [N/m].
    pub carrier_nut_stiffness: f64,
    /// Carrier–nut bearing radial damping `C_pN` [N·s/m].
    pub carrier_nut_damping: f64,
    /// Carrier–nut bearing torsional damping `C_pNd r_p` [N·m·s/rad].
    pub carrier_nut_torsional_damping: f64,
    /// Roller pin – carrier hole stiffness `K_cp` [N/m].
    pub pin_stiffness: f64,
    /// Roller pin – carrier hole damping `C_cp` [N·s/m].
    pub pin_damping: f64,
    /// Screw–roller thread axial stiffness per roller `K_sca` [N/m].
    pub screw_thread_stiffness: f64,
    /// Screw–roller thread axial damping `C_sca` [N·s/m].
    pub screw_thread_damping: f64,
    /// Screw–roller half clearance `b_s` [m].
    pub screw_half_clearance: f64,
    /// Roller–nut thread axial stiffness per roller `K_Nca` [N/m].
    pub nut_thread_stiffness: f64,
    /// Roller–nut thread axial damping `C_Nca` [N·s/m].
    pub nut_thread_damping: f64,
    /// Roller–nut half clearance `b_N` [m].
    pub nut_half_clearance: f64,
    /// Time-varying mesh stiffness of one roller–ring pair over one mesh cycle `K̃_m(ψ)` [N/m].
    pub mesh_stiffness: MeshStiffness,
    /// Gear mesh damping `C_m` [N·s/m].
    pub mesh_damping: f64,
    /// Gear half backlash `b_g` [m].
    pub half_backlash: f64,
    /// Mesh phasing of the rollers.
    pub phasing: MeshPhasing,
    /// Screw–roller Coulomb friction coefficient `μ_sc` [-] (seed §2.1).
    pub friction_coefficient: f64,
    /// Regularisation width of the Coulomb sign `v_ε` [m/s].
    pub friction_velocity_width: f64,
    /// Screw–roller viscous friction `c_sc` [N·s/m] (seed §5.1 quotes μ_sc in N·s/m).
    pub viscous_friction: f64,
    /// Axial load on the nut `F_a` [N], resisting positive travel (its mean
    /// when [`axial_load_amplitude`](Self::axial_load_amplitude) is not zero).
    pub axial_load: f64,
    /// Amplitude of an alternating axial load `F_1` [N]: the nut carries
    /// `F_a(t) = F_a + F_1 sin(2π f_L t)`; the load reverses when `|F_1| > |F_a|`.
    pub axial_load_amplitude: f64,
    /// Frequency of the alternating axial load `f_L` [Hz].
    pub axial_load_frequency: f64,
    /// Screw speed set point `ω_s` [rad/s].
    pub screw_speed: f64,
    /// Speed-controlled drive: torsional stiffness of the motor coupling `k_d` [N·m/rad].
    pub drive_stiffness: f64,
    /// Drive damping `c_d` [N·m·s/rad].
    pub drive_damping: f64,
    /// Optional chipped roller-gear tooth.
    pub chipped_tooth: Option<ChippedTooth>,
    /// Optional pitted screw flank.
    pub pitted_flank: Option<PittedFlank>,
}

impl RollerScrewParams {
    /// Checks every field; errors name the field, value, unit and range.
    pub fn validate(&self) -> Result<()> {
        let mut c = Checker::new();
        c.require(
            self.rollers >= 1,
            "rollers",
            self.rollers as f64,
            "",
            ">= 1",
        );
        for (f, v) in [
            ("screw_radius", self.screw_radius),
            ("roller_radius", self.roller_radius),
            ("nut_radius", self.nut_radius),
            ("carrier_radius", self.carrier_radius),
            ("lead", self.lead),
            ("roller_base_radius", self.roller_base_radius),
            ("ring_base_radius", self.ring_base_radius),
        ] {
            c.positive(f, v, "m");
        }
        c.within(
            "profile_angle",
            self.profile_angle,
            "rad",
            1e-3,
            std::f64::consts::PI - 1e-3,
        )
        .within(
            "screw_lead_angle",
            self.screw_lead_angle,
            "rad",
            0.0,
            std::f64::consts::FRAC_PI_4,
        )
        .within(
            "nut_lead_angle",
            self.nut_lead_angle,
            "rad",
            0.0,
            std::f64::consts::FRAC_PI_4,
        )
        .within(
            "pressure_angle",
            self.pressure_angle,
            "rad",
            0.0,
            std::f64::consts::FRAC_PI_4,
        )
        .require(
            self.roller_teeth >= 5,
            "roller_teeth",
            self.roller_teeth as f64,
            "",
            ">= 5",
        )
        .require(
            self.ring_teeth > self.roller_teeth,
            "ring_teeth",
            self.ring_teeth as f64,
            "",
            "> roller_teeth",
        );
        for (f, v) in [
            ("screw_mass", self.screw_mass),
            ("carrier_mass", self.carrier_mass),
            ("nut_mass", self.nut_mass),
            ("roller_mass", self.roller_mass),
        ] {
            c.positive(f, v, "kg");
        }
        c.non_negative("payload_mass", self.payload_mass, "kg");
        for (f, v) in [
            ("screw_inertia", self.screw_inertia),
            ("carrier_inertia", self.carrier_inertia),
            ("nut_inertia", self.nut_inertia),
            ("roller_inertia", self.roller_inertia),
        ] {
            c.positive(f, v, "kg·m²");
        }
        for (f, v) in [
            ("screw_radial_stiffness", self.screw_radial_stiffness),
            ("screw_axial_stiffness", self.screw_axial_stiffness),
            ("nut_radial_stiffness", self.nut_radial_stiffness),
            ("carrier_nut_stiffness", self.carrier_nut_stiffness),
            ("pin_stiffness", self.pin_stiffness),
            ("screw_thread_stiffness", self.screw_thread_stiffness),
            ("nut_thread_stiffness", self.nut_thread_stiffness),
        ] {
            c.positive(f, v, "N/m");
        }
        c.positive(
            "nut_torsional_stiffness",
            self.nut_torsional_stiffness,
            "N·m/rad",
        );
        for (f, v) in [
            ("screw_radial_damping", self.screw_radial_damping),
            ("screw_axial_damping", self.screw_axial_damping),
            ("nut_radial_damping", self.nut_radial_damping),
            ("nut_axial_damping", self.nut_axial_damping),
            ("carrier_nut_damping", self.carrier_nut_damping),
            ("pin_damping", self.pin_damping),
            ("screw_thread_damping", self.screw_thread_damping),
            ("nut_thread_damping", self.nut_thread_damping),
            ("mesh_damping", self.mesh_damping),
            ("viscous_friction", self.viscous_friction),
        ] {
            c.non_negative(f, v, "N·s/m");
        }
        for (f, v) in [
            ("screw_torsional_damping", self.screw_torsional_damping),
            ("nut_torsional_damping", self.nut_torsional_damping),
            (
                "carrier_nut_torsional_damping",
                self.carrier_nut_torsional_damping,
            ),
            ("drive_damping", self.drive_damping),
        ] {
            c.non_negative(f, v, "N·m·s/rad");
        }
        c.non_negative("drive_stiffness", self.drive_stiffness, "N·m/rad")
            .non_negative("screw_half_clearance", self.screw_half_clearance, "m")
            .non_negative("nut_half_clearance", self.nut_half_clearance, "m")
            .non_negative("half_backlash", self.half_backlash, "m")
            .non_negative("friction_coefficient", self.friction_coefficient, "")
            .positive(
                "friction_velocity_width",
                self.friction_velocity_width,
                "m/s",
            )
            .finite("axial_load", self.axial_load, "N")
            .alternating(
                "axial_load_amplitude",
                self.axial_load_amplitude,
                "axial_load_frequency",
                self.axial_load_frequency,
            )
            .finite("screw_speed", self.screw_speed, "rad/s");
        if let Some(f) = &self.chipped_tooth {
            c.require(
                f.roller < self.rollers,
                "chipped_tooth.roller",
                f.roller as f64,
                "",
                &format!("< rollers = {}", self.rollers),
            )
            .require(
                f.tooth < self.roller_teeth as usize,
                "chipped_tooth.tooth",
                f.tooth as f64,
                "",
                &format!("< roller_teeth = {}", self.roller_teeth),
            )
            .within(
                "chipped_tooth.stiffness_loss",
                f.stiffness_loss,
                "",
                0.0,
                0.99,
            );
        }
        if let Some(f) = &self.pitted_flank {
            c.finite("pitted_flank.angle", f.angle, "rad")
                .within(
                    "pitted_flank.width",
                    f.width,
                    "rad",
                    1e-6,
                    std::f64::consts::TAU - 1e-6,
                )
                .within(
                    "pitted_flank.stiffness_loss",
                    f.stiffness_loss,
                    "",
                    0.0,
                    0.99,
                );
        }
        c.finish()
    }

    /// Rigid-body carrier/screw velocity ratio for rolling without slip at the
    /// screw–roller contact and at the roller–ring gear (nut not rotating):
    /// ```text
    /// ω_p / ω_s = r_s / (r_pb + r_pb r_c / r_cb · r_cb / r_c) = r_s / (2 r_pb)     [-]
    /// ```
    /// derived from `v_rel = ω_s r_s − (ω_p r_pb − ω_c r_c) = 0` and the gear
    /// rolling condition `r_cb ω_c = −r_pb ω_p cos α_0` (δ_Nc of seed §2.3 constant).
    pub fn geometric_velocity_ratio(&self) -> f64 {
        let spin = self.carrier_radius * self.pressure_angle.cos() / self.roller_base_radius;
        self.screw_radius / (self.carrier_radius + spin * self.roller_radius)
    }

    /// Axial load on the nut at time `t` [N]:
    /// ```text
    /// F_a(t) = F_a + F_1 sin(2π f_L t)
    /// ```
    #[inline]
    pub fn axial_load_at(&self, t: f64) -> f64 {
        if self.axial_load_amplitude == 0.0 {
            self.axial_load
        } else {
            self.axial_load
                + self.axial_load_amplitude
                    * (std::f64::consts::TAU * self.axial_load_frequency * t).sin()
        }
    }

    /// Carrier frequency `f_p = ω_s (ω_p/ω_s) / 2π` at the set-point speed [Hz].
    pub fn carrier_frequency_hz(&self) -> f64 {
        self.screw_speed.abs() * self.geometric_velocity_ratio() / std::f64::consts::TAU
    }

    /// Gear mesh frequency `f_m = f_p Z_N` (seed §5.2) [Hz].
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.carrier_frequency_hz() * self.ring_teeth as f64
    }
}
