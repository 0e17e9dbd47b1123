//! Mechanism files: any gear-driven mechanism as bodies, elements, loads and
//! outputs in TOML (`geardyn mechanism modes|time|sweep --params FILE`).
//! Tutorial and field reference: `docs/mechanisms.md`.
//!
//! ```text
//! [mechanism]   name, reference_speed_rpm, [mechanism.frame] (rotating carrier frame)
//! [[body]]      name, dofs, mass_kg, polar_inertia_kgm2, diametral_inertia_kgm2, position_mm, fixed
//! [[element]]   type = "gear-mesh" | "rack-pinion" | "bearing" | "shaft" | "speed-drive"
//!                      | "torque-drive" | "friction" | "lever"
//! [[load]]      body, dof, force_n | torque_nm, amplitude, frequency_hz, phase_deg | table
//! [[output]]    name, element + quantity  |  body + dof + quantity
//! [solver] [run] [modes] [sweep]
//! ```
//! Units are SI unless the field name says otherwise (`_mm`, `_um`, `_deg`,
//! `_rpm`, `_hz`, `_mrad`). Every field is checked; errors name the file, the
//! dotted field path (`element[2].backlash_um`), the unit and the valid range.
//! Unknown fields are rejected.
use super::solver::SolverSection;
use super::Checker;
use crate::element::{
    AppliedLoad, Bearing, BearingLaw, CoulombFriction, DriveFrame, FrictionContact, GearMesh,
    GearSide, Lever, LeverArm, MeshError, MeshGeometry, MeshKind, MeshLaw, MeshStiffness,
    RackPinion, Regularisation, SpeedDrive, TorqueDrive, TorsionalShaft,
};
use crate::model::mechanism::{Mechanism, MeshRecord};
use crate::system::assembly::{
    AssemblyBuilder, Axis, Body, BodyId, Coupling, DofSet, OutputSpec, PhaseSource, RotatingFrame,
    TimeLaw,
};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The worked examples (`geardyn example mechanism-<name>`).
pub const EXAMPLES: [(&str, &str); 3] = [
    ("gearbox", GEARBOX_TOML),
    ("rack-pinion", RACK_PINION_TOML),
    ("planetary", PLANETARY_TOML),
];
/// Two-stage parallel-axis helical gearbox on bearings.
pub const GEARBOX_TOML: &str = include_str!("../../../../scenarios/mechanism-gearbox.toml");
/// Rack and pinion with backlash.
pub const RACK_PINION_TOML: &str = include_str!("../../../../scenarios/mechanism-rack-pinion.toml");
/// Single planetary stage with four planets.
pub const PLANETARY_TOML: &str = include_str!("../../../../scenarios/mechanism-planetary.toml");

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismFile {
    /// `[mechanism]`.
    pub mechanism: MechanismSection,
    /// `[[body]]`.
    pub body: Vec<BodyFile>,
    /// `[[element]]`.
    #[serde(default)]
    pub element: Vec<ElementFile>,
    /// `[[load]]`.
    #[serde(default)]
    pub load: Vec<LoadFile>,
    /// `[[output]]`.
    #[serde(default)]
    pub output: Vec<OutputFile>,
    /// `[solver]` (time and sweep).
    pub solver: Option<SolverSection>,
    /// `[run]` (time).
    pub run: Option<RunSection>,
    /// `[modes]`.
    #[serde(default)]
    pub modes: ModesSection,
    /// `[sweep]`.
    pub sweep: Option<SweepSection>,
}

/// `[mechanism]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismSection {
    /// A label.
    pub name: String,
    /// Nominal speed of the reference (driven) body [rpm], finite; mesh
    /// frequencies follow from it through the kinematics.
    pub reference_speed_rpm: f64,
    /// The body whose nominal speed is the reference speed (default: the body
    /// of the first speed-drive, else the first body with `rz`).
    pub reference_body: Option<String>,
    /// Bodies measured in a rotating carrier frame (gyroscopic terms).
    pub frame: Option<FrameFile>,
}

/// `[mechanism.frame]`: translations of `bodies` measured in the frame of `carrier`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameFile {
    /// The body whose nominal rotation the frame follows.
    pub carrier: String,
    /// Bodies in the frame (default: every body with `x` and `y`).
    #[serde(default)]
    pub bodies: Vec<String>,
}

/// Coordinates of a body: a preset name or a list of axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum DofsFile {
    /// `"torsional"`, `"planar"` or `"spatial"`.
    Preset(String),
    /// Axes, e.g. `["x"]` or `["x", "y", "z", "rz"]`.
    Axes(Vec<String>),
}

/// `[[body]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// Unique name.
    pub name: String,
    /// Coordinates.
    pub dofs: DofsFile,
    /// Mass [kg] (translations), `> 0` when a translation is free.
    #[serde(default)]
    pub mass_kg: f64,
    /// Polar inertia about z [kg·m²], `> 0` when `rz` is free.
    #[serde(default)]
    pub polar_inertia_kgm2: f64,
    /// Diametral inertia about x and y [kg·m²], `> 0` when a tilt is free.
    #[serde(default)]
    pub diametral_inertia_kgm2: f64,
    /// Centre in the frame of the translations [mm] (mesh directions).
    #[serde(default)]
    pub position_mm: [f64; 2],
    /// Axes tied to ground.
    #[serde(default)]
    pub fixed: Vec<String>,
    /// Nominal speed over the reference speed [-] (default: from the kinematics).
    pub speed_ratio: Option<f64>,
}

/// One gear of a mesh in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearFile {
    /// Body carrying the gear.
    pub body: String,
    /// Teeth, `≥ 5`.
    pub teeth: u32,
    /// Axial position of the mid-face on the body [mm].
    #[serde(default)]
    pub axial_position_mm: f64,
}

/// Variation shape of the mesh stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeFile {
    /// `k_m (1 + κ cos ψ)`.
    #[default]
    Harmonic,
    /// Rectangular wave of contact ratio `ε`, peak-to-peak `2 κ k_m`.
    Rectangular,
}

/// The contact law fields shared by gear meshes and rack–pinions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactFile {
    /// Mean mesh stiffness along the contact normal `k_m` [N/m], `> 0`.
    pub stiffness_n_per_m: f64,
    /// Variation `κ = k_a / k_m` [-], in `[0, 0.99]`.
    #[serde(default)]
    pub stiffness_variation: f64,
    /// `harmonic` or `rectangular`.
    #[serde(default)]
    pub stiffness_shape: ShapeFile,
    /// Contact ratio for the rectangular shape [-], in `[1, 2)`.
    #[serde(default = "default_contact_ratio")]
    pub contact_ratio: f64,
    /// Damping ratio `ζ` of the mesh on its own modal mass [-], in `[0, 1]`.
    #[serde(default)]
    pub damping_ratio: f64,
    /// Half backlash `b` [µm], `≥ 0`.
    #[serde(default)]
    pub backlash_um: f64,
    /// Damping only while in contact (seed 000 Eq. 5).
    #[serde(default)]
    pub switching_damping: bool,
    /// Transmission error amplitude on the mesh phase [µm], `≥ 0`.
    #[serde(default)]
    pub error_um: f64,
    /// Its phase [deg].
    #[serde(default)]
    pub error_phase_deg: f64,
    /// Mesh phase offset `φ_i` [deg].
    #[serde(default)]
    pub phase_deg: f64,
}

fn default_contact_ratio() -> f64 {
    1.6
}

/// Mesh kind in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKindFile {
    /// Two external gears.
    External,
    /// `gear_1` is the ring (internal gear).
    Internal,
}

/// `[[element]]`, tagged by `type`.
///
/// Read by a hand-written `Deserialize` (module `element_de`) rather than
/// serde's internally tagged enum, which buffers the table and reports a type
/// error without its key: every rejection names the dotted field
/// (`element[2].stiffness_n_per_m`). The defaults below are those of the
/// reader's per-type tables.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum ElementFile {
    /// Gear mesh (spur or helical, external or internal).
    GearMesh {
        /// Unique name.
        name: String,
        /// `external` or `internal`.
        kind: MeshKindFile,
        /// Driving (or ring) gear.
        gear_1: GearFile,
        /// Driven (or planet) gear.
        gear_2: GearFile,
        /// Normal module [mm], `> 0`.
        module_mm: f64,
        /// Normal pressure angle [deg], in `(0, 45)`.
        pressure_angle_deg: f64,
        /// Helix angle at the pitch circle [deg], in `(−45, 45)`; sign: hand.
        helix_angle_deg: f64,
        /// Direction from gear 1's centre to gear 2's [deg] (default: from the positions).
        centre_angle_deg: Option<f64>,
        /// Body whose rotation the mesh's centre line follows (a planet carrier).
        carrier: Option<String>,
        /// The contact law.
        #[serde(flatten)]
        contact: ContactFile,
    },
    /// Rack and pinion (spur).
    RackPinion {
        /// Unique name.
        name: String,
        /// Pinion body.
        pinion: String,
        /// Pinion teeth, `≥ 5`.
        pinion_teeth: u32,
        /// Rack body (its `x` is the travel along the rack).
        rack: String,
        /// Module [mm], `> 0`.
        module_mm: f64,
        /// Pressure angle [deg], in `(0, 45)`.
        pressure_angle_deg: f64,
        /// Direction from the pinion centre to the rack pitch line [deg].
        centre_angle_deg: f64,
        /// The contact law.
        #[serde(flatten)]
        contact: ContactFile,
    },
    /// Bearing of a body on ground or on another body.
    Bearing {
        /// Unique name.
        name: String,
        /// Supported body.
        body: String,
        /// Supporting body (default: ground).
        on: Option<String>,
        /// Radial stiffness `k_x = k_y` [N/m] (or give `stiffness_x_n_per_m`, `stiffness_y_n_per_m`).
        radial_stiffness_n_per_m: f64,
        /// `k_x` [N/m] (anisotropic; overrides the radial value).
        stiffness_x_n_per_m: Option<f64>,
        /// `k_y` [N/m].
        stiffness_y_n_per_m: Option<f64>,
        /// Axial stiffness `k_z` [N/m].
        axial_stiffness_n_per_m: f64,
        /// Tilt stiffness `k_rx = k_ry` [N·m/rad].
        tilt_stiffness_nm_per_rad: f64,
        /// Radial damping [N·s/m].
        radial_damping_n_s_per_m: f64,
        /// Axial damping [N·s/m].
        axial_damping_n_s_per_m: f64,
        /// Tilt damping [N·m·s/rad].
        tilt_damping_nm_s_per_rad: f64,
    },
    /// Torsional shaft or coupling (with clearance).
    Shaft {
        /// Unique name.
        name: String,
        /// First body.
        body_1: String,
        /// Second body (default: ground).
        body_2: Option<String>,
        /// Stiffness [N·m/rad], `≥ 0`.
        stiffness_nm_per_rad: f64,
        /// Damping [N·m·s/rad], `≥ 0`.
        damping_nm_s_per_rad: f64,
        /// Half clearance [mrad], `≥ 0`.
        clearance_mrad: f64,
    },
    /// Speed-controlled drive: the body held on its nominal motion by a coupling.
    SpeedDrive {
        /// Unique name.
        name: String,
        /// Driven body.
        body: String,
        /// Coupling stiffness [N·m/rad], `≥ 0`.
        stiffness_nm_per_rad: f64,
        /// Coupling damping [N·m·s/rad], `≥ 0`.
        damping_nm_s_per_rad: f64,
    },
    /// Torque-controlled drive.
    TorqueDrive {
        /// Unique name.
        name: String,
        /// Driven body.
        body: String,
        /// Torque [N·m], finite.
        torque_nm: f64,
        /// Torque–speed slope [N·m·s/rad], `≥ 0`.
        slope_nm_s_per_rad: f64,
    },
    /// Coulomb drag on a body's rotation.
    Friction {
        /// Unique name.
        name: String,
        /// Body.
        body: String,
        /// Sliding friction torque `μ N r` [N·m], `≥ 0`.
        torque_nm: f64,
        /// Regularisation width [rad/s], `> 0`.
        velocity_width_rad_per_s: f64,
    },
    /// Lever between two rotations with constant arms.
    Lever {
        /// Unique name.
        name: String,
        /// First body.
        body_1: String,
        /// Second body.
        body_2: String,
        /// Arm on body 1 [mm].
        arm_1_mm: f64,
        /// Arm on body 2 [mm].
        arm_2_mm: f64,
        /// Contact stiffness [N/m], `≥ 0`.
        stiffness_n_per_m: f64,
        /// Contact damping [N·s/m], `≥ 0`.
        damping_n_s_per_m: f64,
    },
}

fn minus_ninety() -> f64 {
    -90.0
}

/// Reading `[[element]]` tables with every error at its dotted key.
///
/// serde's internally tagged enums (and `flatten`) buffer a table before
/// reading it, so `serde_path_to_error` sees no keys inside it and a type
/// error reads `invalid type: string, expected f64` without the field. Here
/// the table is taken as a TOML value, its `type` picks one of the per-type
/// tables below (the schema: fields, types and defaults), the contact-law keys
/// of a gear mesh or rack are split off into a [`ContactFile`], and each part
/// is read with the path tracked. Errors start with `.key.path: ` (a path
/// below the element); [`super::load::from_document`] joins it to the
/// element's own path (`element[2]` + `.stiffness_n_per_m`).
mod element_de {
    use super::{minus_ninety, ContactFile, ElementFile, GearFile, MeshKindFile};
    use serde::de::{self, Deserializer, Visitor};
    use serde::Deserialize;

    /// The `type` values, in the order of [`ElementFile`]'s variants.
    pub(super) const TYPES: [&str; 8] = [
        "gear-mesh",
        "rack-pinion",
        "bearing",
        "shaft",
        "speed-drive",
        "torque-drive",
        "friction",
        "lever",
    ];

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct GearMesh {
        name: String,
        kind: MeshKindFile,
        gear_1: GearFile,
        gear_2: GearFile,
        module_mm: f64,
        pressure_angle_deg: f64,
        #[serde(default)]
        helix_angle_deg: f64,
        centre_angle_deg: Option<f64>,
        carrier: Option<String>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct RackPinion {
        name: String,
        pinion: String,
        pinion_teeth: u32,
        rack: String,
        module_mm: f64,
        pressure_angle_deg: f64,
        #[serde(default = "minus_ninety")]
        centre_angle_deg: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Bearing {
        name: String,
        body: String,
        on: Option<String>,
        #[serde(default)]
        radial_stiffness_n_per_m: f64,
        stiffness_x_n_per_m: Option<f64>,
        stiffness_y_n_per_m: Option<f64>,
        #[serde(default)]
        axial_stiffness_n_per_m: f64,
        #[serde(default)]
        tilt_stiffness_nm_per_rad: f64,
        #[serde(default)]
        radial_damping_n_s_per_m: f64,
        #[serde(default)]
        axial_damping_n_s_per_m: f64,
        #[serde(default)]
        tilt_damping_nm_s_per_rad: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Shaft {
        name: String,
        body_1: String,
        body_2: Option<String>,
        stiffness_nm_per_rad: f64,
        #[serde(default)]
        damping_nm_s_per_rad: f64,
        #[serde(default)]
        clearance_mrad: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SpeedDrive {
        name: String,
        body: String,
        stiffness_nm_per_rad: f64,
        #[serde(default)]
        damping_nm_s_per_rad: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct TorqueDrive {
        name: String,
        body: String,
        torque_nm: f64,
        #[serde(default)]
        slope_nm_s_per_rad: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Friction {
        name: String,
        body: String,
        torque_nm: f64,
        velocity_width_rad_per_s: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Lever {
        name: String,
        body_1: String,
        body_2: String,
        arm_1_mm: f64,
        arm_2_mm: f64,
        stiffness_n_per_m: f64,
        #[serde(default)]
        damping_n_s_per_m: f64,
    }

    /// The field names of a struct's derived `Deserialize` (asked of it
    /// through a deserializer that only records them).
    pub(super) fn fields_of<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
        struct Probe<'a>(&'a mut &'static [&'static str]);
        impl<'de> Deserializer<'de> for Probe<'_> {
            type Error = de::value::Error;
            fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
                Err(de::Error::custom("not a struct"))
            }
            fn deserialize_struct<V: Visitor<'de>>(
                self,
                _: &'static str,
                fields: &'static [&'static str],
                _: V,
            ) -> Result<V::Value, Self::Error> {
                *self.0 = fields;
                Err(de::Error::custom("fields recorded"))
            }
            serde::forward_to_deserialize_any! {
                bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
                bytes byte_buf option unit unit_struct newtype_struct seq tuple
                tuple_struct map enum identifier ignored_any
            }
        }
        let mut fields: &'static [&'static str] = &[];
        let _ = T::deserialize(Probe(&mut fields));
        fields
    }

    /// `T` from a table, the error prefixed by its path below the element
    /// (`.gear_1.teeth: invalid type: …`).
    fn part<T: de::DeserializeOwned>(table: toml::Table) -> Result<T, String> {
        serde_path_to_error::deserialize(table).map_err(|e| {
            let path = e.path().to_string();
            let message = e.into_inner().message().replace('\n', " ");
            if path.is_empty() || path == "." {
                message
            } else {
                format!(".{path}: {message}")
            }
        })
    }

    fn quoted(names: impl IntoIterator<Item = &'static str>) -> String {
        names
            .into_iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Takes the contact-law keys of a gear mesh or rack (the fields of
    /// [`ContactFile`]) out of `table`, after checking that every key is
    /// either one of them or one of the element's `own` fields. The
    /// element's own fields are then read first, the contact law's second.
    fn split_contact(
        table: &mut toml::Table,
        own: &'static [&'static str],
    ) -> Result<toml::Table, String> {
        let law = fields_of::<ContactFile>();
        if let Some(k) = table
            .keys()
            .find(|k| !own.contains(&k.as_str()) && !law.contains(&k.as_str()))
        {
            return Err(format!(
                "unknown field `{k}`, expected one of `type`, {}",
                quoted(own.iter().chain(law).copied())
            ));
        }
        let (law_keys, own_keys): (toml::Table, toml::Table) = std::mem::take(table)
            .into_iter()
            .partition(|(k, _)| law.contains(&k.as_str()));
        *table = own_keys;
        Ok(law_keys)
    }

    /// One `[[element]]` table (see the module's doc).
    pub(super) fn element(value: toml::Value) -> Result<ElementFile, String> {
        let mut table = match value {
            toml::Value::Table(t) => t,
            other => {
                return Err(format!(
                    "invalid type: {}, expected a table with `type` = one of {}",
                    other.type_str(),
                    quoted(TYPES)
                ))
            }
        };
        let kind = match table.remove("type") {
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(format!(
                    ".type: invalid type: {}, expected a string: one of {}",
                    other.type_str(),
                    quoted(TYPES)
                ))
            }
            None => return Err(format!(".type: missing: one of {}", quoted(TYPES))),
        };
        Ok(match kind.as_str() {
            "gear-mesh" => {
                let law = split_contact(&mut table, fields_of::<GearMesh>())?;
                let g: GearMesh = part(table)?;
                ElementFile::GearMesh {
                    name: g.name,
                    kind: g.kind,
                    gear_1: g.gear_1,
                    gear_2: g.gear_2,
                    module_mm: g.module_mm,
                    pressure_angle_deg: g.pressure_angle_deg,
                    helix_angle_deg: g.helix_angle_deg,
                    centre_angle_deg: g.centre_angle_deg,
                    carrier: g.carrier,
                    contact: part(law)?,
                }
            }
            "rack-pinion" => {
                let law = split_contact(&mut table, fields_of::<RackPinion>())?;
                let r: RackPinion = part(table)?;
                ElementFile::RackPinion {
                    name: r.name,
                    pinion: r.pinion,
                    pinion_teeth: r.pinion_teeth,
                    rack: r.rack,
                    module_mm: r.module_mm,
                    pressure_angle_deg: r.pressure_angle_deg,
                    centre_angle_deg: r.centre_angle_deg,
                    contact: part(law)?,
                }
            }
            "bearing" => {
                let b: Bearing = part(table)?;
                ElementFile::Bearing {
                    name: b.name,
                    body: b.body,
                    on: b.on,
                    radial_stiffness_n_per_m: b.radial_stiffness_n_per_m,
                    stiffness_x_n_per_m: b.stiffness_x_n_per_m,
                    stiffness_y_n_per_m: b.stiffness_y_n_per_m,
                    axial_stiffness_n_per_m: b.axial_stiffness_n_per_m,
                    tilt_stiffness_nm_per_rad: b.tilt_stiffness_nm_per_rad,
                    radial_damping_n_s_per_m: b.radial_damping_n_s_per_m,
                    axial_damping_n_s_per_m: b.axial_damping_n_s_per_m,
                    tilt_damping_nm_s_per_rad: b.tilt_damping_nm_s_per_rad,
                }
            }
            "shaft" => {
                let s: Shaft = part(table)?;
                ElementFile::Shaft {
                    name: s.name,
                    body_1: s.body_1,
                    body_2: s.body_2,
                    stiffness_nm_per_rad: s.stiffness_nm_per_rad,
                    damping_nm_s_per_rad: s.damping_nm_s_per_rad,
                    clearance_mrad: s.clearance_mrad,
                }
            }
            "speed-drive" => {
                let s: SpeedDrive = part(table)?;
                ElementFile::SpeedDrive {
                    name: s.name,
                    body: s.body,
                    stiffness_nm_per_rad: s.stiffness_nm_per_rad,
                    damping_nm_s_per_rad: s.damping_nm_s_per_rad,
                }
            }
            "torque-drive" => {
                let t: TorqueDrive = part(table)?;
                ElementFile::TorqueDrive {
                    name: t.name,
                    body: t.body,
                    torque_nm: t.torque_nm,
                    slope_nm_s_per_rad: t.slope_nm_s_per_rad,
                }
            }
            "friction" => {
                let f: Friction = part(table)?;
                ElementFile::Friction {
                    name: f.name,
                    body: f.body,
                    torque_nm: f.torque_nm,
                    velocity_width_rad_per_s: f.velocity_width_rad_per_s,
                }
            }
            "lever" => {
                let l: Lever = part(table)?;
                ElementFile::Lever {
                    name: l.name,
                    body_1: l.body_1,
                    body_2: l.body_2,
                    arm_1_mm: l.arm_1_mm,
                    arm_2_mm: l.arm_2_mm,
                    stiffness_n_per_m: l.stiffness_n_per_m,
                    damping_n_s_per_m: l.damping_n_s_per_m,
                }
            }
            other => {
                return Err(format!(
                    ".type: unknown variant `{other}`, expected one of {}",
                    quoted(TYPES)
                ))
            }
        })
    }

    impl<'de> Deserialize<'de> for ElementFile {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            element(toml::Value::deserialize(d)?).map_err(de::Error::custom)
        }
    }
}

/// `[[load]]`: a force (translations) or torque (rotations) on one coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadFile {
    /// Unique name.
    pub name: String,
    /// Loaded body.
    pub body: String,
    /// Loaded axis (`x`, `y`, `z`, `rx`, `ry`, `rz`).
    pub dof: String,
    /// Mean torque [N·m] (rotations).
    pub torque_nm: Option<f64>,
    /// Mean force [N] (translations).
    pub force_n: Option<f64>,
    /// Harmonic amplitude [N or N·m], finite.
    #[serde(default)]
    pub amplitude: f64,
    /// Harmonic frequency [Hz], `≥ 0`, `> 0` when `amplitude ≠ 0`.
    #[serde(default)]
    pub frequency_hz: f64,
    /// Harmonic phase [deg].
    #[serde(default)]
    pub phase_deg: f64,
    /// Tabulated load: times [s] (replaces the harmonic law).
    pub table_times_s: Option<Vec<f64>>,
    /// Tabulated load: values [N or N·m].
    pub table_values: Option<Vec<f64>>,
    /// Repeat the table.
    #[serde(default)]
    pub table_periodic: bool,
}

/// `[[output]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Column name.
    pub name: String,
    /// Element whose channel is read.
    pub element: Option<String>,
    /// Body whose coordinate is read.
    pub body: Option<String>,
    /// Axis of the body.
    pub dof: Option<String>,
    /// Element channel (`force`, `deflection`, …) or `position`, `velocity`, `acceleration`.
    pub quantity: String,
}

/// `[run]`: the time response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Simulated time [s], `> 0`.
    pub duration_s: f64,
    /// Output sample rate [Hz], `> 0`.
    pub sample_rate_hz: f64,
    /// Start of the steady window for statistics [s], in `[0, duration_s)`.
    #[serde(default)]
    pub steady_from_s: f64,
    /// Start from the static equilibrium (`true`) or from rest at `q = 0`.
    #[serde(default = "yes")]
    pub from_static: bool,
}

fn yes() -> bool {
    true
}

/// Where `[modes]` linearises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum OperatingFile {
    /// Static equilibrium under the constant loads.
    #[default]
    Static,
    /// Reference configuration `q = 0`.
    Reference,
}

/// `[modes]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ModesSection {
    /// Operating point.
    #[serde(default)]
    pub operating_point: OperatingFile,
    /// Frame speeds for gyroscopic modes [rpm of the carrier] (needs `[mechanism.frame]`).
    #[serde(default)]
    pub frame_speeds_rpm: Vec<f64>,
    /// Upper end of the instability scan [rpm of the carrier] (0: no scan).
    #[serde(default)]
    pub instability_scan_rpm: f64,
}

/// What a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepParameter {
    /// The reference speed (every mesh frequency).
    Speed,
    /// The frequency of a harmonic load.
    LoadFrequency,
}

/// `[sweep]`: frequency response up and down with continuation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// `speed` or `load-frequency`.
    pub parameter: SweepParameter,
    /// First value [rpm or Hz], `> 0`.
    pub from: f64,
    /// Last value [rpm or Hz], `> from`.
    pub to: f64,
    /// Points per direction, `≥ 2`.
    pub points: usize,
    /// The harmonic load swept (`load-frequency`).
    pub load: Option<String>,
    /// The mesh whose period counts cycles and whose contact is watched (`speed`).
    pub mesh: Option<String>,
    /// Output measured (an `[[output]]` name).
    pub output: String,
    /// Excitation cycles discarded at each point, `≥ 0`.
    pub transient_cycles: usize,
    /// Excitation cycles measured at each point, `≥ 1`.
    pub measured_cycles: usize,
    /// RK4 steps per excitation cycle, `≥ 16`.
    pub steps_per_cycle: usize,
}

// Bounds far beyond any mechanism (issue 14), so that a finite value in the
// file cannot overflow in SI, stall an integrator or reach the eigensolver
// unnamed: every field is checked against one of these before a model is
// built. Ranges as `(lowest nonzero magnitude, highest)`.
/// Masses [kg]: 0 (no free translation) or in `[1e-9, 1e7]`.
const MASS: (f64, f64) = (1e-9, 1e7);
/// Inertias [kg·m²]: 0 (no free rotation) or in `[1e-15, 1e7]`.
const INERTIA: (f64, f64) = (1e-15, 1e7);
/// Linear and angular stiffnesses [N/m, N·m/rad]: `≤ 1e15`.
const STIFFNESS: f64 = 1e15;
/// Linear and angular damping [N·s/m, N·m·s/rad]: `≤ 1e12`.
const DAMPING: f64 = 1e12;
/// Positions, arms, modules [mm]: `|x| ≤ 1e6` (1 km).
const LENGTH_MM: f64 = 1e6;
/// Angles and phases [deg]: `|x| ≤ 3600`.
const ANGLE_DEG: f64 = 3600.0;
/// Forces and torques [N, N·m]: `|x| ≤ 1e9`.
const LOAD: f64 = 1e9;
/// Speeds [rpm]: `|x| ≤ 1e7`.
const SPEED_RPM: f64 = 1e7;
/// Frequencies [Hz]: `≤ 1e7`.
const FREQUENCY_HZ: f64 = 1e7;
/// Speed ratios [-]: `|x| ≤ 1e6`.
const RATIO: f64 = 1e6;
/// Teeth per gear: `≤ 10 000`.
const TEETH: u32 = 10_000;
/// Simulated time of `[run]` [s]: `≤ 1e6`.
const DURATION_S: f64 = 1e6;
/// Points per direction of a `[sweep]`: `≤ 100 000`.
const SWEEP_POINTS: usize = 100_000;
/// Transient and measured cycles per sweep point: `≤ 1e6` each.
const SWEEP_CYCLES: usize = 1_000_000;
/// Steps per cycle of a sweep: `≤ 1e6`.
const SWEEP_STEPS: usize = 1_000_000;
/// Modules [mm]: in `[0.01, 1000]` (a module of 1e-300 mm leaves the
/// pitch radii, and with them the kinematics, undetermined).
const MODULE_MM: (f64, f64) = (0.01, 1000.0);
/// Half clearances of shafts [mrad]: `≤ 1e4`.
const CLEARANCE_MRAD: f64 = 1e4;
/// Half backlash, error amplitude [µm]: `≤ 1e6` (1 m).
const LENGTH_UM: f64 = 1e6;

/// `value` is 0 or its magnitude in `range` (`(lo, hi)`), else an error naming the field.
fn zero_or_within(c: &mut Checker, field: &str, value: f64, unit: &str, range: (f64, f64)) {
    let (lo, hi) = range;
    c.require(
        value == 0.0 || (value >= lo && value <= hi),
        field,
        value,
        unit,
        &format!(
            "0 or in [{}, {}]",
            crate::error::show(lo),
            crate::error::show(hi)
        ),
    );
}

fn radians(x: f64) -> f64 {
    x * PI / 180.0
}

/// rpm → rad/s.
pub fn rpm(x: f64) -> f64 {
    x * PI / 30.0
}

impl MechanismFile {
    /// Parses TOML; errors name the file, line, column and field, and for an
    /// entry of `[[body]]`, `[[element]]`, `[[load]]` or `[[output]]` its index
    /// and the line of its header.
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        let doc = super::load::parse_document(text, file)?;
        Self::from_document(doc, file).map_err(|e| match e {
            Error::Scenario { file, message } => Error::Scenario {
                message: match entry_line(text, &message) {
                    Some(line) => format!("line {line}: {message}"),
                    None => message,
                },
                file,
            },
            other => other,
        })
    }

    /// Reads a parsed document (labelled `file` in errors): every table of
    /// the gearbox example must be a table here too
    /// ([`super::load::check_tables`]), then the schema, every error at its
    /// dotted path (`element[2].stiffness_n_per_m`).
    pub fn from_document(doc: toml::Table, file: &str) -> Result<Self> {
        let template = super::load::parse_document(GEARBOX_TOML, "built-in defaults")?;
        super::load::check_tables(&template, &doc, file)?;
        super::load::from_document(doc, file)
    }

    /// The worked example `name` (`gearbox`, `rack-pinion`, `planetary`).
    pub fn example(name: &str) -> Option<Self> {
        let (_, text) = EXAMPLES.iter().find(|(n, _)| *n == name)?;
        Self::parse(text, &format!("mechanism-{name}.toml")).ok()
    }

    fn body_index(&self, name: &str, field: &str) -> Result<usize> {
        self.body
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| {
                Error::mechanism(format!(
                    "{field} = {name:?}: no [[body]] of that name (bodies: {})",
                    self.body
                        .iter()
                        .map(|b| b.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }

    /// Builds the mechanism at the file's reference speed.
    pub fn build(&self) -> Result<Mechanism> {
        self.build_with(self.mechanism.reference_speed_rpm, None)
    }

    /// Builds the mechanism at reference speed `speed_rpm` [rpm], with the
    /// harmonic load `frequency.0` at `frequency.1` [Hz] when given.
    pub fn build_with(&self, speed_rpm: f64, frequency: Option<(&str, f64)>) -> Result<Mechanism> {
        let mut c = Checker::new();
        c.within(
            "mechanism.reference_speed_rpm",
            speed_rpm,
            "rpm",
            -SPEED_RPM,
            SPEED_RPM,
        )
        .require(
            !self.body.is_empty(),
            "body",
            0.0,
            "",
            ">= 1 [[body]] table",
        );
        for (i, b) in self.body.iter().enumerate() {
            let f = |n: &str| format!("body[{i}].{n}");
            zero_or_within(&mut c, &f("mass_kg"), b.mass_kg, "kg", MASS);
            zero_or_within(
                &mut c,
                &f("polar_inertia_kgm2"),
                b.polar_inertia_kgm2,
                "kg·m²",
                INERTIA,
            );
            zero_or_within(
                &mut c,
                &f("diametral_inertia_kgm2"),
                b.diametral_inertia_kgm2,
                "kg·m²",
                INERTIA,
            );
            for k in 0..2 {
                c.within(
                    &f(&format!("position_mm[{k}]")),
                    b.position_mm[k],
                    "mm",
                    -LENGTH_MM,
                    LENGTH_MM,
                );
            }
            if let Some(r) = b.speed_ratio {
                c.within(&f("speed_ratio"), r, "", -RATIO, RATIO);
            }
        }
        c.finish()?;
        // Bodies.
        let mut builder = AssemblyBuilder::new();
        let ids = self.add_bodies(&mut builder)?;
        // The elements' values and references are checked before the
        // kinematics, whose error would hide theirs (a NaN module or a
        // missing body leaves a speed undetermined): a first pass builds
        // every element on a scratch assembly at zero speeds, and its error
        // is the one reported when the kinematics fail.
        let checked = {
            let mut scratch = AssemblyBuilder::new();
            let ids = self.add_bodies(&mut scratch)?;
            scratch.set_reference(TimeLaw::constant_speed(rpm(speed_rpm)))?;
            let still = crate::model::mechanism::Kinematics {
                ratios: vec![0.0; self.body.len()],
                reference: 0,
            };
            let mut records = Vec::new();
            self.element.iter().enumerate().try_for_each(|(i, e)| {
                self.add_element(&mut scratch, &ids, &still, i, e, &mut records)
            })
        };
        let kin = match crate::model::mechanism::kinematics(self) {
            Ok(k) => k,
            Err(e) => return Err(checked.err().unwrap_or(e)),
        };
        let reference_speed = rpm(speed_rpm);
        builder.set_reference(TimeLaw::constant_speed(reference_speed))?;
        // Elements.
        let mut meshes = Vec::new();
        for (i, e) in self.element.iter().enumerate() {
            self.add_element(&mut builder, &ids, &kin, i, e, &mut meshes)?;
        }
        // Loads.
        for (i, l) in self.load.iter().enumerate() {
            let f = |n: &str| format!("load[{i}].{n}");
            let b = self.body_index(&l.body, &f("body"))?;
            let ax = axis(&l.dof, &f("dof"))?;
            let dof = builder
                .dof(ids[b], ax)
                .map_err(|e| Error::mechanism(format!("{}: {e}", f("dof"))))?;
            let (mean, name) = match (ax.is_translation(), l.force_n, l.torque_nm) {
                (true, Some(v), None) => (v, "force_n"),
                (false, None, Some(v)) => (v, "torque_nm"),
                (true, _, _) => {
                    return Err(Error::mechanism(format!(
                        "{}: a load on translation {} needs force_n (and no torque_nm)",
                        f("force_n"),
                        l.dof
                    )))
                }
                (false, _, _) => {
                    return Err(Error::mechanism(format!(
                        "{}: a load on rotation {} needs torque_nm (and no force_n)",
                        f("torque_nm"),
                        l.dof
                    )))
                }
            };
            let unit = if ax.is_translation() { "N" } else { "N·m" };
            let freq = match frequency {
                Some((n, hz)) if n == l.name => hz,
                _ => l.frequency_hz,
            };
            let mut c = Checker::new();
            for (k, v) in l.table_values.iter().flatten().enumerate() {
                c.within(&f(&format!("table_values[{k}]")), *v, unit, -LOAD, LOAD);
            }
            c.within(&f(name), mean, unit, -LOAD, LOAD)
                .within(&f("amplitude"), l.amplitude, unit, -LOAD, LOAD)
                .within(&f("frequency_hz"), freq, "Hz", 0.0, FREQUENCY_HZ)
                .require(
                    l.amplitude == 0.0 || freq > 0.0,
                    &f("frequency_hz"),
                    freq,
                    "Hz",
                    "> 0 when amplitude is not 0",
                )
                .within(&f("phase_deg"), l.phase_deg, "deg", -ANGLE_DEG, ANGLE_DEG)
                .finish()?;
            let law = match (&l.table_times_s, &l.table_values) {
                (Some(t), Some(v)) => TimeLaw::Tabulated {
                    times: t.clone(),
                    values: v.iter().map(|x| x + mean).collect(),
                    periodic: l.table_periodic,
                },
                (None, None) if l.amplitude == 0.0 => TimeLaw::Constant(mean),
                (None, None) => TimeLaw::Harmonic {
                    offset: mean,
                    amplitude: l.amplitude,
                    frequency_hz: freq,
                    phase: radians(l.phase_deg),
                },
                _ => {
                    return Err(Error::mechanism(format!(
                        "{}: give both table_times_s and table_values, or neither",
                        f("table_values")
                    )))
                }
            };
            law.validate(&format!("load[{i}]"))?;
            builder
                .add_element(&l.name, AppliedLoad::new(dof, law)?)
                .map_err(|e| Error::mechanism(format!("load[{i}]: {e}")))?;
        }
        // Outputs.
        for (i, o) in self.output.iter().enumerate() {
            let f = |n: &str| format!("output[{i}].{n}");
            let spec = match (&o.element, &o.body) {
                (Some(e), None) => {
                    let id = builder.element_id(e).ok_or_else(|| {
                        Error::mechanism(format!(
                            "{} = {e:?}: no [[element]] or [[load]] of that name",
                            f("element")
                        ))
                    })?;
                    builder
                        .element_output(id, &o.quantity)
                        .map_err(|e| Error::mechanism(format!("{}: {e}", f("quantity"))))?
                }
                (None, Some(b)) => {
                    let bi = self.body_index(b, &f("body"))?;
                    let a = axis(o.dof.as_deref().unwrap_or("rz"), &f("dof"))?;
                    let d = builder
                        .dof(ids[bi], a)
                        .map_err(|e| Error::mechanism(format!("{}: {e}", f("dof"))))?;
                    match o.quantity.as_str() {
                        "position" => OutputSpec::Position(d),
                        "velocity" => OutputSpec::Velocity(d),
                        "acceleration" => OutputSpec::Acceleration(d),
                        q => {
                            return Err(Error::mechanism(format!(
                                "{} = {q:?}: must be position, velocity or acceleration",
                                f("quantity")
                            )))
                        }
                    }
                }
                _ => {
                    return Err(Error::mechanism(format!(
                        "output[{i}]: give either element (with quantity) or body and dof (with quantity)"
                    )))
                }
            };
            builder
                .add_output(&o.name, spec)
                .map_err(|e| Error::mechanism(format!("output[{i}]: {e}")))?;
        }
        // Rotating frame.
        let mut frame_rate = 0.0;
        if let Some(fr) = &self.mechanism.frame {
            let carrier = self.body_index(&fr.carrier, "mechanism.frame.carrier")?;
            frame_rate = kin.ratios[carrier];
            let bodies: Vec<BodyId> = if fr.bodies.is_empty() {
                ids.iter()
                    .zip(&self.body)
                    .filter(|(_, b)| match &b.dofs {
                        DofsFile::Preset(p) => p == "planar" || p == "spatial",
                        DofsFile::Axes(a) => {
                            a.iter().any(|x| x == "x") && a.iter().any(|x| x == "y")
                        }
                    })
                    .map(|(id, _)| *id)
                    .collect()
            } else {
                fr.bodies
                    .iter()
                    .map(|n| self.body_index(n, "mechanism.frame.bodies").map(|i| ids[i]))
                    .collect::<Result<_>>()?
            };
            builder.set_rotating_frame(RotatingFrame {
                reference_rate: frame_rate,
                bodies,
            })?;
        }
        let assembly = builder.build()?;
        Ok(Mechanism {
            name: self.mechanism.name.clone(),
            assembly,
            reference_speed,
            speed_ratios: self
                .body
                .iter()
                .zip(&kin.ratios)
                .map(|(b, r)| (b.name.clone(), *r))
                .collect(),
            meshes,
            frame_rate,
        })
    }

    /// Adds every `[[body]]` to `builder`; their ids in file order.
    fn add_bodies(&self, builder: &mut AssemblyBuilder) -> Result<Vec<BodyId>> {
        let mut ids = Vec::new();
        for (i, b) in self.body.iter().enumerate() {
            let f = |n: &str| format!("body[{i}].{n}");
            let dofs = match &b.dofs {
                DofsFile::Preset(p) => match p.as_str() {
                    "torsional" => DofSet::TORSIONAL,
                    "planar" => DofSet::PLANAR,
                    "spatial" => DofSet::SPATIAL,
                    other => {
                        return Err(Error::mechanism(format!(
                            "{} = {other:?}: must be \"torsional\", \"planar\", \"spatial\" or a list of axes",
                            f("dofs")
                        )))
                    }
                },
                DofsFile::Axes(list) => {
                    let axes = list
                        .iter()
                        .map(|a| axis(a, &f("dofs")))
                        .collect::<Result<Vec<_>>>()?;
                    DofSet::of(&axes)
                }
            };
            let mut body = Body::new(&b.name, dofs)
                .with_mass(b.mass_kg)
                .with_inertia(b.polar_inertia_kgm2, b.diametral_inertia_kgm2);
            for a in &b.fixed {
                let ax = axis(a, &f("fixed"))?;
                if !dofs.contains(ax) {
                    return Err(Error::mechanism(format!(
                        "{} = {a:?}: the body has no such coordinate",
                        f("fixed")
                    )));
                }
                body = body.fixed(ax);
            }
            // Every free coordinate has its inertia (named as in the file).
            for ax in Axis::ALL {
                if !dofs.contains(ax) || b.fixed.iter().any(|x| x == ax.name()) {
                    continue;
                }
                let (field, value, unit) = match ax {
                    Axis::X | Axis::Y | Axis::Z => ("mass_kg", b.mass_kg, "kg"),
                    Axis::RotZ => ("polar_inertia_kgm2", b.polar_inertia_kgm2, "kg·m²"),
                    _ => ("diametral_inertia_kgm2", b.diametral_inertia_kgm2, "kg·m²"),
                };
                if !(value > 0.0) {
                    return Err(Error::out_of_range(
                        &f(field),
                        value,
                        unit,
                        &format!("> 0: the body's {} is free", ax.name()),
                    ));
                }
            }
            let id = builder
                .add_body(body)
                .map_err(|e| Error::mechanism(format!("body[{i}] ({}): {e}", b.name)))?;
            ids.push(id);
        }
        Ok(ids)
    }

    #[allow(clippy::too_many_arguments)]
    fn add_element(
        &self,
        builder: &mut AssemblyBuilder,
        ids: &[BodyId],
        kin: &crate::model::mechanism::Kinematics,
        i: usize,
        e: &ElementFile,
        meshes: &mut Vec<MeshRecord>,
    ) -> Result<()> {
        let f = |n: &str| format!("element[{i}].{n}");
        let body = |name: &str, field: &str| -> Result<(usize, BodyId)> {
            let k = self.body_index(name, &f(field))?;
            Ok((k, ids[k]))
        };
        let rotation = |b: &AssemblyBuilder, id: BodyId, field: &str| {
            b.dof(id, Axis::RotZ)
                .map_err(|err| Error::mechanism(format!("{}: {err}", f(field))))
        };
        let add = |b: &mut AssemblyBuilder,
                   name: &str,
                   element: Result<Box<dyn crate::element::ForceElement>>|
         -> Result<()> {
            let element =
                element.map_err(|err| Error::mechanism(format!("element[{i}] ({name}): {err}")))?;
            b.add_shared_element(name, std::sync::Arc::from(element))
                .map(|_| ())
                .map_err(|err| Error::mechanism(format!("element[{i}] ({name}): {err}")))
        };
        match e {
            ElementFile::GearMesh {
                name,
                kind,
                gear_1,
                gear_2,
                module_mm,
                pressure_angle_deg,
                helix_angle_deg,
                centre_angle_deg,
                carrier,
                contact,
            } => {
                Checker::new()
                    .require(
                        *module_mm >= MODULE_MM.0 && *module_mm <= MODULE_MM.1,
                        &f("module_mm"),
                        *module_mm,
                        "mm",
                        "in [0.01, 1000]",
                    )
                    .require(
                        *pressure_angle_deg > 0.0 && *pressure_angle_deg < 45.0,
                        &f("pressure_angle_deg"),
                        *pressure_angle_deg,
                        "deg",
                        "in (0, 45)",
                    )
                    .within(
                        &f("centre_angle_deg"),
                        centre_angle_deg.unwrap_or(0.0),
                        "deg",
                        -ANGLE_DEG,
                        ANGLE_DEG,
                    )
                    .require(
                        helix_angle_deg.abs() < 45.0,
                        &f("helix_angle_deg"),
                        *helix_angle_deg,
                        "deg",
                        "in (-45, 45)",
                    )
                    .require(
                        gear_1.teeth >= 5 && gear_1.teeth <= TEETH,
                        &f("gear_1.teeth"),
                        gear_1.teeth as f64,
                        "",
                        "in [5, 10000]",
                    )
                    .require(
                        gear_2.teeth >= 5 && gear_2.teeth <= TEETH,
                        &f("gear_2.teeth"),
                        gear_2.teeth as f64,
                        "",
                        "in [5, 10000]",
                    )
                    .require(
                        *kind == MeshKindFile::External || gear_1.teeth > gear_2.teeth,
                        &f("gear_1.teeth"),
                        gear_1.teeth as f64,
                        "",
                        "> gear_2.teeth for an internal mesh (gear_1 is the ring)",
                    )
                    .within(
                        &f("gear_1.axial_position_mm"),
                        gear_1.axial_position_mm,
                        "mm",
                        -LENGTH_MM,
                        LENGTH_MM,
                    )
                    .within(
                        &f("gear_2.axial_position_mm"),
                        gear_2.axial_position_mm,
                        "mm",
                        -LENGTH_MM,
                        LENGTH_MM,
                    )
                    .finish()?;
                check_contact(contact, &f)?;
                let (k1, b1) = body(&gear_1.body, "gear_1.body")?;
                let (k2, b2) = body(&gear_2.body, "gear_2.body")?;
                let beta = radians(*helix_angle_deg);
                let alpha_n = radians(*pressure_angle_deg);
                let alpha_t = (alpha_n.tan() / beta.cos()).atan();
                let pitch = |z: u32| module_mm * 1e-3 * z as f64 / (2.0 * beta.cos());
                let (rp1, rp2) = (pitch(gear_1.teeth), pitch(gear_2.teeth));
                let (rb1, rb2) = (rp1 * alpha_t.cos(), rp2 * alpha_t.cos());
                let (p1, p2) = (self.body[k1].position_mm, self.body[k2].position_mm);
                let centre = match centre_angle_deg {
                    Some(a) => radians(*a),
                    None => (p2[1] - p1[1]).atan2(p2[0] - p1[0]),
                };
                let carrier_ratio = match carrier {
                    Some(c) => kin.ratios[self.body_index(c, &f("carrier"))?],
                    None => 0.0,
                };
                // Mesh phase ψ = z_1 (θ_1 − θ_c) at nominal speeds.
                let rate = gear_1.teeth as f64 * (kin.ratios[k1] - carrier_ratio);
                let d1 = builder.body_dofs(b1)?;
                let d2 = builder.body_dofs(b2)?;
                let phase = builder.add_phase(PhaseSource::nominal(rate.abs(), 0.0))?;
                let geometry = MeshGeometry {
                    kind: match kind {
                        MeshKindFile::External => MeshKind::External,
                        MeshKindFile::Internal => MeshKind::Internal,
                    },
                    centre_angle: centre,
                    pressure_angle: alpha_t,
                    helix_angle: beta,
                };
                let side = |dofs, rb: f64, rp: f64, z: f64| GearSide {
                    dofs,
                    base_radius: rb,
                    pitch_radius: rp,
                    axial_position: z * 1e-3,
                };
                let g1 = side(d1, rb1, rp1, gear_1.axial_position_mm);
                let g2 = side(d2, rb2, rp2, gear_2.axial_position_mm);
                // Damping from ζ on the mesh's own modal mass 1/(aᵀ M⁻¹ a).
                let probe = GearMesh::from_geometry(
                    &g1,
                    &g2,
                    &geometry,
                    MeshLaw::new(MeshStiffness::Constant { mean: 1.0 }, 0.0, 0.0, false)?,
                )
                .map_err(|err| Error::mechanism(format!("element[{i}] ({name}): {err}")))?;
                let modal_mass = modal_mass(builder, probe.coupling(), &f)?;
                let law = contact_law(contact, modal_mass, phase, &f)?;
                let backlash = law.backlash.half_clearance;
                let mesh = GearMesh::from_geometry(&g1, &g2, &geometry, law)
                    .map_err(|err| Error::mechanism(format!("element[{i}] ({name}): {err}")))?;
                meshes.push(MeshRecord {
                    name: name.clone(),
                    phase_rate: rate.abs(),
                    half_backlash: backlash,
                });
                add(builder, name, Ok(Box::new(mesh)))
            }
            ElementFile::RackPinion {
                name,
                pinion,
                pinion_teeth,
                rack,
                module_mm,
                pressure_angle_deg,
                centre_angle_deg,
                contact,
            } => {
                Checker::new()
                    .require(
                        *module_mm >= MODULE_MM.0 && *module_mm <= MODULE_MM.1,
                        &f("module_mm"),
                        *module_mm,
                        "mm",
                        "in [0.01, 1000]",
                    )
                    .require(
                        *pressure_angle_deg > 0.0 && *pressure_angle_deg < 45.0,
                        &f("pressure_angle_deg"),
                        *pressure_angle_deg,
                        "deg",
                        "in (0, 45)",
                    )
                    .require(
                        *pinion_teeth >= 5 && *pinion_teeth <= TEETH,
                        &f("pinion_teeth"),
                        *pinion_teeth as f64,
                        "",
                        "in [5, 10000]",
                    )
                    .within(
                        &f("centre_angle_deg"),
                        *centre_angle_deg,
                        "deg",
                        -ANGLE_DEG,
                        ANGLE_DEG,
                    )
                    .finish()?;
                check_contact(contact, &f)?;
                let (kp, bp) = body(pinion, "pinion")?;
                let (_, br) = body(rack, "rack")?;
                let rack_dof = builder
                    .dof(br, Axis::X)
                    .map_err(|err| Error::mechanism(format!("{}: {err}", f("rack"))))?;
                let alpha = radians(*pressure_angle_deg);
                let rb = module_mm * 1e-3 * *pinion_teeth as f64 / 2.0 * alpha.cos();
                let rate = *pinion_teeth as f64 * kin.ratios[kp];
                let phase = builder.add_phase(PhaseSource::nominal(rate.abs(), 0.0))?;
                let dofs = builder.body_dofs(bp)?;
                let probe = RackPinion::new(
                    dofs,
                    rack_dof,
                    rb,
                    alpha,
                    radians(*centre_angle_deg),
                    MeshLaw::new(MeshStiffness::Constant { mean: 1.0 }, 0.0, 0.0, false)?,
                )?;
                let modal_mass = modal_mass(builder, probe.coupling(), &f)?;
                let law = contact_law(contact, modal_mass, phase, &f)?;
                let backlash = law.backlash.half_clearance;
                let element =
                    RackPinion::new(dofs, rack_dof, rb, alpha, radians(*centre_angle_deg), law)?;
                meshes.push(MeshRecord {
                    name: name.clone(),
                    phase_rate: rate.abs(),
                    half_backlash: backlash,
                });
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::Bearing {
                name,
                body: on_body,
                on,
                radial_stiffness_n_per_m,
                stiffness_x_n_per_m,
                stiffness_y_n_per_m,
                axial_stiffness_n_per_m,
                tilt_stiffness_nm_per_rad,
                radial_damping_n_s_per_m,
                axial_damping_n_s_per_m,
                tilt_damping_nm_s_per_rad,
            } => {
                let kx = stiffness_x_n_per_m.unwrap_or(*radial_stiffness_n_per_m);
                let ky = stiffness_y_n_per_m.unwrap_or(*radial_stiffness_n_per_m);
                Checker::new()
                    .within(
                        &f("radial_stiffness_n_per_m"),
                        *radial_stiffness_n_per_m,
                        "N/m",
                        0.0,
                        STIFFNESS,
                    )
                    .within(&f("stiffness_x_n_per_m"), kx, "N/m", 0.0, STIFFNESS)
                    .within(&f("stiffness_y_n_per_m"), ky, "N/m", 0.0, STIFFNESS)
                    .within(
                        &f("axial_stiffness_n_per_m"),
                        *axial_stiffness_n_per_m,
                        "N/m",
                        0.0,
                        STIFFNESS,
                    )
                    .within(
                        &f("tilt_stiffness_nm_per_rad"),
                        *tilt_stiffness_nm_per_rad,
                        "N·m/rad",
                        0.0,
                        STIFFNESS,
                    )
                    .within(
                        &f("radial_damping_n_s_per_m"),
                        *radial_damping_n_s_per_m,
                        "N·s/m",
                        0.0,
                        DAMPING,
                    )
                    .within(
                        &f("axial_damping_n_s_per_m"),
                        *axial_damping_n_s_per_m,
                        "N·s/m",
                        0.0,
                        DAMPING,
                    )
                    .within(
                        &f("tilt_damping_nm_s_per_rad"),
                        *tilt_damping_nm_s_per_rad,
                        "N·m·s/rad",
                        0.0,
                        DAMPING,
                    )
                    .finish()?;
                let (ka, ba) = body(on_body, "body")?;
                let a = builder.body_dofs(ba)?;
                let (b, offset) = match on {
                    Some(o) => {
                        let (kb, bb) = body(o, "on")?;
                        let (pa, pb) = (self.body[ka].position_mm, self.body[kb].position_mm);
                        (
                            Some(builder.body_dofs(bb)?),
                            [(pa[0] - pb[0]) * 1e-3, (pa[1] - pb[1]) * 1e-3],
                        )
                    }
                    None => (None, [0.0, 0.0]),
                };
                let law = BearingLaw::Linear {
                    stiffness: [
                        kx,
                        ky,
                        *axial_stiffness_n_per_m,
                        *tilt_stiffness_nm_per_rad,
                        *tilt_stiffness_nm_per_rad,
                    ],
                    damping: [
                        *radial_damping_n_s_per_m,
                        *radial_damping_n_s_per_m,
                        *axial_damping_n_s_per_m,
                        *tilt_damping_nm_s_per_rad,
                        *tilt_damping_nm_s_per_rad,
                    ],
                };
                let element = Bearing::new(a, b, offset, law)?;
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::Shaft {
                name,
                body_1,
                body_2,
                stiffness_nm_per_rad,
                damping_nm_s_per_rad,
                clearance_mrad,
            } => {
                Checker::new()
                    .within(
                        &f("stiffness_nm_per_rad"),
                        *stiffness_nm_per_rad,
                        "N·m/rad",
                        0.0,
                        STIFFNESS,
                    )
                    .within(
                        &f("damping_nm_s_per_rad"),
                        *damping_nm_s_per_rad,
                        "N·m·s/rad",
                        0.0,
                        DAMPING,
                    )
                    .within(
                        &f("clearance_mrad"),
                        *clearance_mrad,
                        "mrad",
                        0.0,
                        CLEARANCE_MRAD,
                    )
                    .finish()?;
                let (_, b1) = body(body_1, "body_1")?;
                let r1 = rotation(builder, b1, "body_1")?;
                let r2 = match body_2 {
                    Some(n) => {
                        let (_, b2) = body(n, "body_2")?;
                        Some(rotation(builder, b2, "body_2")?)
                    }
                    None => None,
                };
                let element = TorsionalShaft::new(
                    r1,
                    r2,
                    *stiffness_nm_per_rad,
                    *damping_nm_s_per_rad,
                    clearance_mrad * 1e-3,
                )?;
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::SpeedDrive {
                name,
                body: driven,
                stiffness_nm_per_rad,
                damping_nm_s_per_rad,
            } => {
                Checker::new()
                    .within(
                        &f("stiffness_nm_per_rad"),
                        *stiffness_nm_per_rad,
                        "N·m/rad",
                        0.0,
                        STIFFNESS,
                    )
                    .within(
                        &f("damping_nm_s_per_rad"),
                        *damping_nm_s_per_rad,
                        "N·m·s/rad",
                        0.0,
                        DAMPING,
                    )
                    .finish()?;
                let (_, b) = body(driven, "body")?;
                let r = rotation(builder, b, "body")?;
                let element = SpeedDrive::new(
                    r,
                    TimeLaw::ZERO,
                    *stiffness_nm_per_rad,
                    *damping_nm_s_per_rad,
                    TimeLaw::ZERO,
                    DriveFrame::Deviation,
                )?;
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::TorqueDrive {
                name,
                body: driven,
                torque_nm,
                slope_nm_s_per_rad,
            } => {
                Checker::new()
                    .within(&f("torque_nm"), *torque_nm, "N·m", -LOAD, LOAD)
                    .within(
                        &f("slope_nm_s_per_rad"),
                        *slope_nm_s_per_rad,
                        "N·m·s/rad",
                        0.0,
                        DAMPING,
                    )
                    .finish()?;
                let (_, b) = body(driven, "body")?;
                let r = rotation(builder, b, "body")?;
                let element =
                    TorqueDrive::new(r, TimeLaw::Constant(*torque_nm), *slope_nm_s_per_rad)?;
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::Friction {
                name,
                body: on_body,
                torque_nm,
                velocity_width_rad_per_s,
            } => {
                Checker::new()
                    .within(&f("torque_nm"), *torque_nm, "N·m", 0.0, LOAD)
                    .within(
                        &f("velocity_width_rad_per_s"),
                        *velocity_width_rad_per_s,
                        "rad/s",
                        1e-9,
                        1e6,
                    )
                    .finish()?;
                let (_, b) = body(on_body, "body")?;
                let r = rotation(builder, b, "body")?;
                let element = FrictionContact::new(
                    Coupling::new(&[(r, 1.0)])?,
                    *torque_nm,
                    CoulombFriction::new(1.0, *velocity_width_rad_per_s, Regularisation::Tanh)?,
                )?;
                add(builder, name, Ok(Box::new(element)))
            }
            ElementFile::Lever {
                name,
                body_1,
                body_2,
                arm_1_mm,
                arm_2_mm,
                stiffness_n_per_m,
                damping_n_s_per_m,
            } => {
                Checker::new()
                    .within(&f("arm_1_mm"), *arm_1_mm, "mm", -LENGTH_MM, LENGTH_MM)
                    .within(&f("arm_2_mm"), *arm_2_mm, "mm", -LENGTH_MM, LENGTH_MM)
                    .within(
                        &f("stiffness_n_per_m"),
                        *stiffness_n_per_m,
                        "N/m",
                        0.0,
                        STIFFNESS,
                    )
                    .within(
                        &f("damping_n_s_per_m"),
                        *damping_n_s_per_m,
                        "N·s/m",
                        0.0,
                        DAMPING,
                    )
                    .finish()?;
                let (_, b1) = body(body_1, "body_1")?;
                let (_, b2) = body(body_2, "body_2")?;
                let element = Lever::new(
                    rotation(builder, b1, "body_1")?,
                    rotation(builder, b2, "body_2")?,
                    LeverArm::constant(arm_1_mm * 1e-3),
                    LeverArm::constant(arm_2_mm * 1e-3),
                    *stiffness_n_per_m,
                    *damping_n_s_per_m,
                )?;
                add(builder, name, Ok(Box::new(element)))
            }
        }
    }
}

/// Modal mass of a contact direction `1/(aᵀ M⁻¹ a)` over its free coordinates [kg].
fn modal_mass(
    builder: &AssemblyBuilder,
    coupling: &Coupling,
    f: &dyn Fn(&str) -> String,
) -> Result<f64> {
    let masses = builder.free_masses();
    let mut inverse = 0.0;
    for (d, a) in coupling.dofs().iter().zip(coupling.coefficients()) {
        if let Some(i) = d.free_index() {
            inverse += a * a / masses[i];
        }
    }
    if !(inverse > 0.0) {
        return Err(Error::mechanism(format!(
            "{}: the contact moves no free coordinate",
            f("gear_1.body")
        )));
    }
    Ok(1.0 / inverse)
}

fn check_contact(c: &ContactFile, f: &dyn Fn(&str) -> String) -> Result<()> {
    Checker::new()
        .require(
            c.stiffness_n_per_m > 0.0 && c.stiffness_n_per_m <= STIFFNESS,
            &f("stiffness_n_per_m"),
            c.stiffness_n_per_m,
            "N/m",
            "in (0, 1e15]",
        )
        .within(
            &f("stiffness_variation"),
            c.stiffness_variation,
            "",
            0.0,
            0.99,
        )
        .require(
            (1.0..2.0).contains(&c.contact_ratio),
            &f("contact_ratio"),
            c.contact_ratio,
            "",
            "in [1, 2)",
        )
        .within(&f("damping_ratio"), c.damping_ratio, "", 0.0, 1.0)
        .within(&f("backlash_um"), c.backlash_um, "µm", 0.0, LENGTH_UM)
        .within(&f("error_um"), c.error_um, "µm", 0.0, LENGTH_UM)
        .within(
            &f("error_phase_deg"),
            c.error_phase_deg,
            "deg",
            -ANGLE_DEG,
            ANGLE_DEG,
        )
        .within(&f("phase_deg"), c.phase_deg, "deg", -ANGLE_DEG, ANGLE_DEG)
        .finish()
}

fn contact_law(
    c: &ContactFile,
    modal_mass: f64,
    phase: crate::system::assembly::PhaseId,
    f: &dyn Fn(&str) -> String,
) -> Result<MeshLaw> {
    let km = c.stiffness_n_per_m;
    let ka = c.stiffness_variation * km;
    let stiffness = match c.stiffness_shape {
        ShapeFile::Harmonic => MeshStiffness::harmonic(km, ka),
        ShapeFile::Rectangular => {
            let single = km - 2.0 * ka * (c.contact_ratio - 1.0);
            if !(single > 0.0) {
                return Err(Error::out_of_range(
                    &f("stiffness_variation"),
                    c.stiffness_variation,
                    "",
                    &format!(
                        "< 1 / (2 (contact_ratio − 1)) = {} for a positive single-pair stiffness",
                        1.0 / (2.0 * (c.contact_ratio - 1.0))
                    ),
                ));
            }
            MeshStiffness::rectangular(single, single + 2.0 * ka, c.contact_ratio)
        }
    }
    .map_err(|e| Error::mechanism(format!("{}: {e}", f("stiffness_n_per_m"))))?;
    let damping = 2.0 * c.damping_ratio * (km * modal_mass).sqrt();
    MeshLaw::new(
        stiffness,
        damping,
        c.backlash_um * 1e-6,
        c.switching_damping,
    )?
    .with_phase(phase, radians(c.phase_deg))?
    .with_error(if c.error_um > 0.0 {
        MeshError::Phase {
            amplitude: c.error_um * 1e-6,
            phase: radians(c.error_phase_deg),
        }
    } else {
        MeshError::None
    })
}

/// The line of the `[[key]]` header of the entry a message starts with
/// (`element[2].stiffness_n_per_m: …` → the line of the third `[[element]]`).
fn entry_line(text: &str, message: &str) -> Option<usize> {
    let (key, rest) = message.split_once('[')?;
    if !["body", "element", "load", "output"].contains(&key) {
        return None;
    }
    let i: usize = rest.split_once(']')?.0.parse().ok()?;
    let header = format!("[[{key}]]");
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with(&header))
        .nth(i)
        .map(|(n, _)| n + 1)
}

fn axis(name: &str, field: &str) -> Result<Axis> {
    Axis::from_name(name).ok_or_else(|| {
        Error::mechanism(format!(
            "{field} = {name:?}: must be one of x, y, z, rx, ry, rz"
        ))
    })
}

impl MechanismFile {
    /// Checks `[run]`.
    pub fn validate_run(&self) -> Result<&RunSection> {
        let r = self
            .run
            .as_ref()
            .ok_or_else(|| Error::mechanism("[run] is missing (duration_s, sample_rate_hz)"))?;
        Checker::new()
            .require(
                r.duration_s > 0.0 && r.duration_s <= DURATION_S,
                "run.duration_s",
                r.duration_s,
                "s",
                "in (0, 1e6]",
            )
            .positive("run.sample_rate_hz", r.sample_rate_hz, "Hz")
            .require(
                r.sample_rate_hz * r.duration_s >= 1.0,
                "run.sample_rate_hz",
                r.sample_rate_hz,
                "Hz",
                &format!(
                    ">= 1/run.duration_s = {} Hz (at least two samples)",
                    crate::error::show(1.0 / r.duration_s)
                ),
            )
            .require(
                r.sample_rate_hz * r.duration_s <= crate::integrate::MAX_SAMPLES as f64,
                "run.sample_rate_hz",
                r.sample_rate_hz,
                "Hz",
                &format!(
                    "<= {:e} samples / run.duration_s = {} Hz",
                    crate::integrate::MAX_SAMPLES as f64,
                    crate::error::show(crate::integrate::MAX_SAMPLES as f64 / r.duration_s)
                ),
            )
            .require(
                r.steady_from_s >= 0.0 && r.steady_from_s < r.duration_s,
                "run.steady_from_s",
                r.steady_from_s,
                "s",
                "in [0, run.duration_s)",
            )
            .finish()?;
        Ok(r)
    }

    /// Checks `[modes]`.
    pub fn validate_modes(&self) -> Result<()> {
        let mut c = Checker::new();
        for (i, s) in self.modes.frame_speeds_rpm.iter().enumerate() {
            c.within(
                &format!("modes.frame_speeds_rpm[{i}]"),
                *s,
                "rpm",
                -SPEED_RPM,
                SPEED_RPM,
            );
        }
        c.require(
            self.modes.frame_speeds_rpm.len() <= 10_000,
            "modes.frame_speeds_rpm",
            self.modes.frame_speeds_rpm.len() as f64,
            "entries",
            "<= 10000 entries",
        )
        .within(
            "modes.instability_scan_rpm",
            self.modes.instability_scan_rpm,
            "rpm",
            0.0,
            SPEED_RPM,
        )
        .require(
            self.mechanism.frame.is_some()
                || (self.modes.frame_speeds_rpm.is_empty()
                    && self.modes.instability_scan_rpm == 0.0),
            "modes.frame_speeds_rpm",
            self.modes.frame_speeds_rpm.len() as f64,
            "entries",
            "empty (and instability_scan_rpm = 0) without [mechanism.frame]",
        )
        .finish()
    }

    /// Checks `[sweep]`.
    pub fn validate_sweep(&self) -> Result<&SweepSection> {
        let s = self
            .sweep
            .as_ref()
            .ok_or_else(|| Error::mechanism("[sweep] is missing"))?;
        let (unit, max) = match s.parameter {
            SweepParameter::Speed => ("rpm", SPEED_RPM),
            SweepParameter::LoadFrequency => ("Hz", FREQUENCY_HZ),
        };
        // Both directions, every point, every cycle.
        let steps = 2.0
            * s.points as f64
            * (s.transient_cycles as f64 + s.measured_cycles as f64)
            * s.steps_per_cycle as f64;
        Checker::new()
            .positive("sweep.from", s.from, unit)
            .require(
                s.to > s.from && s.to <= max,
                "sweep.to",
                s.to,
                unit,
                &format!("> sweep.from and <= {}", crate::error::show(max)),
            )
            .require(
                (2..=SWEEP_POINTS).contains(&s.points),
                "sweep.points",
                s.points as f64,
                "",
                "in [2, 100000]",
            )
            .require(
                s.transient_cycles <= SWEEP_CYCLES,
                "sweep.transient_cycles",
                s.transient_cycles as f64,
                "",
                "<= 1e6",
            )
            .require(
                (1..=SWEEP_CYCLES).contains(&s.measured_cycles),
                "sweep.measured_cycles",
                s.measured_cycles as f64,
                "",
                "in [1, 1e6]",
            )
            .require(
                (16..=SWEEP_STEPS).contains(&s.steps_per_cycle),
                "sweep.steps_per_cycle",
                s.steps_per_cycle as f64,
                "",
                "in [16, 1e6]",
            )
            .require(
                steps <= crate::integrate::MAX_FIXED_STEPS,
                "sweep.points",
                s.points as f64,
                "",
                &format!(
                    "with the cycles and steps_per_cycle: 2 × points × (transient_cycles + measured_cycles) × steps_per_cycle = {} <= {:e} steps",
                    crate::error::show(steps),
                    crate::integrate::MAX_FIXED_STEPS
                ),
            )
            .require(
                s.parameter != SweepParameter::Speed || s.mesh.is_some(),
                "sweep.mesh",
                0.0,
                "",
                "a gear-mesh or rack-pinion name for a speed sweep",
            )
            .require(
                s.parameter != SweepParameter::LoadFrequency || s.load.is_some(),
                "sweep.load",
                0.0,
                "",
                "a [[load]] name for a load-frequency sweep",
            )
            .require(
                self.output.iter().any(|o| o.name == s.output),
                "sweep.output",
                0.0,
                "",
                "an [[output]] name",
            )
            .finish()?;
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_parses_and_builds() {
        for (name, text) in EXAMPLES {
            let f = MechanismFile::parse(text, name).unwrap();
            let m = f.build().unwrap();
            assert!(m.assembly.free_dofs() > 0, "{name}");
            assert!(f.validate_modes().is_ok());
        }
    }

    #[test]
    fn kinematic_and_reference_errors_name_the_body_and_field() {
        // A gear nothing drives: its speed is undetermined.
        let mut f = MechanismFile::parse(RACK_PINION_TOML, "rp.toml").unwrap();
        f.element.clear();
        f.load.clear();
        f.output.clear();
        f.body.push(BodyFile {
            name: "idler".into(),
            dofs: DofsFile::Preset("torsional".into()),
            mass_kg: 0.0,
            polar_inertia_kgm2: 1.0,
            diametral_inertia_kgm2: 0.0,
            position_mm: [0.0, 0.0],
            fixed: vec![],
            speed_ratio: None,
        });
        let e = f.build().unwrap_err().to_string();
        assert!(
            e.contains("\"idler\"") && e.contains("not determined"),
            "{e}"
        );
        let internal = GEARBOX_TOML.replace(
            "kind = \"external\"\ngear_1 = { body = \"input\"",
            "kind = \"internal\"\ngear_1 = { body = \"input\"",
        );
        let e = MechanismFile::parse(&internal, "g.toml")
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("element[0].gear_1.teeth") && e.contains("ring"),
            "{e}"
        );
        let bad_dof = GEARBOX_TOML.replace("dofs = \"spatial\"", "dofs = \"spacial\"");
        let e = MechanismFile::parse(&bad_dof, "g.toml")
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("body[0].dofs") && e.contains("spacial"), "{e}");
    }
}
