//! Planetary gear trains: any number of stages, `N ≥ 1` planets each, in the
//! translational–torsional lumped form in the rotating carrier frame (Lin &
//! Parker, *J. Vib. Acoust.* 121 (1999) 316–321) or the purely torsional form,
//! with the nonlinear mesh of seed 001 (§5.1.1). Equation by equation in
//! `docs/models/planetary.md`.
//!
//! ```text
//! coordinates per stage: sun, ring, carrier (x, y, u), planets (ζ, η, u);  u = r θ [m]
//! sun mesh  δ_sn = −x_s sin ψ_sn + y_s cos ψ_sn + u_s − ζ_n sin α_s − η_n cos α_s + u_n − e_sn(t)   ψ_sn = ψ_n − α_s
//! ring mesh δ_rn = −x_r sin ψ_rn + y_r cos ψ_rn + u_r + ζ_n sin α_r − η_n cos α_r − u_n − e_rn(t)   ψ_rn = ψ_n + α_r
//! torsional: δ_sn = u_s − u_c cos α_s + u_n − e_sn,   δ_rn = u_r − u_c cos α_r − u_n − e_rn
//! planet bearing: ζ_n − x_c cos ψ_n − y_c sin ψ_n,   η_n + x_c sin ψ_n − y_c cos ψ_n − u_c
//! mesh force  F = k(t) g(δ) + f(δ) c δ̇,   k(t) = k_m + k_a cos(ω_m t + φ_n)     (seed 001 Eqs. 1, 6, 8)
//! phases (Parker & Lin 2004): φ_sn = −z_s ψ_n,  φ_rn = z_r ψ_n + γ_sr
//! M q'' = F_load − K_lin q − C_lin q' − Σ_meshes a (k g(δ) + f c δ̇)
//! shaft j→j+1: k_sh (u_cj / r_cj − u_s,j+1 / r_s,j+1)²/2
//! ```
//! Frame-rotation (gyroscopic and centripetal) terms are neglected, as in
//! Lin & Parker's free-vibration analysis.
pub mod analysis;
pub mod assemble;
mod kinematics;
mod modes;
mod params;
mod train;
mod transient;

pub use kinematics::{
    fault_frequencies_hz, mesh_frequencies_hz, overall_ratio, seed_mesh_frequency,
    stage_kinematics, train_kinematics, FaultFrequencies, StageKinematics,
};
pub use modes::{
    modal_analysis, shape_kind, shape_measures, ClassifiedMode, ModalAnalysis, ModeKind,
    ShapeMeasures, DEGENERACY_TOLERANCE, SHAPE_TOLERANCE,
};
pub use params::{
    CentralBody, Factors, Formulation, Member, MeshParams, PlanetBody, PlanetaryParams,
    RingErrorRate, SpeedProfile, StageParams,
};
pub use train::{Coupling, Mesh, MeshKind, PlanetaryTrain, StageLayout};
pub use transient::{alias_warnings, run_transient, solver_defaults, AliasWarning};

#[cfg(test)]
mod tests;
