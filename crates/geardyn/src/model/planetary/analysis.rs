//! The analyses of a planetary train with typed results: modes with their
//! classification and strain-energy split, the transient with steady-state
//! statistics, sensors, spectra and sidebands (seed 001 §5), and the Campbell
//! diagram with a run-up.
use super::kinematics::{
    fault_frequencies_hz, mesh_frequencies_hz, overall_ratio, train_kinematics, FaultFrequencies,
};
use super::modes::{modal_analysis, ModalAnalysis, ModeKind};
use super::params::SpeedProfile;
use super::train::{MeshKind, PlanetaryTrain};
use super::transient::{alias_warnings, run_transient, AliasWarning};
use crate::integrate::{Method, Monitor, Monitored, Recorder, Span, Stats};
use crate::signal::{
    amplitude_spectrum, decimate, find_peaks, point_sample, rms_envelope, series_stats,
    sideband_amplitudes, stft, usable_band_hz, Peak, SeriesStats, Sidebands, Window,
};
use crate::system::StructuralSystem;
use crate::table::{columns, Table, Tables};
use crate::{Error, Result};

/// One mode of the train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeRow {
    /// 1-based order.
    pub order: usize,
    /// Natural frequency [Hz].
    pub hz: f64,
    /// Kind found from the shape (`rotational`, `translational`, `planet`, `mixed`, `rigid-body`).
    pub kind: &'static str,
    /// Size of its group of equal frequencies.
    pub multiplicity: usize,
    /// 0-based group index.
    pub group: usize,
    /// Kinetic-energy share of the central translations [-].
    pub kinetic_central_translation: f64,
    /// Kinetic-energy share of the central rotations [-].
    pub kinetic_central_rotation: f64,
    /// Kinetic-energy share of the planets' departure from their stage mean [-].
    pub kinetic_planet_spread: f64,
    /// Strain-energy share of the gear meshes [-].
    pub strain_meshes: f64,
    /// Strain-energy share of the bearings, supports and shafts [-].
    pub strain_bearings_shafts: f64,
}

/// How many modes of each kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ModeCounts {
    /// Rotational modes.
    pub rotational: usize,
    /// Translational modes (degenerate pairs count twice).
    pub translational: usize,
    /// Planet modes.
    pub planet: usize,
    /// Mixed modes.
    pub mixed: usize,
    /// Rigid-body modes.
    pub rigid_body: usize,
}

/// Modes of the linearised train (mean mesh stiffness, flanks in contact).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModesResult {
    /// Number of coordinates.
    pub dofs: usize,
    /// `TranslationalTorsional` or `Torsional`.
    pub formulation: String,
    /// Every mode, ascending.
    pub modes: Vec<ModeRow>,
    /// Modes per kind.
    pub counts: ModeCounts,
    /// Coordinate names, in order.
    pub dof_names: Vec<String>,
    /// Names of the strain-energy elements (meshes end in `_mesh`).
    pub element_names: Vec<String>,
    /// Mass-normalised shapes: `shapes[j][i]` is coordinate `i` of mode `j`.
    pub shapes: Vec<Vec<f64>>,
    /// Strain-energy fraction of element `e` in mode `j`: `strain_energy[j][e]` [-].
    #[serde(skip)]
    pub strain_energy: Vec<Vec<f64>>,
    /// Where each body sits and which coordinates move it (for drawing the
    /// shapes on the mechanism, [`ModesResult::body_shapes`]).
    pub bodies: Vec<BodyGeometry>,
}

/// A body of the train at rest: a circle in its stage's plane.
///
/// ```text
/// centre: sun, ring, carrier (0, 0); planet n (r_c cos ψ_n, r_c sin ψ_n)   [m]
/// radius: base radius (carrier: planet-centre radius r_c)                [m]
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BodyGeometry {
    /// 1-based stage.
    pub stage: usize,
    /// `sun`, `ring`, `carrier` or `p1`, `p2`, ….
    pub name: String,
    /// Centre at rest `(x, y)` [m].
    pub centre: (f64, f64),
    /// Drawn radius [m].
    pub radius: f64,
    /// Angle `ψ` of the body's translation frame [rad]: 0 for the central
    /// members (fixed `x, y`), the planet's position angle for a planet
    /// (`ζ` radial, `η` tangential, in the carrier frame).
    pub frame_angle: f64,
    /// Indices of its translations `(x, y)` or `(ζ, η)`; `None` in the torsional form.
    pub translation: Option<(usize, usize)>,
    /// Index of its rotation coordinate `u = r θ`.
    pub rotation: usize,
}

/// One body's displacement in a mode shape, in the fixed frame.
///
/// ```text
/// (dx, dy) = R(ψ) · (q_a, q_b)   [shape units, m for a mass-normalised shape ×√kg]
/// u        = q_u = r θ           arc of the rotation at the drawn radius
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BodyShape {
    /// The body.
    pub body: BodyGeometry,
    /// Translation `(dx, dy)` in the fixed frame (0 in the torsional form).
    pub translation: (f64, f64),
    /// Rotation coordinate `u = r θ`.
    pub rotation: f64,
}

impl ModesResult {
    /// Every body's displacement in mode `mode` (0-based); empty for a mode
    /// out of range.
    pub fn body_shapes(&self, mode: usize) -> Vec<BodyShape> {
        let Some(q) = self.shapes.get(mode) else {
            return Vec::new();
        };
        let at = |i: usize| q.get(i).copied().unwrap_or(0.0);
        self.bodies
            .iter()
            .map(|b| {
                let translation = b.translation.map_or((0.0, 0.0), |(i, j)| {
                    let (a, c) = (at(i), at(j));
                    let (sn, cs) = b.frame_angle.sin_cos();
                    (a * cs - c * sn, a * sn + c * cs)
                });
                BodyShape {
                    body: b.clone(),
                    translation,
                    rotation: at(b.rotation),
                }
            })
            .collect()
    }
}

/// The bodies of `train` at rest (see [`BodyGeometry`]).
pub fn body_geometry(train: &PlanetaryTrain) -> Vec<BodyGeometry> {
    use super::params::Member;
    let mut out = Vec::new();
    for (j, (s, l)) in train.params.stages.iter().zip(&train.layout).enumerate() {
        let trans = |first: usize| (l.per_body == 3).then_some((first, first + 1));
        for m in [Member::Ring, Member::Carrier, Member::Sun] {
            out.push(BodyGeometry {
                stage: j + 1,
                name: m.name().into(),
                centre: (0.0, 0.0),
                radius: s.body(m).radius,
                frame_angle: 0.0,
                translation: trans(l.central[m.index()]),
                rotation: l.u(m),
            });
        }
        let rc = s.carrier.radius;
        for (n, &psi) in s.planet_angles.iter().enumerate() {
            out.push(BodyGeometry {
                stage: j + 1,
                name: format!("p{}", n + 1),
                centre: (rc * psi.cos(), rc * psi.sin()),
                radius: s.planet.radius,
                frame_angle: psi,
                translation: trans(l.planets[n]),
                rotation: l.planet_u(n),
            });
        }
    }
    out
}

impl Tables for ModesResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let order: Vec<f64> = self.modes.iter().map(|m| m.order as f64).collect();
        let hz: Vec<f64> = self.modes.iter().map(|m| m.hz).collect();
        let mut modes = vec![
            ("order".to_string(), order.clone()),
            ("hz".to_string(), hz.clone()),
            (
                "multiplicity".to_string(),
                self.modes.iter().map(|m| m.multiplicity as f64).collect(),
            ),
            (
                "kind_code".to_string(),
                self.modes.iter().map(|m| kind_code(m.kind)).collect(),
            ),
        ];
        for (i, name) in self.dof_names.iter().enumerate() {
            modes.push((name.clone(), self.shapes.iter().map(|s| s[i]).collect()));
        }
        let mut energy = vec![("order".to_string(), order), ("hz".to_string(), hz)];
        for (e, name) in self.element_names.iter().enumerate() {
            energy.push((
                name.clone(),
                self.strain_energy.iter().map(|r| r[e]).collect(),
            ));
        }
        vec![
            ("modes".into(), columns(modes)),
            ("strain_energy".into(), columns(energy)),
        ]
    }
}

/// Numeric code of a mode kind in `modes.csv`: 0 rigid body, 1 rotational,
/// 2 translational, 3 planet, 4 mixed.
pub fn kind_code(kind: &str) -> f64 {
    match kind {
        "rigid-body" => 0.0,
        "rotational" => 1.0,
        "translational" => 2.0,
        "planet" => 3.0,
        _ => 4.0,
    }
}

/// Modes, their classification and strain-energy split (see [`modal_analysis`]).
pub fn modes(train: &PlanetaryTrain) -> Result<ModesResult> {
    let a = modal_analysis(train)?;
    Ok(modes_result(train, &a))
}

/// The typed result of a finished modal analysis.
pub fn modes_result(train: &PlanetaryTrain, a: &ModalAnalysis) -> ModesResult {
    let n = train.dofs();
    let elements = a.strain_energy.element_names.clone();
    let nm = a.modes.mode_count();
    let strain: Vec<Vec<f64>> = (0..nm)
        .map(|j| {
            (0..elements.len())
                .map(|e| a.strain_energy.fraction(j, e).unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let mut rows = Vec::with_capacity(nm);
    let mut counts = ModeCounts::default();
    for (j, c) in a.classified.iter().enumerate() {
        let (mut mesh, mut other) = (0.0, 0.0);
        for (e, name) in elements.iter().enumerate() {
            if name.ends_with("_mesh") {
                mesh += strain[j][e];
            } else {
                other += strain[j][e];
            }
        }
        match c.kind {
            ModeKind::Rotational => counts.rotational += 1,
            ModeKind::Translational => counts.translational += 1,
            ModeKind::Planet => counts.planet += 1,
            ModeKind::Mixed => counts.mixed += 1,
            ModeKind::RigidBody => counts.rigid_body += 1,
        }
        rows.push(ModeRow {
            order: j + 1,
            hz: c.hz,
            kind: c.kind.name(),
            multiplicity: c.multiplicity,
            group: c.group,
            kinetic_central_translation: c.measures.central_translation,
            kinetic_central_rotation: c.measures.central_rotation,
            kinetic_planet_spread: c.measures.planet_spread,
            strain_meshes: mesh,
            strain_bearings_shafts: other,
        });
    }
    ModesResult {
        dofs: n,
        formulation: format!("{:?}", train.params.formulation),
        modes: rows,
        counts,
        dof_names: (0..n).map(|i| train.dof_name(i)).collect(),
        element_names: elements,
        shapes: (0..nm)
            .map(|j| a.modes.shape(j).unwrap_or(&[]).to_vec())
            .collect(),
        strain_energy: strain,
        bodies: body_geometry(train),
    }
}

/// Settings of the transient (seed 001 §5).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TransientSettings {
    /// Input speed [rpm].
    pub speed_rpm: f64,
    /// End time \[s\].
    pub duration: f64,
    /// Start of the steady-state window \[s\].
    pub steady_after: f64,
    /// Virtual accelerometer rate [Hz] (seed: 512).
    pub sensor_rate_hz: f64,
    /// Rate of the spectra [Hz] (the record is at `oversample ×` this).
    pub output_rate_hz: f64,
    /// Oversampling factor before the anti-alias decimation (1 = none).
    pub oversample: usize,
    /// Integrator.
    pub method: Method,
}

/// Statistics of one channel over the steady window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelStats {
    /// Output name.
    pub channel: String,
    /// Range, mean and RMS.
    #[serde(flatten)]
    pub stats: SeriesStats,
}

/// Statistics of one mesh force over the steady window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshForceStats {
    /// Output name (`s1_p2_sun_mesh_force`).
    pub channel: String,
    /// Range, mean and RMS [N].
    #[serde(flatten)]
    pub stats: SeriesStats,
    /// Fraction of the steady samples with the mesh in its gap `|δ| ≤ b` [-].
    pub contact_loss_fraction: f64,
}

/// Sidebands of one stage's mesh frequency, spaced by the sun's speed relative to the carrier.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageSidebands {
    /// 1-based stage.
    pub stage: usize,
    /// Mesh frequency [Hz].
    pub mesh_hz: f64,
    /// Sideband spacing `|f_s − f_c|` [Hz].
    pub spacing_hz: f64,
    /// Carrier line and two orders each side.
    #[serde(flatten)]
    pub sidebands: Sidebands,
}

/// Spectral lines of one channel (anti-alias decimated, Hann).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelSpectrum {
    /// Output name.
    pub channel: String,
    /// Up to six largest lines within the filter's flat band.
    pub peaks: Vec<Peak>,
    /// Mesh-frequency sidebands per stage.
    pub mesh_sidebands: Vec<StageSidebands>,
}

/// The transient of the train at constant speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TransientResult {
    /// Input speed [rpm].
    pub speed_rpm: f64,
    /// Output speed [rpm].
    pub output_speed_rpm: f64,
    /// Mesh frequency of every stage [Hz].
    pub mesh_hz: Vec<f64>,
    /// Sun, planet and ring fault frequencies of every stage.
    pub fault_hz: Vec<FaultFrequencies>,
    /// Integrator.
    pub method: &'static str,
    /// Work counters.
    pub stats: Stats,
    /// Start of the steady window \[s\].
    pub steady_after_s: f64,
    /// Virtual accelerometer rate [Hz].
    pub sensor_rate_hz: f64,
    /// Rate of the record [Hz].
    pub record_rate_hz: f64,
    /// Rate of the spectra [Hz].
    pub spectra_rate_hz: f64,
    /// Mesh frequencies the sensor rate cannot resolve.
    pub alias_warnings: Vec<AliasWarning>,
    /// Steady statistics of the input, output and ring-sensor accelerations at the record rate.
    pub steady: Vec<ChannelStats>,
    /// The ring sensors point-sampled at the sensor rate (no anti-alias filter, as the bench).
    pub sensors: Vec<ChannelStats>,
    /// The ring sensors anti-alias filtered to the spectra rate.
    pub sensors_filtered: Vec<ChannelStats>,
    /// Steady statistics of every mesh force.
    pub mesh_forces: Vec<MeshForceStats>,
    /// Spectral lines and sidebands of each acceleration channel.
    pub spectra: Vec<ChannelSpectrum>,
    /// The whole record: `t` and every output.
    #[serde(skip)]
    pub record: Table,
    /// The point-sampled ring sensors over the steady window.
    #[serde(skip)]
    pub sensor_series: Table,
    /// The amplitude spectra (`hz` and one column per channel).
    #[serde(skip)]
    pub spectrum_table: Table,
}

impl Tables for TransientResult {
    fn tables(&self) -> Vec<(String, Table)> {
        vec![
            ("time".into(), self.record.clone()),
            ("sensors".into(), self.sensor_series.clone()),
            ("spectra".into(), self.spectrum_table.clone()),
        ]
    }
}

/// Name of a mesh's force output (`s1_p2_sun_mesh_force`).
pub fn mesh_force_name(stage: usize, planet: usize, kind: MeshKind) -> String {
    let tag = if kind == MeshKind::SunPlanet {
        "sun"
    } else {
        "ring"
    };
    format!("s{}_p{}_{}_mesh_force", stage + 1, planet, tag)
}

/// Runs the transient and reduces it (seed 001 §5.2, Figs. 8–9).
pub fn transient(
    train: &PlanetaryTrain,
    settings: &TransientSettings,
    monitor: &dyn Monitor,
) -> Result<TransientResult> {
    let oversample = settings.oversample.max(1);
    let fs = settings.output_rate_hz * oversample as f64;
    let span = Span::new(0.0, settings.duration, 1.0 / fs);
    let mesh_hz = mesh_frequencies_hz(&train.params, settings.speed_rpm);
    let warnings = alias_warnings(&mesh_hz, settings.sensor_rate_hz);
    let mut rec = Recorder::new(train.output_names(), span.sample_count());
    let outcome = {
        let mut obs = Monitored {
            inner: &mut rec,
            monitor,
            label: "transient",
        };
        run_transient(train, &settings.method, &span, &mut obs)?
    };
    let record = Table::from_recorder(&rec);
    if !outcome.status.is_completed() {
        return Err(Error::Run {
            what: "planetary time".into(),
            status: outcome.status,
            samples: Box::new(record),
        });
    }
    let times: Vec<f64> = rec.times.clone();
    let k0 = times
        .iter()
        .position(|&t| t >= settings.steady_after)
        .unwrap_or(0);
    let k0_spectra = k0.div_ceil(oversample);
    let fs_spectra = settings.output_rate_hz;
    let stages = train.params.stages.len();
    let kin = train_kinematics(&train.params);
    let column = |name: &str| record.column(name).unwrap_or(&[]).to_vec();
    let mut channels = vec!["input_acc".to_string(), "output_acc".into()];
    channels.extend((1..=stages).map(|j| format!("s{j}_ring_sensor_acc")));
    let band = usable_band_hz(fs_spectra, oversample);
    let mut steady = Vec::new();
    let mut spectra = Vec::new();
    let mut spectrum_cols: Vec<(String, Vec<f64>)> = Vec::new();
    for ch in &channels {
        let x = column(ch);
        steady.push(ChannelStats {
            channel: ch.clone(),
            stats: series_stats(&x[k0..]),
        });
        let xd = decimate(&x, oversample)
            .map_err(|e| Error::from(e).context(format!("planetary time: decimation of {ch}")))?;
        let sp = amplitude_spectrum(
            &xd[k0_spectra.min(xd.len())..],
            fs_spectra,
            Window::Hann,
            true,
        )
        .map_err(|e| Error::from(e).context(format!("planetary time: spectrum of {ch}")))?;
        let peaks: Vec<Peak> = find_peaks(&sp, 12, 5.0)
            .into_iter()
            .filter(|p| p.frequency_hz <= band)
            .take(6)
            .collect();
        let mut sbs = Vec::new();
        for (j, &fm) in mesh_hz.iter().enumerate() {
            let spacing = (kin[j].sun - kin[j].carrier).abs() * settings.speed_rpm / 60.0;
            if let Ok(sb) = sideband_amplitudes(&sp, fm, spacing, 2) {
                sbs.push(StageSidebands {
                    stage: j + 1,
                    mesh_hz: fm,
                    spacing_hz: spacing,
                    sidebands: sb,
                });
            }
        }
        spectra.push(ChannelSpectrum {
            channel: ch.clone(),
            peaks,
            mesh_sidebands: sbs,
        });
        if spectrum_cols.is_empty() {
            spectrum_cols.push(("hz".into(), sp.frequencies_hz.clone()));
        }
        spectrum_cols.push((ch.clone(), sp.amplitude.clone()));
    }
    // Sensors at the bench's rate: point sampling (as the bench) and filtered.
    let mut sensors = Vec::new();
    let mut sensors_filtered = Vec::new();
    let mut sensor_cols: Vec<(String, Vec<f64>)> = Vec::new();
    for j in 1..=stages {
        let ch = format!("s{j}_ring_sensor_acc");
        let x = column(&ch);
        let xs = point_sample(&x[k0..], fs, settings.sensor_rate_hz);
        sensors.push(ChannelStats {
            channel: ch.clone(),
            stats: series_stats(&xs),
        });
        let xd = decimate(&x, oversample)
            .map_err(|e| Error::from(e).context(format!("planetary time: decimation of {ch}")))?;
        sensors_filtered.push(ChannelStats {
            channel: ch.clone(),
            stats: series_stats(&xd[k0_spectra.min(xd.len())..]),
        });
        if sensor_cols.is_empty() {
            sensor_cols.push((
                "t".into(),
                (0..xs.len())
                    .map(|k| times[k0] + k as f64 / settings.sensor_rate_hz)
                    .collect(),
            ));
        }
        sensor_cols.push((ch, xs));
    }
    let mut mesh_forces = Vec::new();
    for m in &train.meshes {
        let name = mesh_force_name(m.stage, m.planet, m.kind);
        let x = column(&name);
        let dte = column(&name.replace("_mesh_force", "_dte"));
        let b = m.backlash.half_clearance;
        let loss = dte[k0..].iter().filter(|d| d.abs() <= b && b > 0.0).count() as f64
            / (dte.len() - k0).max(1) as f64;
        mesh_forces.push(MeshForceStats {
            channel: name,
            stats: series_stats(&x[k0..]),
            contact_loss_fraction: loss,
        });
    }
    Ok(TransientResult {
        speed_rpm: settings.speed_rpm,
        output_speed_rpm: settings.speed_rpm / overall_ratio(&train.params),
        fault_hz: fault_frequencies_hz(&train.params, settings.speed_rpm),
        mesh_hz,
        method: settings.method.name(),
        stats: outcome.stats,
        steady_after_s: settings.steady_after,
        sensor_rate_hz: settings.sensor_rate_hz,
        record_rate_hz: fs,
        spectra_rate_hz: fs_spectra,
        alias_warnings: warnings,
        steady,
        sensors,
        sensors_filtered,
        mesh_forces,
        spectra,
        record,
        sensor_series: columns(sensor_cols),
        spectrum_table: columns(spectrum_cols),
    })
}

/// Settings of the Campbell diagram and run-up.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CampbellSettings {
    /// Highest input speed of the diagram [rpm].
    pub max_speed_rpm: f64,
    /// Mesh harmonics drawn.
    pub harmonics: usize,
    /// Highest natural frequency drawn [Hz].
    pub max_frequency_hz: f64,
    /// Run-up start speed [rpm].
    pub runup_from_rpm: f64,
    /// Run-up end speed [rpm].
    pub runup_to_rpm: f64,
    /// Run-up duration \[s\].
    pub runup_duration: f64,
    /// Sample rate of the run-up record [Hz].
    pub output_rate_hz: f64,
    /// Integrator of the run-up.
    pub method: Method,
}

/// A natural frequency drawn on the diagram (one per degenerate group).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NaturalLine {
    /// Frequency [Hz].
    pub hz: f64,
    /// Mode kind.
    pub kind: &'static str,
}

/// A crossing `k · f_m,j(n) = f_i` of a mesh order with a natural frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// 1-based stage.
    pub stage: usize,
    /// Mesh harmonic `k`.
    pub harmonic: usize,
    /// The natural frequency [Hz].
    pub mode_hz: f64,
    /// Index into [`CampbellResult::natural`].
    pub mode_index: usize,
    /// Its kind.
    pub kind: &'static str,
    /// Input speed of the crossing `n = 60 f_i / (k ω_m/Ω_in)` [rpm].
    pub speed_rpm: f64,
}

/// The largest RMS of a ring sensor during the run-up.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunupPeak {
    /// Channel (`s1_ring_sensor_rms`).
    pub channel: String,
    /// 1-based stage.
    pub stage: usize,
    /// Largest 50 ms RMS [m/s²].
    pub max_rms: f64,
    /// Input speed there [rpm].
    pub at_speed_rpm: f64,
}

/// The run-up part of the Campbell analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Runup {
    /// Start speed [rpm].
    pub from_rpm: f64,
    /// End speed [rpm].
    pub to_rpm: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Work counters.
    pub stats: Stats,
    /// Largest RMS per ring sensor.
    pub peaks: Vec<RunupPeak>,
}

/// Campbell diagram (natural frequencies at mean stiffness against mesh
/// orders) and a slow run-up's RMS envelope of the ring sensors.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CampbellResult {
    /// Highest input speed of the diagram [rpm].
    pub max_speed_rpm: f64,
    /// Mesh harmonics drawn.
    pub harmonics: usize,
    /// Natural frequencies up to the settings' limit.
    pub natural: Vec<NaturalLine>,
    /// Mesh frequency per input speed of every stage [Hz/rpm].
    pub mesh_orders_hz_per_rpm: Vec<f64>,
    /// Crossings below the highest speed.
    pub crossings: Vec<Crossing>,
    /// The run-up.
    pub runup: Runup,
    /// Waterfall (short-time spectra against speed) and order tracks of every
    /// stage's ring sensor during the run-up.
    pub waterfalls: Vec<RunupWaterfall>,
    /// RMS envelope: `speed_rpm` and one `s{j}_ring_sensor_rms` column per stage.
    #[serde(skip)]
    pub envelope: Table,
}

impl CampbellResult {
    /// The rows of `campbell.csv`: every (stage, mesh harmonic, natural line)
    /// pair with its crossing speed (see [`CampbellRow`]), stage-major.
    pub fn rows(&self) -> Vec<CampbellRow> {
        let mut rows = Vec::new();
        for (j, per_rpm) in self.mesh_orders_hz_per_rpm.iter().enumerate() {
            for h in 1..=self.harmonics {
                for (i, line) in self.natural.iter().enumerate() {
                    let n = line.hz / (h as f64 * per_rpm);
                    rows.push(CampbellRow {
                        stage: j + 1,
                        harmonic: h,
                        order_hz_per_rpm: h as f64 * per_rpm,
                        mode_index: i,
                        mode_hz: line.hz,
                        mode_kind: line.kind,
                        crossing_speed_rpm: (n <= self.max_speed_rpm).then_some(n),
                    });
                }
            }
        }
        rows
    }
}

/// One row of the Campbell table: the order line `f = h · f_m,j(n)` of stage
/// `j`'s mesh harmonic `h` against one natural line `f_i`.
///
/// ```text
/// f_m,j(n) = n · order_hz_per_rpm / h          [Hz], n input speed [rpm]
/// crossing_speed_rpm = f_i / order_hz_per_rpm   [rpm], if ≤ max_speed_rpm
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CampbellRow {
    /// 1-based stage.
    pub stage: usize,
    /// Mesh harmonic `h`.
    pub harmonic: usize,
    /// Slope of the order line `h · f_m,j / n` [Hz/rpm].
    pub order_hz_per_rpm: f64,
    /// Index into [`CampbellResult::natural`].
    pub mode_index: usize,
    /// The natural frequency [Hz].
    pub mode_hz: f64,
    /// Its kind (`rotational`, `translational`, `planet`, `mixed`).
    pub mode_kind: &'static str,
    /// Input speed where the order line crosses it [rpm]; `None` above the
    /// diagram's highest speed.
    pub crossing_speed_rpm: Option<f64>,
}

/// Frame length of the run-up waterfall \[s\] (512 samples at 8192 Hz:
/// bins of 16 Hz).
pub const WATERFALL_FRAME_S: f64 = 0.0625;
/// Overlap of the run-up waterfall's frames [-].
pub const WATERFALL_OVERLAP: f64 = 0.75;

/// Amplitude of one mesh order along the run-up.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderTrack {
    /// 1-based stage of the mesh.
    pub stage: usize,
    /// Mesh harmonic `h`.
    pub harmonic: usize,
    /// Tracked frequency `h · f_m,j(n_m)` at each frame [Hz].
    pub hz: Vec<f64>,
    /// Amplitude there ([`crate::signal::Stft::order_track`]); `NaN` above Nyquist [m/s²].
    pub amplitude: Vec<f64>,
    /// Largest finite amplitude of the track [m/s²].
    pub peak_amplitude: f64,
    /// Input speed at that frame [rpm].
    pub peak_speed_rpm: f64,
    /// Tracked frequency at that frame [Hz].
    pub peak_hz: f64,
}

/// Waterfall of one channel during the run-up: Hann-windowed short-time
/// amplitude spectra ([`crate::signal::stft`], frames of
/// [`WATERFALL_FRAME_S`], overlap [`WATERFALL_OVERLAP`], mean removed) with the
/// input speed at each frame centre, and the mesh-order tracks.
///
/// ```text
/// amplitude[m][k] = c_k · |Σ_n x[m·hop+n] w[n] e^{-2πikn/N}| / Σ w   [m/s²]
/// speed_rpm[m]    = n(t_m),   t_m = (m·hop + N/2)/fs                  [rpm]
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunupWaterfall {
    /// Output name (`s1_ring_sensor_acc`).
    pub channel: String,
    /// Frame length \[samples\].
    pub frame_len: usize,
    /// Hop \[samples\].
    pub hop: usize,
    /// Window (`hann`).
    pub window: &'static str,
    /// Frame centre times \[s\].
    pub time_s: Vec<f64>,
    /// Input speed at each frame centre [rpm].
    pub speed_rpm: Vec<f64>,
    /// Bin frequencies [Hz].
    pub frequencies_hz: Vec<f64>,
    /// Peak amplitude of frame `m`, bin `k` [m/s²].
    #[serde(skip)]
    pub amplitude: Vec<Vec<f64>>,
    /// Every stage's mesh harmonics `1 … harmonics` tracked.
    pub tracks: Vec<OrderTrack>,
}

impl RunupWaterfall {
    /// The matrix in long form: `t_s`, `speed_rpm`, `hz`, `amplitude` (one row
    /// per frame and bin, frames outer).
    pub fn long_table(&self) -> Table {
        let bins = self.frequencies_hz.len();
        let mut cols: [Vec<f64>; 4] = Default::default();
        for (m, row) in self.amplitude.iter().enumerate() {
            for (k, a) in row.iter().enumerate().take(bins) {
                cols[0].push(self.time_s[m]);
                cols[1].push(self.speed_rpm[m]);
                cols[2].push(self.frequencies_hz[k]);
                cols[3].push(*a);
            }
        }
        let [t, n, f, a] = cols;
        columns(vec![
            ("t_s", t),
            ("speed_rpm", n),
            ("hz", f),
            ("amplitude", a),
        ])
    }

    /// The order tracks: `t_s`, `speed_rpm` and, per track, `s{j}_h{h}_hz`
    /// and `s{j}_h{h}_amplitude`.
    pub fn track_table(&self) -> Table {
        let mut cols = vec![
            ("t_s".to_string(), self.time_s.clone()),
            ("speed_rpm".to_string(), self.speed_rpm.clone()),
        ];
        for tr in &self.tracks {
            let tag = format!("s{}_h{}", tr.stage, tr.harmonic);
            cols.push((format!("{tag}_hz"), tr.hz.clone()));
            cols.push((format!("{tag}_amplitude"), tr.amplitude.clone()));
        }
        columns(cols)
    }
}

/// The waterfall of `x` (sampled at `fs` from `t = 0`, input speed `speed`
/// [rad/s] per sample) with the order tracks of every stage's mesh harmonics
/// `1 … harmonics` (`per_rpm[j]`: stage `j`'s mesh frequency per input rpm).
fn runup_waterfall(
    channel: &str,
    x: &[f64],
    speed: &[f64],
    fs: f64,
    per_rpm: &[f64],
    harmonics: usize,
) -> Result<RunupWaterfall> {
    let frame_len = ((WATERFALL_FRAME_S * fs).round() as usize).max(2);
    let s = stft(x, fs, frame_len, WATERFALL_OVERLAP, Window::Hann, true).map_err(|e| {
        Error::from(e).context(format!("planetary campbell: waterfall of {channel}"))
    })?;
    let to_rpm = 30.0 / std::f64::consts::PI;
    let speed_rpm: Vec<f64> = (0..s.times_s.len())
        .map(|m| speed.get(s.centre_index(m)).copied().unwrap_or(f64::NAN) * to_rpm)
        .collect();
    let mut tracks = Vec::new();
    for (j, per) in per_rpm.iter().enumerate() {
        let reference: Vec<f64> = speed_rpm.iter().map(|n| per * n).collect();
        for h in 1..=harmonics {
            let amplitude = s.order_track(&reference, h as f64);
            let best = amplitude
                .iter()
                .enumerate()
                .filter(|(_, a)| a.is_finite())
                .fold(None, |b: Option<(usize, f64)>, (m, &a)| {
                    if b.is_none_or(|b| a > b.1) {
                        Some((m, a))
                    } else {
                        b
                    }
                });
            let (m, peak) = best.unwrap_or((0, f64::NAN));
            tracks.push(OrderTrack {
                stage: j + 1,
                harmonic: h,
                hz: reference.iter().map(|f| h as f64 * f).collect(),
                peak_amplitude: peak,
                peak_speed_rpm: speed_rpm.get(m).copied().unwrap_or(f64::NAN),
                peak_hz: h as f64 * reference.get(m).copied().unwrap_or(f64::NAN),
                amplitude,
            });
        }
    }
    Ok(RunupWaterfall {
        channel: channel.into(),
        frame_len: s.frame_len,
        hop: s.hop,
        window: "hann",
        time_s: s.times_s,
        speed_rpm,
        frequencies_hz: s.frequencies_hz,
        amplitude: s.amplitude,
        tracks,
    })
}

impl Tables for CampbellResult {
    fn tables(&self) -> Vec<(String, Table)> {
        let c = &self.crossings;
        let mut out = vec![
            ("runup".into(), self.envelope.clone()),
            (
                "crossings".into(),
                columns(vec![
                    ("stage", c.iter().map(|x| x.stage as f64).collect()),
                    ("harmonic", c.iter().map(|x| x.harmonic as f64).collect()),
                    ("mode_hz", c.iter().map(|x| x.mode_hz).collect()),
                    ("kind_code", c.iter().map(|x| kind_code(x.kind)).collect()),
                    ("speed_rpm", c.iter().map(|x| x.speed_rpm).collect()),
                ]),
            ),
        ];
        for w in &self.waterfalls {
            let tag = w.channel.trim_end_matches("_ring_sensor_acc");
            out.push((format!("waterfall_{tag}"), w.long_table()));
            out.push((format!("order_tracks_{tag}"), w.track_table()));
        }
        out
    }
}

/// The Campbell analysis (see [`CampbellResult`]).
pub fn campbell(
    train: &PlanetaryTrain,
    settings: &CampbellSettings,
    monitor: &dyn Monitor,
) -> Result<CampbellResult> {
    let a = modal_analysis(train)?;
    let c = settings;
    let kin = train_kinematics(&train.params);
    let natural: Vec<NaturalLine> = a
        .classified
        .iter()
        .enumerate()
        .filter(|(j, m)| {
            m.hz > 0.0
                && m.hz <= c.max_frequency_hz
                && (*j == 0 || a.classified[j - 1].group != m.group)
        })
        .map(|(_, m)| NaturalLine {
            hz: m.hz,
            kind: m.kind.name(),
        })
        .collect();
    let mut crossings = Vec::new();
    for (j, k) in kin.iter().enumerate() {
        for h in 1..=c.harmonics {
            for (i, line) in natural.iter().enumerate() {
                let n = 60.0 * line.hz / (h as f64 * k.mesh);
                if n <= c.max_speed_rpm {
                    crossings.push(Crossing {
                        stage: j + 1,
                        harmonic: h,
                        mode_hz: line.hz,
                        mode_index: i,
                        kind: line.kind,
                        speed_rpm: n,
                    });
                }
            }
        }
    }
    // Run-up: a linear speed ramp, RMS of the ring sensors in 50 ms windows.
    let mut params = train.params.clone();
    let rpm = |v: f64| v * std::f64::consts::PI / 30.0;
    let (w0, w1) = (rpm(c.runup_from_rpm), rpm(c.runup_to_rpm));
    params.speed = SpeedProfile {
        initial: w0,
        ramp: (w1 - w0) / c.runup_duration,
    };
    let runup = PlanetaryTrain::new(params)?;
    let fs = c.output_rate_hz;
    let span = Span::new(0.0, c.runup_duration, 1.0 / fs);
    let mut rec = Recorder::new(runup.output_names(), span.sample_count());
    let outcome = {
        let mut obs = Monitored {
            inner: &mut rec,
            monitor,
            label: "run-up",
        };
        run_transient(&runup, &c.method, &span, &mut obs)?
    };
    if !outcome.status.is_completed() {
        return Err(Error::Run {
            what: "planetary campbell run-up".into(),
            status: outcome.status,
            samples: Box::new(Table::from_recorder(&rec)),
        });
    }
    let win = (0.05 * fs) as usize;
    let speed = rec.column("input_speed").unwrap_or_default();
    let stages = runup.params.stages.len();
    let per_rpm: Vec<f64> = kin.iter().map(|k| k.mesh / 60.0).collect();
    let mut waterfalls = Vec::with_capacity(stages);
    for j in 1..=stages {
        let ch = format!("s{j}_ring_sensor_acc");
        let x = rec.column(&ch).unwrap_or_default();
        waterfalls.push(runup_waterfall(&ch, &x, &speed, fs, &per_rpm, c.harmonics)?);
    }
    let mut env_cols: Vec<(String, Vec<f64>)> = vec![("speed_rpm".into(), Vec::new())];
    let mut peaks = Vec::new();
    for j in 1..=stages {
        let x = rec
            .column(&format!("s{j}_ring_sensor_acc"))
            .unwrap_or_default();
        let env = rms_envelope(&x, win, (win / 2).max(1), win);
        if j == 1 {
            env_cols[0].1 = env
                .iter()
                .map(|(k, _)| speed[*k] * 30.0 / std::f64::consts::PI)
                .collect();
        }
        let values: Vec<f64> = env.iter().map(|e| e.1).collect();
        if let Some((i, v)) =
            values
                .iter()
                .enumerate()
                .fold(None, |best: Option<(usize, f64)>, (i, &v)| {
                    if best.is_none_or(|b| v > b.1) {
                        Some((i, v))
                    } else {
                        best
                    }
                })
        {
            peaks.push(RunupPeak {
                channel: format!("s{j}_ring_sensor_rms"),
                stage: j,
                max_rms: v,
                at_speed_rpm: env_cols[0].1[i],
            });
        }
        env_cols.push((format!("s{j}_ring_sensor_rms"), values));
    }
    Ok(CampbellResult {
        max_speed_rpm: c.max_speed_rpm,
        harmonics: c.harmonics,
        natural,
        mesh_orders_hz_per_rpm: per_rpm,
        crossings,
        runup: Runup {
            from_rpm: c.runup_from_rpm,
            to_rpm: c.runup_to_rpm,
            duration_s: c.runup_duration,
            stats: outcome.stats,
            peaks,
        },
        waterfalls,
        envelope: columns(env_cols),
    })
}
