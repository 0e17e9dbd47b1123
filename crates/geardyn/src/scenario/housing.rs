//! Scenario file of an FE housing (`scenarios/housing.toml`): mesh, materials per
//! physical volume, supports, interfaces (bearing seats), sensors, eigen-solver and
//! reduction settings. Units are in the field names where they are not SI
//! (`youngs_modulus_gpa`, `shift_hz`, `master_mm`); densities are kg/m³ and
//! stiffnesses N/m.
use crate::fem::craig_bampton::CraigBamptonOptions;
use crate::fem::lanczos::LanczosOptions;
use crate::fem::model::{ModelSpec, Support, SupportKind};
use crate::fem::solid::Material;
use crate::scenario::Checker;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The worked example (the coarse reducer housing of the test data).
pub const HOUSING_TOML: &str = include_str!("../../../../scenarios/housing.toml");

/// The repository root (compile time): the last place relative paths of
/// scenario files are looked up, and where the built-in examples' paths start.
pub fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Where a relative path `path` of a scenario file whose folder is `base_dir` may be,
/// in the order tried: the file's folder, the working directory, the repository
/// root ([`repository_root`]). An absolute path is the only candidate.
pub fn path_candidates(base_dir: &Path, path: &str) -> Vec<PathBuf> {
    let p = Path::new(path);
    if p.is_absolute() {
        return vec![p.to_path_buf()];
    }
    let mut out = vec![base_dir.join(p)];
    if let Ok(cwd) = std::env::current_dir() {
        out.push(cwd.join(p));
    }
    out.push(repository_root().join(p));
    out
}

/// The first existing file among [`path_candidates`], or an error for `field`
/// (dotted path) of `file` listing every place tried.
pub fn resolve_path(base_dir: &Path, path: &str, field: &str, file: &str) -> Result<PathBuf> {
    let candidates = path_candidates(base_dir, path);
    if let Some(found) = candidates.iter().find(|c| c.is_file()) {
        return Ok(found.clone());
    }
    Err(Error::Scenario {
        file: file.to_string(),
        message: format!(
            "{field} = \"{path}\": no such file (tried {}; a relative path is looked up beside \
             the scenario file, then in the working directory, then in the repository)",
            candidates
                .iter()
                .map(|c| c.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    })
}

/// `[[material]]`: an isotropic material on a physical volume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// Physical volume group.
    pub group: String,
    /// Young's modulus [GPa].
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// Density [kg/m³].
    pub density: f64,
}

/// Support kind in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SupportKindFile {
    /// Clamp every node of the group.
    Fixed,
    /// Springs to ground spread by area.
    Spring,
}

/// `[[support]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportFile {
    /// Physical group (a surface for springs).
    pub group: String,
    /// `fixed` or `spring`.
    pub kind: SupportKindFile,
    /// Total spring stiffness per global direction `[k_x, k_y, k_z]` [N/m] (springs only).
    #[serde(default)]
    pub stiffness: Option<[f64; 3]>,
}

/// `[[interface]]`: a bearing seat (or any surface) tied to a master node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterfaceFile {
    /// Master name (DOF names `name.ux` … `name.rz`).
    pub name: String,
    /// Physical surface coupled to the master.
    pub group: String,
    /// Master position [mm]; default: the area centroid of the surface.
    #[serde(default)]
    pub master_mm: Option<[f64; 3]>,
}

/// `[[sensor]]`: a measurement point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorFile {
    /// Name (as in measured-mode CSV headers).
    pub name: String,
    /// Physical group holding the point (its first node is used).
    pub group: String,
    /// Node number of this point in UFF test files.
    #[serde(default)]
    pub uff_node: Option<i64>,
}

/// `[[mass]]`: a part carried by a surface (gears, shafts and carriers on a bearing seat),
/// its mass smeared over the surface by area (`(m/A) ∫ N_a N_b dA` per direction,
/// `docs/models/housing.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassFile {
    /// Physical surface carrying the mass.
    pub group: String,
    /// Mass [kg].
    pub mass_kg: f64,
}

/// `[reduction]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReductionFile {
    /// Fixed-interface modes kept [-].
    pub interface_modes: usize,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HousingFile {
    /// Gmsh `.msh` 4.1 file; a relative path is looked up beside the scenario
    /// file, then in the working directory, then in the repository ([`resolve_path`]).
    pub mesh: String,
    /// Metres per mesh length unit [m] (1 for metres, 0.001 for millimetres).
    #[serde(default = "one")]
    pub mesh_unit_m: f64,
    /// Modes wanted [-].
    pub modes: usize,
    /// Shift as a frequency [Hz]: `σ = sign(shift_hz) (2π shift_hz)²`; negative for free–free.
    pub shift_hz: f64,
    /// Lanczos block size [-].
    #[serde(default = "default_block")]
    pub block_size: usize,
    /// Lanczos relative residual tolerance [-].
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Threads of the sparse factorisation [-].
    #[serde(default = "one_usize")]
    pub threads: usize,
    /// Materials.
    pub material: Vec<MaterialFile>,
    /// Supports (none: free–free).
    #[serde(default)]
    pub support: Vec<SupportFile>,
    /// Masses carried by surfaces (none: the housing alone).
    #[serde(default)]
    pub mass: Vec<MassFile>,
    /// Interfaces.
    #[serde(default)]
    pub interface: Vec<InterfaceFile>,
    /// Sensors.
    #[serde(default)]
    pub sensor: Vec<SensorFile>,
    /// Reduction settings.
    #[serde(default)]
    pub reduction: Option<ReductionFile>,
    /// Folder the mesh path is relative to (set by [`HousingFile::read`]).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// Label of the file in errors.
    #[serde(skip)]
    pub label: String,
}

fn one() -> f64 {
    1.0
}
fn one_usize() -> usize {
    1
}
fn default_block() -> usize {
    6
}
fn default_tolerance() -> f64 {
    1e-10
}

impl HousingFile {
    /// Parses TOML text; `file` labels errors, `base_dir` resolves the mesh path.
    pub fn parse(text: &str, file: &str, base_dir: &Path) -> Result<Self> {
        let mut h: HousingFile = super::from_toml_str(text, file)?;
        h.base_dir = base_dir.to_path_buf();
        h.label = file.to_string();
        Ok(h)
    }

    /// Reads and parses a scenario file.
    pub fn read(path: &Path) -> Result<Self> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
            file: label.clone(),
            message: format!("cannot read: {e}"),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, &label, &dir)
    }

    /// The built-in example, its paths relative to the repository root.
    pub fn example() -> Self {
        Self::parse(HOUSING_TOML, "scenarios/housing.toml", &repository_root())
            .expect("the built-in housing scenario parses")
    }

    /// Path of the mesh file: the first existing one of [`path_candidates`]
    /// (the first candidate when none exists).
    pub fn mesh_path(&self) -> PathBuf {
        let c = path_candidates(&self.base_dir, &self.mesh);
        c.iter().find(|p| p.is_file()).unwrap_or(&c[0]).clone()
    }

    /// The mesh path, or an error naming `mesh`, the file and every place tried.
    pub fn resolve_mesh(&self) -> Result<PathBuf> {
        resolve_path(&self.base_dir, &self.mesh, "mesh", &self.label)
    }

    /// `σ` [rad²/s²] from `shift_hz`.
    pub fn shift(&self) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.shift_hz;
        self.shift_hz.signum() * w * w
    }

    /// Checks every field (file, dotted path, unit and range in the error).
    pub fn validate(&self) -> Result<()> {
        let mut c = Checker::new();
        c.require(
            !self.mesh.trim().is_empty(),
            "mesh",
            0.0,
            "",
            "a non-empty path to a .msh file",
        )
        .positive("mesh_unit_m", self.mesh_unit_m, "m")
        .within("modes", self.modes as f64, "", 1.0, 10000.0)
        .finite("shift_hz", self.shift_hz, "Hz")
        .within("block_size", self.block_size as f64, "", 1.0, 64.0)
        .require(
            self.tolerance > 0.0 && self.tolerance < 1e-2,
            "tolerance",
            self.tolerance,
            "",
            "in (0, 1e-2)",
        )
        .within("threads", self.threads as f64, "", 1.0, 256.0)
        .require(
            !self.material.is_empty(),
            "material",
            0.0,
            "",
            ">= 1 [[material]] table",
        );
        for (k, m) in self.material.iter().enumerate() {
            c.positive(
                &format!("material[{k}].youngs_modulus_gpa"),
                m.youngs_modulus_gpa,
                "GPa",
            )
            .require(
                m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5,
                &format!("material[{k}].poisson_ratio"),
                m.poisson_ratio,
                "",
                "in (-1, 0.5)",
            )
            .positive(&format!("material[{k}].density"), m.density, "kg/m^3");
        }
        for (k, s) in self.support.iter().enumerate() {
            match (s.kind, s.stiffness) {
                (SupportKindFile::Spring, Some(ks)) => {
                    for (d, v) in ks.iter().enumerate() {
                        c.non_negative(&format!("support[{k}].stiffness[{d}]"), *v, "N/m");
                    }
                    c.require(
                        ks.iter().any(|v| *v > 0.0),
                        &format!("support[{k}].stiffness"),
                        0.0,
                        "N/m",
                        "at least one direction > 0",
                    );
                }
                (SupportKindFile::Spring, None) => {
                    c.require(
                        false,
                        &format!("support[{k}].stiffness"),
                        0.0,
                        "N/m",
                        "[k_x, k_y, k_z] given for a spring",
                    );
                }
                (SupportKindFile::Fixed, Some(_)) => {
                    c.require(
                        false,
                        &format!("support[{k}].stiffness"),
                        0.0,
                        "N/m",
                        "absent for kind = \"fixed\"",
                    );
                }
                (SupportKindFile::Fixed, None) => {}
            }
        }
        for (k, m) in self.mass.iter().enumerate() {
            c.non_negative(&format!("mass[{k}].mass_kg"), m.mass_kg, "kg");
        }
        for (k, i) in self.interface.iter().enumerate() {
            if let Some(p) = i.master_mm {
                for (d, v) in p.iter().enumerate() {
                    c.finite(&format!("interface[{k}].master_mm[{d}]"), *v, "mm");
                }
            }
            c.require(
                self.interface.iter().filter(|j| j.name == i.name).count() == 1,
                &format!("interface[{k}].name"),
                0.0,
                "",
                "unique among the interfaces",
            );
        }
        if let Some(r) = &self.reduction {
            c.within(
                "reduction.interface_modes",
                r.interface_modes as f64,
                "",
                0.0,
                10000.0,
            )
            .require(
                !self.interface.is_empty(),
                "interface",
                0.0,
                "",
                ">= 1 [[interface]] for a reduction",
            );
        }
        c.finish().map_err(|e| super::in_file(e, &self.label))
    }

    /// The model description (materials in Pa, supports in N/m).
    pub fn model_spec(&self) -> ModelSpec {
        ModelSpec {
            length_unit: self.mesh_unit_m,
            materials: self
                .material
                .iter()
                .map(|m| {
                    (
                        m.group.clone(),
                        Material {
                            youngs_modulus: m.youngs_modulus_gpa * 1e9,
                            poisson_ratio: m.poisson_ratio,
                            density: m.density,
                        },
                    )
                })
                .collect(),
            supports: self
                .support
                .iter()
                .map(|s| Support {
                    group: s.group.clone(),
                    kind: match s.kind {
                        SupportKindFile::Fixed => SupportKind::Fixed,
                        SupportKindFile::Spring => SupportKind::Spring {
                            stiffness: s.stiffness.unwrap_or([0.0; 3]),
                        },
                    },
                })
                .collect(),
            masses: self
                .mass
                .iter()
                .map(|m| (m.group.clone(), m.mass_kg))
                .collect(),
        }
    }

    /// Lanczos settings for `modes` modes.
    pub fn lanczos(&self, modes: usize) -> LanczosOptions {
        LanczosOptions {
            modes,
            shift: self.shift(),
            block_size: self.block_size,
            tolerance: self.tolerance,
            ..LanczosOptions::default()
        }
    }

    /// Craig–Bampton settings (`[reduction]`, default 20 fixed-interface modes).
    pub fn craig_bampton(&self) -> CraigBamptonOptions {
        let k = self.reduction.as_ref().map_or(20, |r| r.interface_modes);
        CraigBamptonOptions {
            interface_modes: k,
            shift: self.shift(),
            lanczos: self.lanczos(k.max(1)),
            threads: self.threads,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_parses_and_validates() {
        let h = HousingFile::example();
        h.validate().unwrap();
        assert!(h.mesh_path().exists(), "{}", h.mesh_path().display());
    }

    #[test]
    fn unknown_group_and_missing_mesh_name_the_field() {
        let text = HOUSING_TOML.replace("group = \"seat_out\"", "group = \"seat_outt\"");
        let h = HousingFile::parse(&text, "h.toml", &HousingFile::example().base_dir).unwrap();
        let e = crate::fem::load(&h).unwrap_err().to_string();
        assert!(
            e.starts_with("h.toml: interface[3].group = \"seat_outt\" is not a physical group"),
            "{e}"
        );
        assert!(e.contains("seat_out,") || e.contains("seat_out "), "{e}");
        let text = HOUSING_TOML.replace("housing_coarse.msh", "nope.msh");
        let h = HousingFile::parse(&text, "h.toml", &HousingFile::example().base_dir).unwrap();
        let e = crate::fem::load(&h).unwrap_err().to_string();
        assert!(
            e.starts_with("h.toml: mesh = ") && e.contains("no such file"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_file_field_unit_and_range() {
        let text = HOUSING_TOML.replace("poisson_ratio = 0.3", "poisson_ratio = 0.5");
        let h = HousingFile::parse(&text, "h.toml", Path::new(".")).unwrap();
        let e = h.validate().unwrap_err().to_string();
        assert!(
            e.contains("h.toml")
                && e.contains("material[0].poisson_ratio")
                && e.contains("(-1, 0.5)"),
            "{e}"
        );
        let text = HOUSING_TOML.replace("modes = 20", "modes = 20\nbogus = 1");
        let e = HousingFile::parse(&text, "h.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("h.toml") && e.contains("line") && e.contains("bogus"),
            "{e}"
        );
    }
}
