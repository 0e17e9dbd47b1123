//! The reduced housing coupled to a planetary train (issue 17, item 4): one
//! assembly of the model language holding the gear bodies of
//! [`crate::model::planetary::assemble`] and the Craig–Bampton housing as a
//! [`FlexibleBody`], so that modes and transients include the housing and the
//! housing's own surface points report the accelerations.
//!
//! ```text
//! housing (flexible body)   p = [u_m (ux uy uz rx ry rz) per master, q_1 … q_k]
//!                           M_r p'' + C_r p' + K_r p = Σ T_mᵀ f_m,   C_r = M_r Φ diag(2 ζ ω_j) Φᵀ M_r
//! frames                    housing axis x_h through the origin; gear plane (x, y) ↔ (y_h, z_h),
//!                           gear rotation rz ↔ rx_h (right-handed: x → y_h, y → z_h, z → x_h)
//! radial connection         member (x, y), carrier frame of its stage at ψ_j = (ω_c,j/Ω_in) θ_in(t),
//!                           to the seat master (uy, uz) fixed:  FrameBearing, δ = q_m − R(ψ_j)ᵀ (uy, uz)
//! torsional connection      δ = u_m − r_m rx_seat [m],  k_θ / r_m²   (u = r θ, r the member's radius)
//! housing sensor            u_s = T_s p (recovery rows of the sensor node),
//!                           tangential  a_t = (0, −sin φ_s, cos φ_s) · ü_s,  radial (0, cos φ_s, sin φ_s),
//!                           axial (1, 0, 0),  φ_s = atan2(z_s, y_s)      (seed 001: Y tangential, Z radial, X axial)
//! ring sensor (reference)   the planetary model's formula on the ring body:
//!                           a_t = (R_s/r_r) ü_r − ẍ_r sin φ' + ÿ_r cos φ',  φ' = φ_s − ψ_j
//! ```
//! Each [[connection]] removes the member's supports to ground of the
//! planetary assembly (`s<j>_<member>_bearing_x`, `_y`, and with `torsion`
//! `s<j>_<member>_torsional`) and connects the member to its seat instead.
//! The modes are those of `K φ = ω² M φ` at the static equilibrium under the
//! load (mean mesh stiffness, flanks in contact, frame angle `ψ = 0`: a frozen
//! configuration of the periodically time-varying system).
use super::HousingReduction;
use crate::element::{FrameBearing, LinearSpring};
use crate::integrate::{Method, Monitor, Monitored, Recorder, Span, Stats};
use crate::model::planetary::analysis::{ChannelStats, TransientSettings};
use crate::model::planetary::{Member, PlanetaryTrain};
use crate::scenario::housing_coupling::MemberRef;
use crate::signal::{decimate, point_sample, series_stats};
use crate::system::assembly::{
    Assembly, Axis, Coupling, FlexibleBody, OperatingPoint, OutputSpec, PhaseSource,
};
use crate::system::{DenseMatrix, Linearisation, StructuralSystem};
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};
use serde::Serialize;

/// Largest distance of a seat master from the housing axis `x_h` [m]: the gear
/// members sit on the axis, and a connection ties the member's centre to the master.
pub const MASTER_AXIS_TOLERANCE: f64 = 1e-3;

/// A gear member's connection to a housing seat (resolved: every default filled in).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Connection {
    /// Member name, `s<stage>_<sun|ring|carrier>` (1-based stage).
    pub member: String,
    /// Seat (master) name.
    pub seat: String,
    /// Whether the radial bearing (x, y) goes to the seat.
    pub radial: bool,
    /// Radial stiffness in x and y [N/m] (with `radial`).
    pub radial_stiffness: f64,
    /// Radial damping [N·s/m].
    pub radial_damping: f64,
    /// Whether the torsional support goes to the seat.
    pub torsion: bool,
    /// Torsional stiffness [N·m/rad] (with `torsion`).
    pub torsional_stiffness: f64,
    /// Torsional damping [N·m·s/rad] (with `torsion`).
    pub torsional_damping: f64,
}

/// A housing surface point and its acceleration rows over the housing coordinates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HousingSensor {
    /// Sensor name of the housing file.
    pub name: String,
    /// Position [m] (housing axes).
    pub position_m: [f64; 3],
    /// Rows over the housing coordinates: tangential, radial, axial [-].
    #[serde(skip)]
    pub rows: [Vec<f64>; 3],
}

/// Suffixes of the three sensor channels, in the order of [`HousingSensor::rows`]
/// (seed 001: Y tangential, Z radial, X axial).
pub const SENSOR_DIRECTIONS: [&str; 3] = ["tangential", "radial", "axial"];

#[derive(Debug, Clone, PartialEq)]
struct RingSensor {
    ring_x: usize,
    ring_u: usize,
    radius_ratio: f64,
    angle: f64,
    carrier_rate: f64,
}

/// The planetary train and the reduced housing in one assembly, with the
/// sensor channels (see the module docs). A [`StructuralSystem`]: every
/// integrator and the modal solvers work on it.
#[derive(Debug, Clone)]
pub struct CoupledModel {
    /// The assembly (gear bodies first, in the train's coordinate order, then the housing).
    pub assembly: Assembly,
    /// Number of gear coordinates (the train's).
    pub gear_dofs: usize,
    /// Index of the first housing coordinate.
    pub housing_offset: usize,
    /// Number of housing coordinates `r`.
    pub housing_size: usize,
    /// The connections as built.
    pub connections: Vec<Connection>,
    /// The housing sensors.
    pub sensors: Vec<HousingSensor>,
    ring_sensors: Vec<RingSensor>,
    assembly_outputs: usize,
    output_names: Vec<String>,
    /// Starting guess of the static solve: the train's static deflection with its
    /// dead zones taken up on the loaded flanks, the housing at rest.
    static_guess: Vec<f64>,
}

fn member_err(k: usize, message: String) -> Error {
    Error::mechanism(format!("connection[{k}]: {message}"))
}

impl CoupledModel {
    /// Builds the coupled assembly from `train` (translational–torsional),
    /// the reduced housing and the connections; `damping_ratio` ζ is the modal
    /// damping of every elastic mode of the housing on its own supports.
    pub fn new(
        train: &PlanetaryTrain,
        housing: &HousingReduction,
        connections: &[Connection],
        damping_ratio: f64,
    ) -> Result<Self> {
        use crate::model::planetary::Formulation;
        if train.params.formulation != Formulation::TranslationalTorsional {
            return Err(Error::mechanism(
                "the housing coupling needs the translational–torsional planetary model \
                 (formulation = \"translational-torsional\"): the bearings carry x and y"
                    .to_string(),
            ));
        }
        if !(0.0..1.0).contains(&damping_ratio) {
            return Err(Error::out_of_range(
                "housing_damping_ratio",
                damping_ratio,
                "",
                "in [0, 1)",
            ));
        }
        let body = &housing.body;
        let r = body.size;
        let mass = DenseMatrix {
            rows: r,
            cols: r,
            data: body.mass.clone(),
        };
        let stiffness = DenseMatrix {
            rows: r,
            cols: r,
            data: body.stiffness.clone(),
        };
        let damping = modal_damping(&mass, &stiffness, damping_ratio)?;
        let gear_dofs = train.dofs();
        let mut b = crate::model::planetary::assemble::assemble(train)?.into_builder();
        let hid = b.add_flexible_body(FlexibleBody {
            name: "housing".into(),
            coordinates: body.dof_names.clone(),
            mass,
            stiffness,
            damping,
        })?;
        let housing_offset = b.flexible_bodies()[hid.index()].offset;
        // One frame angle per stage: ψ_j = (ω_c,j/Ω_in) θ_in(t).
        let phases = train
            .kinematics
            .iter()
            .map(|k| b.add_phase(PhaseSource::nominal(k.carrier, 0.0)))
            .collect::<Result<Vec<_>>>()?;
        let stages = train.params.stages.len();
        for (k, c) in connections.iter().enumerate() {
            let m = MemberRef::parse(&c.member).ok_or_else(|| {
                member_err(
                    k,
                    format!(
                        "member = \"{}\" is not s<stage>_<sun|ring|carrier>",
                        c.member
                    ),
                )
            })?;
            if m.stage >= stages {
                return Err(member_err(
                    k,
                    format!(
                        "member = \"{}\": the planetary scenario has {stages} stage(s)",
                        c.member
                    ),
                ));
            }
            if connections[..k].iter().any(|o| o.member == c.member) {
                return Err(member_err(
                    k,
                    format!("member = \"{}\" is connected twice", c.member),
                ));
            }
            let Some((_, master)) = body.masters.iter().find(|(n, _)| *n == c.seat) else {
                return Err(member_err(
                    k,
                    format!(
                        "seat = \"{}\" is not an interface of the housing (interfaces: {})",
                        c.seat,
                        body.masters
                            .iter()
                            .map(|m| m.0.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            };
            let off_axis = master[1].hypot(master[2]);
            if off_axis > MASTER_AXIS_TOLERANCE {
                return Err(member_err(
                    k,
                    format!(
                        "seat \"{}\": its master sits {:.1} mm off the housing axis x (at most {} mm); \
                         give the interface master_mm on the axis",
                        c.seat,
                        off_axis * 1e3,
                        MASTER_AXIS_TOLERANCE * 1e3
                    ),
                ));
            }
            let name = format!("s{}_{}", m.stage + 1, m.member.name());
            let id = b
                .body_id(&name)
                .ok_or_else(|| member_err(k, format!("no gear body {name} in the train")))?;
            let (x, y, u) = (
                b.dof(id, Axis::X)?,
                b.dof(id, Axis::Y)?,
                b.dof(id, Axis::RotZ)?,
            );
            let seat = |d: &str| b.flexible_dof(hid, &format!("{}.{d}", c.seat));
            let (sy, sz, srx) = (seat("uy")?, seat("uz")?, seat("rx")?);
            if c.radial {
                for axis in ["x", "y"] {
                    let support = format!("{name}_bearing_{axis}");
                    if b.element_id(&support).is_some() {
                        b.remove_element(&support)?;
                    }
                }
                b.add_element(
                    &format!("{name}_to_{}", c.seat),
                    FrameBearing::new(
                        [x, y],
                        [sy, sz],
                        Some(phases[m.stage]),
                        c.radial_stiffness,
                        c.radial_damping,
                    )
                    .map_err(|e| member_err(k, e.to_string()))?,
                )?;
            }
            if c.torsion {
                let support = format!("{name}_torsional");
                if b.element_id(&support).is_some() {
                    b.remove_element(&support)?;
                }
                let radius = train.params.stages[m.stage].body(m.member).radius;
                let r2 = radius * radius;
                b.add_element(
                    &format!("{name}_torsion_to_{}", c.seat),
                    LinearSpring::new(
                        Coupling::new(&[(u, 1.0), (srx, -radius)])?,
                        c.torsional_stiffness / r2,
                        c.torsional_damping / r2,
                    )
                    .map_err(|e| member_err(k, e.to_string()))?,
                )?;
            }
        }
        // Outputs: every mesh force and deflection, the input and output accelerations.
        for mesh in &train.meshes {
            let tag = match mesh.kind {
                crate::model::planetary::MeshKind::SunPlanet => "sun",
                crate::model::planetary::MeshKind::RingPlanet => "ring",
            };
            let element = format!("s{}_p{}_{tag}_mesh", mesh.stage + 1, mesh.planet);
            let id = b
                .element_id(&element)
                .ok_or_else(|| Error::mechanism(format!("no mesh element {element}")))?;
            let force = b.element_output(id, "force")?;
            b.add_output(
                &format!("s{}_p{}_{tag}_mesh_force", mesh.stage + 1, mesh.planet),
                force,
            )?;
        }
        for mesh in &train.meshes {
            let tag = match mesh.kind {
                crate::model::planetary::MeshKind::SunPlanet => "sun",
                crate::model::planetary::MeshKind::RingPlanet => "ring",
            };
            let element = format!("s{}_p{}_{tag}_mesh", mesh.stage + 1, mesh.planet);
            let id = b
                .element_id(&element)
                .ok_or_else(|| Error::mechanism(format!("no mesh element {element}")))?;
            let deflection = b.element_output(id, "deflection")?;
            b.add_output(
                &format!("s{}_p{}_{tag}_dte", mesh.stage + 1, mesh.planet),
                deflection,
            )?;
        }
        let free = |i: usize| {
            b.bodies()
                .iter()
                .flat_map(|r| r.dofs.iter().flatten().copied())
                .find(|d| d.free_index() == Some(i))
        };
        let (din, dout) = (
            free(train.input_dof()).ok_or_else(|| Error::mechanism("input coordinate"))?,
            free(train.output_dof()).ok_or_else(|| Error::mechanism("output coordinate"))?,
        );
        b.add_output("input_acc", OutputSpec::Acceleration(din))?;
        b.add_output("output_acc", OutputSpec::Acceleration(dout))?;
        let assembly = b.build()?;
        let assembly_outputs = assembly.output_count();
        let mut output_names: Vec<String> = assembly.registered_output_names().to_vec();
        let mut ring_sensors = Vec::new();
        for (j, s) in train.params.stages.iter().enumerate() {
            let l = &train.layout[j];
            ring_sensors.push(RingSensor {
                ring_x: l.central[Member::Ring.index()],
                ring_u: l.u(Member::Ring),
                radius_ratio: s.sensor_radius / s.ring.radius,
                angle: s.sensor_angle,
                carrier_rate: train.kinematics[j].carrier,
            });
            output_names.push(format!("s{}_ring_sensor_acc", j + 1));
        }
        let mut sensors = Vec::new();
        for s in &housing.sensors {
            let p = s.position_m;
            let phi = p[2].atan2(p[1]);
            let (sn, cs) = phi.sin_cos();
            let row = |i: usize| &s.rows[i * r..(i + 1) * r];
            let combine = |a: [f64; 3]| -> Vec<f64> {
                (0..r)
                    .map(|j| a[0] * row(0)[j] + a[1] * row(1)[j] + a[2] * row(2)[j])
                    .collect()
            };
            sensors.push(HousingSensor {
                name: s.name.clone(),
                position_m: p,
                rows: [
                    combine([0.0, -sn, cs]),
                    combine([0.0, cs, sn]),
                    combine([1.0, 0.0, 0.0]),
                ],
            });
            for d in SENSOR_DIRECTIONS {
                output_names.push(format!("{}_{d}", s.name));
            }
        }
        output_names.push("input_speed".into());
        let mut static_guess = train.static_deflection();
        static_guess.resize(assembly.free_dofs(), 0.0);
        Ok(CoupledModel {
            static_guess,
            assembly,
            gear_dofs,
            housing_offset,
            housing_size: r,
            connections: connections.to_vec(),
            sensors,
            ring_sensors,
            assembly_outputs,
            output_names,
        })
    }

    /// The static equilibrium under the load with mean laws (every mesh on its
    /// loaded flank), by Newton from the train's own static deflection (so the
    /// dead zones start taken up on the loaded flanks) with the housing at rest.
    pub fn static_equilibrium(&self) -> Result<Vec<f64>> {
        Ok(self
            .assembly
            .static_equilibrium(0.0, Some(&self.static_guess))?
            .0)
    }

    /// The operating point of [`static_equilibrium`](Self::static_equilibrium).
    pub fn static_point(&self) -> OperatingPoint {
        OperatingPoint::StaticEquilibrium {
            t: 0.0,
            guess: Some(self.static_guess.clone()),
        }
    }

    /// The housing sensor's acceleration (or displacement, for `q`) in direction
    /// `d` (index in [`SENSOR_DIRECTIONS`]) from the full coordinate vector.
    pub fn sensor_value(&self, sensor: usize, d: usize, x: &[f64]) -> f64 {
        let p = &x[self.housing_offset..self.housing_offset + self.housing_size];
        self.sensors[sensor].rows[d]
            .iter()
            .zip(p)
            .map(|(a, b)| a * b)
            .sum()
    }

    /// The planetary model's ring-sensor formula of stage `j` on accelerations `a` at `t` [m/s²].
    pub fn ring_sensor(&self, j: usize, t: f64, a: &[f64]) -> f64 {
        let s = &self.ring_sensors[j];
        let phi = s.angle - s.carrier_rate * self.assembly.reference().value(t);
        s.radius_ratio * a[s.ring_u] - a[s.ring_x] * phi.sin() + a[s.ring_x + 1] * phi.cos()
    }

    /// Kinetic-energy fraction of the housing in a mass-normalised shape `φ`
    /// (`M` is block diagonal between gears and housing) [-].
    pub fn housing_kinetic_fraction(&self, shape: &[f64]) -> f64 {
        let m = self.assembly.mass_matrix();
        let (o, r) = (self.housing_offset, self.housing_size);
        let mut housing = 0.0;
        for j in 0..r {
            for i in 0..r {
                housing += shape[o + i] * m[(o + i, o + j)] * shape[o + j];
            }
        }
        let total = m.quadratic_form(shape).max(f64::MIN_POSITIVE);
        housing / total
    }
}

/// Modal damping of a free or supported body: `C = M Φ diag(2 ζ ω_j) Φᵀ M` with
/// the mass-normalised modes of `K φ = ω² M φ` (rigid-body modes get none), so
/// that every elastic mode has the damping ratio `ζ` [N·s/m, …].
pub fn modal_damping(
    mass: &DenseMatrix,
    stiffness: &DenseMatrix,
    zeta: f64,
) -> Result<DenseMatrix> {
    let r = mass.rows;
    let mut c = DenseMatrix::zeros(r, r);
    if zeta == 0.0 {
        return Ok(c);
    }
    let modes = crate::modal::generalized_eigen_with(
        &mass.data,
        &stiffness.data,
        r,
        &crate::modal::EigenOptions {
            symmetry_rel_tol: 1e-8,
            ..Default::default()
        },
    )
    .map_err(|e| {
        Error::fem(format!(
            "housing modal damping: eigen-solve of the reduced body: {e}"
        ))
    })?;
    // B = M Φ (r × r), C = B diag(2ζω) Bᵀ.
    let mut bm = vec![0.0; r * r];
    for j in 0..r {
        let phi = modes.shape(j).unwrap_or(&[]);
        for i in 0..r {
            bm[i + j * r] = (0..r).map(|k| mass[(i, k)] * phi[k]).sum();
        }
    }
    for j in 0..r {
        let w = modes.frequencies_hz[j] * std::f64::consts::TAU;
        if w == 0.0 {
            continue;
        }
        let g = 2.0 * zeta * w;
        for col in 0..r {
            for row in 0..r {
                c.data[row + col * r] += g * bm[row + j * r] * bm[col + j * r];
            }
        }
    }
    for col in 0..r {
        for row in 0..col {
            let s = 0.5 * (c[(row, col)] + c[(col, row)]);
            c[(row, col)] = s;
            c[(col, row)] = s;
        }
    }
    Ok(c)
}

impl StructuralSystem for CoupledModel {
    fn dofs(&self) -> usize {
        self.assembly.dofs()
    }
    fn dof_name(&self, i: usize) -> String {
        self.assembly.dof_name(i)
    }
    fn mass_matrix(&self) -> DenseMatrix {
        self.assembly.mass_matrix()
    }
    #[inline]
    fn force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        self.assembly.force(t, q, v, f)
    }
    fn linearise(&self) -> Linearisation {
        self.assembly.linearise()
    }
    fn tangent(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
    ) -> bool {
        self.assembly.tangent(t, q, v, dq, dv)
    }
    fn switching_count(&self) -> usize {
        self.assembly.switching_count()
    }
    fn switching_functions(&self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        self.assembly.switching_functions(t, q, v, g)
    }
    fn output_names(&self) -> Vec<String> {
        self.output_names.clone()
    }
    fn outputs(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        let k = self.assembly_outputs;
        self.assembly.outputs(t, q, v, a, &mut out[..k]);
        let mut i = k;
        for j in 0..self.ring_sensors.len() {
            out[i] = self.ring_sensor(j, t, a);
            i += 1;
        }
        for s in 0..self.sensors.len() {
            for d in 0..3 {
                out[i] = self.sensor_value(s, d, a);
                i += 1;
            }
        }
        out[i] = self.assembly.reference().rate(t);
    }
}

/// One mode of the coupled model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledMode {
    /// 1-based order.
    pub order: usize,
    /// Natural frequency [Hz].
    pub hz: f64,
    /// Kinetic-energy fraction of the housing [-] (the rest is in the gear bodies).
    pub housing_kinetic: f64,
    /// `housing` when the housing holds most of the kinetic energy, else `gears`.
    pub kind: &'static str,
    /// Tangential shape at each housing sensor [1/√kg].
    pub sensor_tangential: Vec<f64>,
}

/// Result of [`coupled_modes`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledModes {
    /// Coordinates (gears + housing).
    pub dofs: usize,
    /// Gear coordinates.
    pub gear_dofs: usize,
    /// Housing coordinates.
    pub housing_dofs: usize,
    /// `static` (equilibrium under the load) or `reference` (q = 0).
    pub operating_point: String,
    /// The lowest modes.
    pub modes: Vec<CoupledMode>,
    /// The planetary model's own frequencies, ring supports to ground [Hz].
    pub planetary_hz: Vec<f64>,
    /// The reduced housing's own frequencies on its supports [Hz].
    pub housing_hz: Vec<f64>,
    /// Coordinate names.
    pub dof_names: Vec<String>,
    /// Mass-normalised shapes, `shapes[j][i]` [1/√kg].
    #[serde(skip)]
    pub shapes: Vec<Vec<f64>>,
}

impl Tables for CoupledModes {
    fn tables(&self) -> Vec<(String, Table)> {
        let mut cols = vec![
            (
                "order".to_string(),
                self.modes
                    .iter()
                    .map(|m| m.order as f64)
                    .collect::<Vec<_>>(),
            ),
            ("hz".into(), self.modes.iter().map(|m| m.hz).collect()),
            (
                "housing_kinetic".into(),
                self.modes.iter().map(|m| m.housing_kinetic).collect(),
            ),
        ];
        for (i, name) in self.dof_names.iter().enumerate() {
            cols.push((name.clone(), self.shapes.iter().map(|s| s[i]).collect()));
        }
        vec![("modes".into(), columns(cols))]
    }
}

/// The lowest `count` modes of the coupled model (see the module docs), with
/// the planetary model's and the housing's own frequencies beside them.
pub fn coupled_modes(
    model: &CoupledModel,
    train: &PlanetaryTrain,
    housing: &HousingReduction,
    count: usize,
) -> Result<CoupledModes> {
    let a = &model.assembly;
    let n = a.dofs();
    let (op, used) = match a.linearise_at(&model.static_point()) {
        Ok(op) => (op, "static"),
        Err(_) => (
            a.linearise_at(&OperatingPoint::Reference { t: 0.0 })?,
            "reference",
        ),
    };
    let lin = &op.linearisation;
    let e = crate::modal::generalized_eigen_with(
        &lin.mass.data,
        &lin.stiffness.data,
        n,
        &crate::modal::EigenOptions {
            symmetry_rel_tol: 1e-8,
            ..Default::default()
        },
    )
    .map_err(|e| Error::fem(format!("coupled eigen-solve: {e}")))?;
    let count = count.min(n);
    let mut modes = Vec::with_capacity(count);
    let mut shapes = Vec::with_capacity(count);
    for j in 0..count {
        let shape = e.shape(j).unwrap_or(&[]).to_vec();
        let hk = model.housing_kinetic_fraction(&shape);
        modes.push(CoupledMode {
            order: j + 1,
            hz: e.frequencies_hz[j],
            housing_kinetic: hk,
            kind: if hk > 0.5 { "housing" } else { "gears" },
            sensor_tangential: (0..model.sensors.len())
                .map(|s| model.sensor_value(s, 0, &shape))
                .collect(),
        });
        shapes.push(shape);
    }
    let planetary = crate::model::planetary::modal_analysis(train)?;
    Ok(CoupledModes {
        dofs: n,
        gear_dofs: model.gear_dofs,
        housing_dofs: model.housing_size,
        operating_point: used.into(),
        modes,
        planetary_hz: planetary.modes.frequencies_hz.clone(),
        housing_hz: housing.reduced_hz.clone(),
        dof_names: (0..n).map(|i| a.dof_name(i)).collect(),
        shapes,
    })
}

/// Result of [`coupled_transient`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledTransient {
    /// Coordinates (gears + housing).
    pub dofs: usize,
    /// Input speed [rpm].
    pub speed_rpm: f64,
    /// Integrator.
    pub method: &'static str,
    /// Work counters.
    pub stats: Stats,
    /// Start of the steady window \[s\].
    pub steady_after_s: f64,
    /// Rate of the record [Hz].
    pub record_rate_hz: f64,
    /// The bench's sampling rate [Hz] (seed 001: 512).
    pub sensor_rate_hz: f64,
    /// Steady statistics of every acceleration channel at the record rate.
    pub steady: Vec<ChannelStats>,
    /// Sensor channels point-sampled at the sensor rate (no anti-alias filter, as the bench).
    pub sensors: Vec<ChannelStats>,
    /// Sensor channels anti-alias filtered and decimated to the sensor rate
    /// (when the record rate is an integer multiple of it).
    pub sensors_filtered: Vec<ChannelStats>,
    /// `t` and every output at the record rate.
    #[serde(skip)]
    pub record: Table,
    /// The sensor channels point-sampled at the sensor rate over the steady window.
    #[serde(skip)]
    pub sensor_series: Table,
}

impl Tables for CoupledTransient {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![
            ("time".into(), self.record.clone()),
            ("sensors".into(), self.sensor_series.clone()),
        ]
    }
}

/// Names of the sensor channels of `model`: every ring-sensor formula, then
/// every housing sensor in every direction.
pub fn sensor_channels(model: &CoupledModel) -> Vec<String> {
    let mut out: Vec<String> = (1..=model.ring_sensors.len())
        .map(|j| format!("s{j}_ring_sensor_acc"))
        .collect();
    for s in &model.sensors {
        for d in SENSOR_DIRECTIONS {
            out.push(format!("{}_{d}", s.name));
        }
    }
    out
}

/// The transient of the coupled model from its static equilibrium under the
/// load (zero velocity), with the planetary file's settings (seed 001 §5.2,
/// Fig. 8). A run that does not complete is [`Error::Run`] with its samples.
pub fn coupled_transient(
    model: &CoupledModel,
    settings: &TransientSettings,
    monitor: &dyn Monitor,
) -> Result<CoupledTransient> {
    let a = &model.assembly;
    let n = a.dofs();
    let q0 = model.static_equilibrium()?;
    let v0 = vec![0.0; n];
    let oversample = settings.oversample.max(1);
    let fs = settings.output_rate_hz * oversample as f64;
    let span = Span::new(0.0, settings.duration, 1.0 / fs);
    let mut rec = Recorder::new(model.output_names(), span.sample_count());
    let outcome = {
        let mut obs = Monitored {
            inner: &mut rec,
            monitor,
            label: "coupled transient",
        };
        crate::integrate::solve(model, &settings.method, &q0, &v0, &span, &mut obs)?
    };
    let record = Table::from_recorder(&rec);
    if !outcome.status.is_completed() {
        return Err(Error::Run {
            what: "housing couple time".into(),
            status: outcome.status,
            samples: Box::new(record),
        });
    }
    let k0 = rec
        .times
        .iter()
        .position(|&t| t >= settings.steady_after)
        .unwrap_or(0);
    let column = |name: &str| record.column(name).unwrap_or(&[]).to_vec();
    let mut channels = vec!["input_acc".to_string(), "output_acc".into()];
    let sensor_names = sensor_channels(model);
    channels.extend(sensor_names.iter().cloned());
    let steady = channels
        .iter()
        .map(|ch| ChannelStats {
            channel: ch.clone(),
            stats: series_stats(&column(ch)[k0..]),
        })
        .collect();
    let ratio = fs / settings.sensor_rate_hz;
    let factor = ratio.round() as usize;
    let integer = factor >= 1 && (ratio - factor as f64).abs() < 1e-9 * ratio;
    let (mut sensors, mut sensors_filtered) = (Vec::new(), Vec::new());
    let mut series: Vec<(String, Vec<f64>)> = Vec::new();
    for ch in &sensor_names {
        let x = column(ch);
        let xs = point_sample(&x[k0..], fs, settings.sensor_rate_hz);
        sensors.push(ChannelStats {
            channel: ch.clone(),
            stats: series_stats(&xs),
        });
        if integer {
            let xd = decimate(&x, factor).map_err(|e| {
                Error::from(e).context(format!("housing couple time: decimation of {ch}"))
            })?;
            let from = k0.div_ceil(factor).min(xd.len());
            sensors_filtered.push(ChannelStats {
                channel: ch.clone(),
                stats: series_stats(&xd[from..]),
            });
        }
        if series.is_empty() {
            series.push((
                "t".into(),
                (0..xs.len())
                    .map(|k| rec.times[k0] + k as f64 / settings.sensor_rate_hz)
                    .collect(),
            ));
        }
        series.push((ch.clone(), xs));
    }
    Ok(CoupledTransient {
        dofs: n,
        speed_rpm: settings.speed_rpm,
        method: method_name(&settings.method),
        stats: outcome.stats,
        steady_after_s: settings.steady_after,
        record_rate_hz: fs,
        sensor_rate_hz: settings.sensor_rate_hz,
        steady,
        sensors,
        sensors_filtered,
        record,
        sensor_series: columns(series),
    })
}

fn method_name(m: &Method) -> &'static str {
    m.name()
}

/// A coupling file loaded: the train, the reduced housing and the coupled model.
#[derive(Debug, Clone)]
pub struct Coupled {
    /// The planetary scenario (merged onto the built-in reducer).
    pub planetary: crate::scenario::planetary::PlanetaryFile,
    /// The train.
    pub train: PlanetaryTrain,
    /// The housing file with the coupling file's interfaces and supports.
    pub housing_file: crate::scenario::housing::HousingFile,
    /// FE nodes and DOFs of the housing mesh.
    pub fe_nodes: usize,
    /// FE DOFs.
    pub fe_dofs: usize,
    /// The Craig–Bampton housing and its sensor rows.
    pub reduction: HousingReduction,
    /// The FE housing (mesh and model), for mode-shape output.
    pub housing: super::Housing,
    /// The coupled model.
    pub model: CoupledModel,
}

impl Coupled {
    /// The FE displacement field `u = T p_h` of a coupled shape (or state) `x`
    /// (length [`StructuralSystem::dofs`]), over the FE DOFs [m per unit of `x`].
    pub fn housing_field(&self, x: &[f64]) -> Vec<f64> {
        let (o, r) = (self.model.housing_offset, self.model.housing_size);
        let n = self.reduction.body.n_dof;
        let t = &self.reduction.body.basis;
        let mut u = vec![0.0; n];
        for (j, p) in x[o..o + r].iter().enumerate() {
            if *p != 0.0 {
                for (ui, ti) in u.iter_mut().zip(&t[j * n..(j + 1) * n]) {
                    *ui += p * ti;
                }
            }
        }
        u
    }
}

/// The connections of `file` with every default filled in from the planetary
/// parameters (errors name the coupling file and the dotted field).
pub fn resolve_connections(
    file: &crate::scenario::housing_coupling::CouplingFile,
    params: &crate::model::planetary::PlanetaryParams,
) -> Result<Vec<Connection>> {
    let fail = |message: String| Error::Scenario {
        file: file.label.clone(),
        message,
    };
    let mut out = Vec::with_capacity(file.connection.len());
    for (k, c) in file.connection.iter().enumerate() {
        let m = MemberRef::parse(&c.member).ok_or_else(|| {
            fail(format!(
                "connection[{k}].member = \"{}\": not s<stage>_<sun|ring|carrier>",
                c.member
            ))
        })?;
        let stage = params.stages.get(m.stage).ok_or_else(|| {
            fail(format!(
                "connection[{k}].member = \"{}\": the planetary scenario has {} stage(s)",
                c.member,
                params.stages.len()
            ))
        })?;
        let body = stage.body(m.member);
        let radial = c.radial.unwrap_or(true);
        let radial_stiffness = c.radial_stiffness.unwrap_or(body.bearing_stiffness);
        if radial && !(radial_stiffness > 0.0) {
            return Err(fail(format!(
                "connection[{k}].radial_stiffness: required in N/m (> 0): the member {} has no \
                 bearing_stiffness in the planetary file to take it from",
                c.member
            )));
        }
        let torsion = c.torsion.unwrap_or(stage.held == m.member);
        let torsional_stiffness = c.torsional_stiffness.unwrap_or(body.torsional_stiffness);
        if torsion && !(torsional_stiffness > 0.0) {
            return Err(fail(format!(
                "connection[{k}].torsional_stiffness: required in N·m/rad (> 0) with torsion = true: \
                 the member {} has no torsional_stiffness in the planetary file to take it from",
                c.member
            )));
        }
        out.push(Connection {
            member: c.member.clone(),
            seat: c.seat.clone(),
            radial,
            radial_stiffness: if radial { radial_stiffness } else { 0.0 },
            radial_damping: if radial {
                c.radial_damping.unwrap_or(body.bearing_damping)
            } else {
                0.0
            },
            torsion,
            torsional_stiffness: if torsion { torsional_stiffness } else { 0.0 },
            torsional_damping: if torsion {
                c.torsional_damping.unwrap_or(body.torsional_damping)
            } else {
                0.0
            },
        });
    }
    Ok(out)
}

/// Loads a coupling file: the planetary train, the housing mesh, its
/// Craig–Bampton reduction to every interface, and the coupled model.
pub fn couple(file: &crate::scenario::housing_coupling::CouplingFile) -> Result<Coupled> {
    file.validate()?;
    let planetary = file.planetary_file()?;
    let train = planetary
        .train()
        .map_err(|e| crate::scenario::in_file(e, &file.label))?;
    let housing_file = file.housing_file()?;
    for (k, c) in file.connection.iter().enumerate() {
        if !housing_file.interface.iter().any(|i| i.name == c.seat) {
            return Err(Error::Scenario {
                file: file.label.clone(),
                message: format!(
                    "connection[{k}].seat = \"{}\" is not an [[interface]] of the housing or this file (interfaces: {})",
                    c.seat,
                    housing_file
                        .interface
                        .iter()
                        .map(|i| i.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
    }
    let connections = resolve_connections(file, &train.params)?;
    let h = super::load(&housing_file)?;
    let reduction = super::reduce_of(&h, &housing_file)?;
    let model = CoupledModel::new(&train, &reduction, &connections, file.housing_damping_ratio)
        .map_err(|e| crate::scenario::in_file(e, &file.label))?;
    Ok(Coupled {
        planetary,
        train,
        fe_nodes: h.model.positions.len(),
        fe_dofs: h.model.n_dof,
        housing_file,
        reduction,
        housing: h,
        model,
    })
}

/// The coupled modes of a coupling file (`[modes] count`).
pub fn couple_modes(
    file: &crate::scenario::housing_coupling::CouplingFile,
) -> Result<CoupledModes> {
    let c = couple(file)?;
    coupled_modes(&c.model, &c.train, &c.reduction, file.modes.count)
}

/// The coupled transient of a coupling file (the planetary file's `[time]` and
/// `[solver]`, with this file's `[time]` overrides).
pub fn couple_time(
    file: &crate::scenario::housing_coupling::CouplingFile,
    monitor: &dyn Monitor,
) -> Result<CoupledTransient> {
    let c = couple(file)?;
    let settings = c
        .planetary
        .transient_settings()
        .map_err(|e| crate::scenario::in_file(e, &file.label))?;
    coupled_transient(&c.model, &settings, monitor)
}

/// Result of [`couple_analysis`]: the coupled modes and, when asked for, the transient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledAnalysis {
    /// FE nodes of the housing mesh.
    pub fe_nodes: usize,
    /// FE DOFs of the housing.
    pub fe_dofs: usize,
    /// The connections as built.
    pub connections: Vec<Connection>,
    /// The coupled modes.
    pub modes: CoupledModes,
    /// The coupled transient.
    pub time: Option<CoupledTransient>,
}

impl Tables for CoupledAnalysis {
    fn tables(&self) -> Vec<(String, Table)> {
        let mut t = self.modes.tables();
        if let Some(time) = &self.time {
            t.extend(time.tables());
        }
        t
    }
}

/// The coupled modes and (with `time`) the transient of a coupling file; the
/// loaded [`Coupled`] comes back too, for mode-shape output.
pub fn couple_analysis(
    file: &crate::scenario::housing_coupling::CouplingFile,
    time: bool,
    monitor: &dyn Monitor,
) -> Result<(CoupledAnalysis, Coupled)> {
    let c = couple(file)?;
    let modes = coupled_modes(&c.model, &c.train, &c.reduction, file.modes.count)?;
    let time = if time {
        let settings = c
            .planetary
            .transient_settings()
            .map_err(|e| crate::scenario::in_file(e, &file.label))?;
        Some(coupled_transient(&c.model, &settings, monitor)?)
    } else {
        None
    };
    Ok((
        CoupledAnalysis {
            fe_nodes: c.fe_nodes,
            fe_dofs: c.fe_dofs,
            connections: c.model.connections.clone(),
            modes,
            time,
        },
        c,
    ))
}
