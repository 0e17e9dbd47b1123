//! Scenario file of a flexible housing coupled to a planetary train
//! (`scenarios/housing-coupled.toml`): which housing file, which planetary
//! scenario, the extra interfaces (ring seats) and supports (the bench
//! mounting), and which seat each gear member connects to with what
//! stiffness. Units are in the field names where they are not SI; stiffnesses
//! are N/m and N·m/rad, dampings N·s/m and N·m·s/rad.
//!
//! ```toml
//! housing = "scenarios/housing.toml"      # mesh, material, bearing seats, sensors
//! planetary = "scenarios/reducer.toml"    # merged onto the built-in reducer, as --params
//! housing_damping_ratio = 0.02            # modal damping of the reduced housing
//! [[interface]]                           # added to the housing file's interfaces
//! name = "ring_seat_1"
//! group = "ring_seat_1"
//! [[support]]                             # added to the housing file's supports
//! group = "feet"
//! kind = "fixed"
//! [[connection]]
//! member = "s1_ring"                      # s<stage>_<sun|ring|carrier>
//! seat = "ring_seat_1"                    # an interface name
//! radial_stiffness = 1e9                  # default: the member's bearing_stiffness
//! ```
use super::housing::{resolve_path, HousingFile, InterfaceFile, SupportFile, SupportKindFile};
use super::planetary::{PlanetaryFile, REDUCER_TOML};
use crate::scenario::Checker;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The worked example: the reducer of seed 001 in the representative housing.
pub const COUPLED_TOML: &str = include_str!("../../../../scenarios/housing-coupled.toml");

/// `[[connection]]`: a gear member's supports moved from ground to a housing seat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionFile {
    /// The member, `s<stage>_<sun|ring|carrier>` (1-based stage).
    pub member: String,
    /// The housing interface (master node) it sits in.
    pub seat: String,
    /// Move the member's radial bearing (x, y) to the seat (default: true).
    #[serde(default)]
    pub radial: Option<bool>,
    /// Radial stiffness of the bearing or mount in x and y [N/m]; default: the
    /// member's `bearing_stiffness` in the planetary file.
    #[serde(default)]
    pub radial_stiffness: Option<f64>,
    /// Radial damping [N·s/m]; default: the member's `bearing_damping`.
    #[serde(default)]
    pub radial_damping: Option<f64>,
    /// Move the member's torsional support to the seat too (default: true for
    /// the stage's held member, whose torsional support is its mounting in the
    /// housing; false otherwise, e.g. the motor coupling of the input sun).
    #[serde(default)]
    pub torsion: Option<bool>,
    /// Torsional stiffness to the seat [N·m/rad]; default: the member's `torsional_stiffness`.
    #[serde(default)]
    pub torsional_stiffness: Option<f64>,
    /// Torsional damping [N·m·s/rad]; default: the member's `torsional_damping`.
    #[serde(default)]
    pub torsional_damping: Option<f64>,
}

/// `[modes]` of the coupled model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledModesFile {
    /// Lowest modes reported [-] (all when larger than the model).
    pub count: usize,
}

/// `[time]` overrides of the planetary file's `[time]` for the coupled transient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledTimeFile {
    /// End time \[s\].
    #[serde(default)]
    pub t_end_s: Option<f64>,
    /// Start of the steady window \[s\].
    #[serde(default)]
    pub steady_after_s: Option<f64>,
}

/// The whole coupling file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingFile {
    /// Housing scenario file (looked up beside this file, then in the working
    /// directory, then in the repository).
    pub housing: String,
    /// Planetary scenario file (whole or partial, merged onto the built-in
    /// reducer as `--params` is); same lookup. Translational–torsional form.
    pub planetary: String,
    /// Fixed-interface modes of the reduction [-] (default: the housing file's `[reduction]`).
    #[serde(default)]
    pub interface_modes: Option<usize>,
    /// Modal damping ratio of every elastic mode of the reduced housing [-].
    #[serde(default = "default_damping")]
    pub housing_damping_ratio: f64,
    /// Interfaces added to the housing file's (the ring seats).
    #[serde(default)]
    pub interface: Vec<InterfaceFile>,
    /// Supports added to the housing file's (the bench mounting).
    #[serde(default)]
    pub support: Vec<SupportFile>,
    /// The connections, one per gear member that sits in the housing.
    pub connection: Vec<ConnectionFile>,
    /// Modes of the coupled model.
    #[serde(default = "default_modes")]
    pub modes: CoupledModesFile,
    /// Overrides of the planetary `[time]` for the coupled transient.
    #[serde(default)]
    pub time: Option<CoupledTimeFile>,
    /// Folder the paths are relative to (set by [`CouplingFile::read`]).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// Label of the file in errors.
    #[serde(skip)]
    pub label: String,
}

fn default_damping() -> f64 {
    0.02
}

fn default_modes() -> CoupledModesFile {
    CoupledModesFile { count: 40 }
}

/// A gear member named in a connection: 0-based stage and member.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemberRef {
    /// 0-based stage.
    pub stage: usize,
    /// Sun, ring or carrier.
    pub member: crate::model::planetary::Member,
}

impl MemberRef {
    /// Parses `s<stage>_<sun|ring|carrier>` (1-based stage).
    pub fn parse(text: &str) -> Option<MemberRef> {
        use crate::model::planetary::Member;
        let rest = text.strip_prefix('s')?;
        let (stage, member) = rest.split_once('_')?;
        let stage: usize = stage.parse().ok()?;
        let member = match member {
            "sun" => Member::Sun,
            "ring" => Member::Ring,
            "carrier" => Member::Carrier,
            _ => return None,
        };
        if stage == 0 {
            return None;
        }
        Some(MemberRef {
            stage: stage - 1,
            member,
        })
    }
}

impl CouplingFile {
    /// Parses TOML text; `file` labels errors, `base_dir` resolves the paths.
    pub fn parse(text: &str, file: &str, base_dir: &Path) -> Result<Self> {
        let mut c: CouplingFile = super::from_toml_str(text, file)?;
        c.base_dir = base_dir.to_path_buf();
        c.label = file.to_string();
        Ok(c)
    }

    /// Reads and parses a coupling file.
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
        Self::parse(
            COUPLED_TOML,
            "scenarios/housing-coupled.toml",
            &super::housing::repository_root(),
        )
        .expect("the built-in coupling scenario parses")
    }

    /// The housing file with this file's interfaces, supports and reduction size added.
    pub fn housing_file(&self) -> Result<HousingFile> {
        let path = resolve_path(&self.base_dir, &self.housing, "housing", &self.label)?;
        let mut h = HousingFile::read(&path)?;
        h.interface.extend(self.interface.iter().cloned());
        h.support.extend(self.support.iter().cloned());
        if let Some(k) = self.interface_modes {
            h.reduction = Some(super::housing::ReductionFile { interface_modes: k });
        }
        h.label = format!("{} (with {})", h.label, self.label);
        h.validate()?;
        Ok(h)
    }

    /// The planetary scenario: the built-in reducer with the file merged onto it.
    pub fn planetary_file(&self) -> Result<PlanetaryFile> {
        let path = resolve_path(&self.base_dir, &self.planetary, "planetary", &self.label)?;
        let label = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| Error::Scenario {
            file: label.clone(),
            message: format!("cannot read: {e}"),
        })?;
        let (mut p, _): (PlanetaryFile, String) =
            super::load::load(REDUCER_TOML, Some((&text, &label)), &[])?;
        if let Some(t) = &self.time {
            if let Some(v) = t.t_end_s {
                p.time.t_end_s = v;
            }
            if let Some(v) = t.steady_after_s {
                p.time.steady_after_s = v;
            }
        }
        Ok(p)
    }

    /// Checks every field of this file (file, dotted path, unit and range in the
    /// error); the seats and members are checked against the housing and the
    /// train when the model is built.
    pub fn validate(&self) -> Result<()> {
        let mut c = Checker::new();
        c.require(
            self.housing_damping_ratio >= 0.0 && self.housing_damping_ratio < 1.0,
            "housing_damping_ratio",
            self.housing_damping_ratio,
            "",
            "in [0, 1)",
        )
        .within("modes.count", self.modes.count as f64, "", 1.0, 100000.0)
        .require(
            !self.connection.is_empty(),
            "connection",
            0.0,
            "",
            ">= 1 [[connection]] table",
        );
        if let Some(k) = self.interface_modes {
            c.within("interface_modes", k as f64, "", 0.0, 10000.0);
        }
        if let Some(t) = &self.time {
            if let Some(v) = t.t_end_s {
                c.positive("time.t_end_s", v, "s");
            }
            if let Some(v) = t.steady_after_s {
                c.non_negative("time.steady_after_s", v, "s");
            }
        }
        for (k, s) in self.support.iter().enumerate() {
            if s.kind == SupportKindFile::Spring {
                if let Some(ks) = s.stiffness {
                    for (d, v) in ks.iter().enumerate() {
                        c.non_negative(&format!("support[{k}].stiffness[{d}]"), *v, "N/m");
                    }
                }
            }
        }
        for (k, i) in self.interface.iter().enumerate() {
            if let Some(p) = i.master_mm {
                for (d, v) in p.iter().enumerate() {
                    c.finite(&format!("interface[{k}].master_mm[{d}]"), *v, "mm");
                }
            }
        }
        for (k, cn) in self.connection.iter().enumerate() {
            let f = |name: &str| format!("connection[{k}].{name}");
            c.require(
                MemberRef::parse(&cn.member).is_some(),
                &f("member"),
                0.0,
                "",
                &format!(
                    "s<stage>_<sun|ring|carrier> with a 1-based stage (got \"{}\")",
                    cn.member
                ),
            )
            .require(
                self.connection
                    .iter()
                    .filter(|o| o.member == cn.member)
                    .count()
                    == 1,
                &f("member"),
                0.0,
                "",
                &format!("each member connected once (\"{}\" repeats)", cn.member),
            );
            if let Some(v) = cn.radial_stiffness {
                c.positive(&f("radial_stiffness"), v, "N/m");
            }
            if let Some(v) = cn.radial_damping {
                c.non_negative(&f("radial_damping"), v, "N·s/m");
            }
            if let Some(v) = cn.torsional_stiffness {
                c.positive(&f("torsional_stiffness"), v, "N·m/rad");
            }
            if let Some(v) = cn.torsional_damping {
                c.non_negative(&f("torsional_damping"), v, "N·m·s/rad");
            }
        }
        c.finish().map_err(|e| super::in_file(e, &self.label))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_parses_validates_and_finds_its_files() {
        let c = CouplingFile::example();
        c.validate().unwrap();
        let h = c.housing_file().unwrap();
        assert!(h.resolve_mesh().is_ok());
        assert!(h.interface.iter().any(|i| i.name == "ring_seat_1"));
        let p = c.planetary_file().unwrap();
        assert_eq!(p.stage.len(), 2);
    }

    #[test]
    fn members_parse_and_bad_fields_name_the_dotted_path() {
        use crate::model::planetary::Member;
        assert_eq!(
            MemberRef::parse("s2_carrier"),
            Some(MemberRef {
                stage: 1,
                member: Member::Carrier
            })
        );
        assert_eq!(MemberRef::parse("s0_sun"), None);
        assert_eq!(MemberRef::parse("ring"), None);
        let text = COUPLED_TOML.replacen("member = \"s1_ring\"", "member = \"s1_rim\"", 1);
        let c = CouplingFile::parse(&text, "c.toml", Path::new(".")).unwrap();
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("c.toml") && e.contains("connection[0].member"),
            "{e}"
        );
        let text = COUPLED_TOML.replace(
            "housing_damping_ratio = 0.02",
            "housing_damping_ratio = 1.5",
        );
        let c = CouplingFile::parse(&text, "c.toml", Path::new(".")).unwrap();
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("housing_damping_ratio") && e.contains("[0, 1)"),
            "{e}"
        );
        let text = COUPLED_TOML.replacen("radial_stiffness = 1.0e9", "radial_stiffness = -1.0", 1);
        let c = CouplingFile::parse(&text, "c.toml", Path::new(".")).unwrap();
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("connection[0].radial_stiffness") && e.contains("N/m"),
            "{e}"
        );
        let e = CouplingFile::parse(
            &format!("{COUPLED_TOML}\nbogus = 1\n"),
            "c.toml",
            Path::new("."),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("c.toml") && e.contains("bogus"), "{e}");
        let text = COUPLED_TOML.replace("scenarios/reducer.toml", "nowhere/reducer.toml");
        let c = CouplingFile::parse(&text, "c.toml", Path::new(".")).unwrap();
        let e = c.planetary_file().unwrap_err().to_string();
        assert!(
            e.contains("planetary = \"nowhere/reducer.toml\": no such file"),
            "{e}"
        );
    }
}
