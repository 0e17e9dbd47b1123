//! The builder and the assembled model.
use super::body::{Axis, Body, Constraint};
use super::context::{
    Context, Coordinates, EvalMode, Forces, Jacobian, PhaseSource, PhaseValue, ReferenceState,
    TangentRule,
};
use super::flexible::{CoordinateOwner, FlexibleBody, FlexibleId, FlexibleRecord};
use super::force_element::{ForceElement, LinearStamp};
use super::frame::RotatingFrame;
use super::handles::{BodyDofs, BodyId, DofId, ElementId, OutputId, PhaseId};
use super::time_law::TimeLaw;
use crate::system::jacobian::{position_step, velocity_step};
use crate::system::{DenseMatrix, Linearisation, StructuralSystem};
use crate::{Error, Result};
use std::cell::RefCell;
use std::sync::Arc;

/// What an output channel reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutputSpec {
    /// Position of a coordinate [m or rad].
    Position(DofId),
    /// Velocity of a coordinate [m/s or rad/s].
    Velocity(DofId),
    /// Acceleration of a coordinate [m/s² or rad/s²].
    Acceleration(DofId),
    /// Channel `channel` of an element (unit in the element's docs).
    Element {
        /// The element.
        element: ElementId,
        /// Index in its [`ForceElement::output_names`].
        channel: usize,
    },
    /// Reference speed `θ̇_ref(t)` [rad/s].
    ReferenceSpeed,
}

/// A body of an assembly with the handles of its coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyRecord {
    /// The body as given.
    pub body: Body,
    /// Handle of each axis the body has (indexed by [`Axis::index`]).
    pub dofs: [Option<DofId>; 6],
}

/// Collects bodies, phases, elements and outputs, then [`build`](Self::build)s
/// an [`Assembly`].
#[derive(Debug, Default)]
pub struct AssemblyBuilder {
    bodies: Vec<BodyRecord>,
    names: Vec<String>,
    masses: Vec<f64>,
    owners: Vec<CoordinateOwner>,
    flexible: Vec<FlexibleRecord>,
    constraints: Vec<Constraint>,
    constrained_names: Vec<String>,
    reference: Option<TimeLaw>,
    phases: Vec<PhaseSource>,
    elements: Vec<Arc<dyn ForceElement>>,
    element_names: Vec<String>,
    outputs: Vec<OutputSpec>,
    output_names: Vec<String>,
    frame: Option<RotatingFrame>,
}

impl AssemblyBuilder {
    /// An empty builder (reference motion `θ_ref = 0`).
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a body; its free coordinates follow those of the bodies added before.
    pub fn add_body(&mut self, body: Body) -> Result<BodyId> {
        body.validate()?;
        if self.body_id(&body.name).is_some() || self.flexible_id(&body.name).is_some() {
            return Err(Error::mechanism(format!(
                "body name {:?} is used twice",
                body.name
            )));
        }
        let id = BodyId(self.bodies.len() as u32);
        let mut dofs = [None; 6];
        for axis in body.dofs.axes() {
            let d = match &body.constraints[axis.index()] {
                Constraint::Free => {
                    self.names.push(body.dof_name(axis));
                    self.masses.push(body.dof_mass(axis));
                    self.owners.push(CoordinateOwner::Body(id, axis));
                    DofId::free(self.masses.len() - 1)
                }
                c => {
                    if let Constraint::Prescribed(law) = c {
                        law.validate(&body.dof_name(axis))?;
                    }
                    self.constraints.push(c.clone());
                    self.constrained_names.push(body.dof_name(axis));
                    DofId::constrained(self.constraints.len() - 1)
                }
            };
            dofs[axis.index()] = Some(d);
        }
        self.bodies.push(BodyRecord { body, dofs });
        Ok(id)
    }

    /// The handle of a body's coordinate; fails when the body lacks the axis.
    pub fn dof(&self, body: BodyId, axis: Axis) -> Result<DofId> {
        let r = self
            .bodies
            .get(body.index())
            .ok_or_else(|| Error::mechanism(format!("body #{} does not exist", body.index())))?;
        r.dofs[axis.index()].ok_or_else(|| {
            Error::mechanism(format!(
                "body {} has no coordinate {} (its coordinates: {})",
                r.body.name,
                axis.name(),
                r.body
                    .dofs
                    .axes()
                    .map(|a| a.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
    }

    /// Generalised masses of the free coordinates so far [kg or kg·m²].
    pub fn free_masses(&self) -> &[f64] {
        &self.masses
    }

    /// The coordinate handles of a body.
    pub fn body_dofs(&self, body: BodyId) -> Result<BodyDofs> {
        self.bodies
            .get(body.index())
            .map(|r| r.dofs)
            .ok_or_else(|| Error::mechanism(format!("body #{} does not exist", body.index())))
    }

    /// The handle of a body's coordinate, `None` when the body lacks the axis.
    pub fn try_dof(&self, body: BodyId, axis: Axis) -> Option<DofId> {
        self.bodies.get(body.index())?.dofs[axis.index()]
    }

    /// The body called `name`.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.body.name == name)
            .map(|i| BodyId(i as u32))
    }

    /// The bodies added so far.
    pub fn bodies(&self) -> &[BodyRecord] {
        &self.bodies
    }

    /// Adds a flexible body (a super-element with full `M_f`, `K_f`, `C_f`,
    /// see [`FlexibleBody`]); its coordinates, all free, follow those added
    /// before. Validates the body first.
    pub fn add_flexible_body(&mut self, body: FlexibleBody) -> Result<FlexibleId> {
        body.validate()?;
        if self.body_id(&body.name).is_some() || self.flexible_id(&body.name).is_some() {
            return Err(Error::mechanism(format!(
                "body name {:?} is used twice",
                body.name
            )));
        }
        let id = FlexibleId(self.flexible.len() as u32);
        let offset = self.masses.len();
        for k in 0..body.size() {
            self.names.push(body.coordinate_name(k));
            self.masses.push(body.mass[(k, k)]);
            self.owners.push(CoordinateOwner::Flexible(id, k));
        }
        self.flexible.push(FlexibleRecord { body, offset });
        Ok(id)
    }

    /// The flexible body called `name`.
    pub fn flexible_id(&self, name: &str) -> Option<FlexibleId> {
        self.flexible
            .iter()
            .position(|f| f.body.name == name)
            .map(|i| FlexibleId(i as u32))
    }

    /// The coordinate handles of a flexible body, in its coordinate order.
    pub fn flexible_dofs(&self, id: FlexibleId) -> Result<Vec<DofId>> {
        let r = self.flexible.get(id.index()).ok_or_else(|| {
            Error::mechanism(format!("flexible body #{} does not exist", id.index()))
        })?;
        Ok((0..r.body.size())
            .map(|k| DofId::free(r.offset + k))
            .collect())
    }

    /// The handle of the coordinate called `coordinate` (`seat_in.ux`, `q3`) of a flexible body.
    pub fn flexible_dof(&self, id: FlexibleId, coordinate: &str) -> Result<DofId> {
        let r = self.flexible.get(id.index()).ok_or_else(|| {
            Error::mechanism(format!("flexible body #{} does not exist", id.index()))
        })?;
        match r.body.coordinates.iter().position(|c| c == coordinate) {
            Some(k) => Ok(DofId::free(r.offset + k)),
            None => Err(Error::mechanism(format!(
                "flexible body {} has no coordinate {coordinate:?} (it has {} coordinates: {}, …)",
                r.body.name,
                r.body.size(),
                r.body
                    .coordinates
                    .iter()
                    .take(8)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }

    /// The flexible bodies added so far.
    pub fn flexible_bodies(&self) -> &[FlexibleRecord] {
        &self.flexible
    }

    /// Sets the reference (nominal rigid) motion `θ_ref(t)` [rad] that the
    /// nominal phases follow.
    pub fn set_reference(&mut self, law: TimeLaw) -> Result<()> {
        law.validate("reference")?;
        self.reference = Some(law);
        Ok(())
    }

    /// Adds a shared phase source.
    pub fn add_phase(&mut self, source: PhaseSource) -> Result<PhaseId> {
        if !(source.reference_rate.is_finite() && source.offset.is_finite()) {
            return Err(Error::out_of_range(
                "phase reference_rate/offset",
                source.reference_rate + source.offset,
                "",
                "finite",
            ));
        }
        if let Some((_, c)) = &source.coupling {
            for d in c.dofs() {
                self.check_dof(*d, "phase source")?;
            }
        }
        self.phases.push(source);
        Ok(PhaseId(self.phases.len() as u32 - 1))
    }

    fn check_dof(&self, d: DofId, what: &str) -> Result<()> {
        let ok = match (d.free_index(), d.constraint_index()) {
            (Some(i), _) => i < self.masses.len(),
            (_, Some(k)) => k < self.constraints.len(),
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(Error::mechanism(format!(
                "{what}: coordinate handle {d:?} does not belong to this assembly"
            )))
        }
    }

    /// Adds a force element under a unique name.
    pub fn add_element(
        &mut self,
        name: &str,
        element: impl ForceElement + 'static,
    ) -> Result<ElementId> {
        self.add_shared_element(name, Arc::new(element))
    }

    /// Adds a shared force element under a unique name.
    pub fn add_shared_element(
        &mut self,
        name: &str,
        element: Arc<dyn ForceElement>,
    ) -> Result<ElementId> {
        if self.element_names.iter().any(|n| n == name) {
            return Err(Error::mechanism(format!(
                "element name {name:?} is used twice"
            )));
        }
        for d in element.dofs() {
            self.check_dof(*d, &format!("element {name} ({})", element.kind()))?;
        }
        for p in element.phases() {
            if p.index() >= self.phases.len() {
                return Err(Error::mechanism(format!(
                    "element {name}: phase #{} does not exist (add phases first)",
                    p.index()
                )));
            }
        }
        self.elements.push(element);
        self.element_names.push(name.to_string());
        Ok(ElementId(self.elements.len() as u32 - 1))
    }

    /// The element called `name`.
    pub fn element_id(&self, name: &str) -> Option<ElementId> {
        self.element_names
            .iter()
            .position(|n| n == name)
            .map(|i| ElementId(i as u32))
    }

    /// Removes the element called `name` (e.g. a support to ground that a
    /// connection to a flexible body replaces) and returns it. The elements
    /// after it move up one place; outputs of those elements follow them, and
    /// an output of the removed element is an error (nothing is removed then).
    pub fn remove_element(&mut self, name: &str) -> Result<Arc<dyn ForceElement>> {
        let Some(k) = self.element_names.iter().position(|n| n == name) else {
            return Err(Error::mechanism(format!(
                "no element called {name:?} to remove (elements: {})",
                self.element_names.join(", ")
            )));
        };
        for (spec, out) in self.outputs.iter().zip(&self.output_names) {
            if let OutputSpec::Element { element, .. } = spec {
                if element.index() == k {
                    return Err(Error::mechanism(format!(
                        "element {name:?} cannot be removed: output {out:?} reads it"
                    )));
                }
            }
        }
        for spec in &mut self.outputs {
            if let OutputSpec::Element { element, .. } = spec {
                if element.index() > k {
                    *element = ElementId(element.0 - 1);
                }
            }
        }
        self.element_names.remove(k);
        Ok(self.elements.remove(k))
    }

    /// The output spec of element `element`'s channel `channel` (looked up by name once).
    pub fn element_output(&self, element: ElementId, channel: &str) -> Result<OutputSpec> {
        let e = &self.elements[element.index()];
        let names = e.output_names();
        match names.iter().position(|n| *n == channel) {
            Some(c) => Ok(OutputSpec::Element {
                element,
                channel: c,
            }),
            None => Err(Error::mechanism(format!(
                "element {} ({}) has no output {channel:?} (it has: {})",
                self.element_names[element.index()],
                e.kind(),
                names.join(", ")
            ))),
        }
    }

    /// Adds an output channel under a unique name.
    pub fn add_output(&mut self, name: &str, spec: OutputSpec) -> Result<OutputId> {
        if self.output_names.iter().any(|n| n == name) {
            return Err(Error::mechanism(format!(
                "output name {name:?} is used twice"
            )));
        }
        match spec {
            OutputSpec::Position(d) | OutputSpec::Velocity(d) | OutputSpec::Acceleration(d) => {
                self.check_dof(d, &format!("output {name}"))?
            }
            OutputSpec::Element { element, channel } => {
                let e = self.elements.get(element.index()).ok_or_else(|| {
                    Error::mechanism(format!("output {name}: element does not exist"))
                })?;
                if channel >= e.output_names().len() {
                    return Err(Error::mechanism(format!(
                        "output {name}: channel {channel} of a {} (it has {})",
                        e.kind(),
                        e.output_names().len()
                    )));
                }
            }
            OutputSpec::ReferenceSpeed => {}
        }
        self.outputs.push(spec);
        self.output_names.push(name.to_string());
        Ok(OutputId(self.outputs.len() as u32 - 1))
    }

    /// Puts bodies in a frame rotating at `Ω = ρ θ̇_ref(t)` (gyroscopic and
    /// centripetal terms, see [`RotatingFrame`]).
    pub fn set_rotating_frame(&mut self, frame: RotatingFrame) -> Result<()> {
        for b in &frame.bodies {
            if b.index() >= self.bodies.len() {
                return Err(Error::mechanism(format!(
                    "rotating frame: body #{} does not exist",
                    b.index()
                )));
            }
        }
        if !frame.reference_rate.is_finite() {
            return Err(Error::out_of_range(
                "rotating frame reference_rate",
                frame.reference_rate,
                "",
                "finite",
            ));
        }
        self.frame = Some(frame);
        Ok(())
    }

    /// Assembles: stamps the linear elements into one sparse matrix and
    /// checks that at least one coordinate is free.
    pub fn build(self) -> Result<Assembly> {
        let n = self.masses.len();
        if n == 0 {
            return Err(Error::mechanism(
                "assembly has no free coordinate".to_string(),
            ));
        }
        let mut stamp = DenseStamp {
            k: DenseMatrix::zeros(n, n),
            c: DenseMatrix::zeros(n, n),
            f: vec![0.0; n],
        };
        let mut dynamic = Vec::new();
        for (i, e) in self.elements.iter().enumerate() {
            if !e.stamp_linear(&mut stamp) {
                dynamic.push(i as u32);
            }
        }
        // Flexible bodies: K_f and C_f as one linear block each.
        for f in &self.flexible {
            let r = f.body.size();
            for j in 0..r {
                for i in 0..r {
                    stamp
                        .k
                        .add(f.offset + i, f.offset + j, f.body.stiffness[(i, j)]);
                    stamp
                        .c
                        .add(f.offset + i, f.offset + j, f.body.damping[(i, j)]);
                }
            }
        }
        let mut linear = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (k, c) = (stamp.k[(i, j)], stamp.c[(i, j)]);
                if k != 0.0 || c != 0.0 {
                    linear.push((i as u32, j as u32, k, c));
                }
            }
        }
        let frame = match &self.frame {
            Some(fr) => {
                let mut entries = Vec::new();
                for b in &fr.bodies {
                    let r = &self.bodies[b.index()];
                    let x = r.dofs[Axis::X.index()].and_then(|d| d.free_index());
                    let y = r.dofs[Axis::Y.index()].and_then(|d| d.free_index());
                    if let (Some(x), Some(y)) = (x, y) {
                        entries.push((x, y, self.masses[x]));
                    }
                }
                Some(FrameTerms {
                    reference_rate: fr.reference_rate,
                    entries,
                })
            }
            None => None,
        };
        let mut switching = Vec::new();
        let mut offset = 0;
        for (i, e) in self.elements.iter().enumerate() {
            let c = e.switching_count();
            if c > 0 {
                switching.push((i as u32, offset as u32, c as u32));
                offset += c;
            }
        }
        let has_constant_force = stamp.f.iter().any(|x| *x != 0.0);
        // Which elements have an analytic tangent (a property of the element,
        // not of the state): asked once at the reference configuration.
        let zero = vec![0.0; n];
        let analytic = {
            let qc = Coordinates::new(&zero, &self.constraints, 0.0, 0);
            let vc = Coordinates::new(&zero, &self.constraints, 0.0, 1);
            let reference = ReferenceState::default();
            let ctx = Context::new(0.0, EvalMode::Mean, reference, &[], &self.phases);
            dynamic
                .iter()
                .map(|&e| {
                    self.elements[e as usize].add_jacobian(
                        &ctx,
                        &qc,
                        &vc,
                        &mut Jacobian::discarding(),
                    )
                })
                .collect()
        };
        Ok(Assembly {
            bodies: self.bodies,
            names: self.names,
            masses: self.masses,
            owners: self.owners,
            flexible: self.flexible,
            frame_spec: self.frame,
            constraints: self.constraints,
            constrained_names: self.constrained_names,
            reference: self.reference.unwrap_or(TimeLaw::ZERO),
            phases: self.phases,
            elements: self.elements,
            element_names: self.element_names,
            dynamic,
            analytic,
            linear,
            constant_force: stamp.f,
            has_constant_force,
            frame,
            switching,
            switching_total: offset,
            outputs: self.outputs,
            output_names: self.output_names,
        })
    }
}

struct DenseStamp {
    k: DenseMatrix,
    c: DenseMatrix,
    f: Vec<f64>,
}

impl LinearStamp for DenseStamp {
    fn stiffness(&mut self, row: DofId, column: DofId, k: f64) {
        if let (Some(i), Some(j)) = (row.free_index(), column.free_index()) {
            self.k.add(i, j, k);
        }
    }
    fn damping(&mut self, row: DofId, column: DofId, c: f64) {
        if let (Some(i), Some(j)) = (row.free_index(), column.free_index()) {
            self.c.add(i, j, c);
        }
    }
    fn force(&mut self, dof: DofId, f: f64) {
        if let Some(i) = dof.free_index() {
            self.f[i] += f;
        }
    }
}

/// Gyroscopic and centripetal terms of the bodies in a rotating frame:
/// `(x index, y index, mass)`.
#[derive(Debug, Clone, PartialEq)]
struct FrameTerms {
    reference_rate: f64,
    entries: Vec<(usize, usize, f64)>,
}

/// A mechanism assembled from bodies and force elements.
///
/// Coordinates: the free coordinates of every body, body by body in the order
/// added, axes in the order `x, y, z, rx, ry, rz`, and those of every
/// [`FlexibleBody`] in the order added (all free, contiguous). `M` is diagonal
/// except for the full block `M_f` of each flexible body. The generalised
/// force is
/// ```text
/// F(t, q, q') = F_0 − K_lin q − C_lin q'            linear elements, stamped once
///             + Σ_e F_e(t, q, q')                   every other element
///             + Ω²(t) m (x, y) + 2 Ω(t) m (ẏ, −ẋ)   bodies in the rotating frame
/// ```
/// It implements [`StructuralSystem`], so every integrator, `modal` and
/// `identify` work on it. Cloning is cheap (elements are shared).
#[derive(Debug, Clone)]
pub struct Assembly {
    bodies: Vec<BodyRecord>,
    names: Vec<String>,
    masses: Vec<f64>,
    owners: Vec<CoordinateOwner>,
    flexible: Vec<FlexibleRecord>,
    frame_spec: Option<RotatingFrame>,
    constraints: Vec<Constraint>,
    constrained_names: Vec<String>,
    reference: TimeLaw,
    phases: Vec<PhaseSource>,
    elements: Vec<Arc<dyn ForceElement>>,
    element_names: Vec<String>,
    dynamic: Vec<u32>,
    /// Per dynamic element: has an analytic tangent.
    analytic: Vec<bool>,
    linear: Vec<(u32, u32, f64, f64)>,
    constant_force: Vec<f64>,
    has_constant_force: bool,
    frame: Option<FrameTerms>,
    switching: Vec<(u32, u32, u32)>,
    switching_total: usize,
    outputs: Vec<OutputSpec>,
    output_names: Vec<String>,
}

thread_local! {
    /// Scratch of the finite-difference tangent (4 × n), grown once per thread.
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

impl Assembly {
    /// Number of free coordinates `n`.
    pub fn free_dofs(&self) -> usize {
        self.masses.len()
    }

    /// Diagonal of `M` [kg or kg·m²] (the whole `M` unless a flexible body
    /// adds a full block: see [`has_full_mass`](Self::has_full_mass)).
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// True when a flexible body makes `M` non-diagonal.
    pub fn has_full_mass(&self) -> bool {
        self.flexible.iter().any(|f| !f.body.mass.is_diagonal())
    }

    /// The flexible bodies with the offsets of their coordinates.
    pub fn flexible_bodies(&self) -> &[FlexibleRecord] {
        &self.flexible
    }

    /// The flexible body called `name`.
    pub fn flexible_id(&self, name: &str) -> Option<FlexibleId> {
        self.flexible
            .iter()
            .position(|f| f.body.name == name)
            .map(|i| FlexibleId(i as u32))
    }

    /// Who owns free coordinate `i`: a rigid body's axis or a flexible body's coordinate.
    pub fn coordinate_owner(&self, i: usize) -> CoordinateOwner {
        self.owners[i]
    }

    /// Re-opens the assembly for more bodies and elements (the coordinate,
    /// element, phase and output handles stay valid): a model built by a
    /// builder function extended with, e.g., a flexible housing.
    pub fn into_builder(self) -> AssemblyBuilder {
        AssemblyBuilder {
            bodies: self.bodies,
            names: self.names,
            masses: self.masses,
            owners: self.owners,
            flexible: self.flexible,
            constraints: self.constraints,
            constrained_names: self.constrained_names,
            reference: Some(self.reference),
            phases: self.phases,
            elements: self.elements,
            element_names: self.element_names,
            outputs: self.outputs,
            output_names: self.output_names,
            frame: self.frame_spec,
        }
    }

    /// The bodies with their coordinate handles.
    pub fn bodies(&self) -> &[BodyRecord] {
        &self.bodies
    }

    /// The body called `name`.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.body.name == name)
            .map(|i| BodyId(i as u32))
    }

    /// Handle of a body's coordinate.
    pub fn dof(&self, body: BodyId, axis: Axis) -> Option<DofId> {
        self.bodies.get(body.index())?.dofs[axis.index()]
    }

    /// Body and axis of free coordinate `i` of a rigid body.
    ///
    /// # Panics
    /// For a coordinate of a flexible body (it has no axis): use
    /// [`coordinate_owner`](Self::coordinate_owner), which covers every coordinate.
    pub fn owner(&self, i: usize) -> (BodyId, Axis) {
        match self.owners[i] {
            CoordinateOwner::Body(b, a) => (b, a),
            CoordinateOwner::Flexible(f, k) => panic!(
                "coordinate {i} ({}) is coordinate {k} of flexible body #{}, not a body axis",
                self.names[i],
                f.index()
            ),
        }
    }

    /// Name of any coordinate (free or constrained).
    pub fn coordinate_name(&self, d: DofId) -> &str {
        match (d.free_index(), d.constraint_index()) {
            (Some(i), _) => &self.names[i],
            (_, Some(k)) => &self.constrained_names[k],
            _ => "?",
        }
    }

    /// The reference motion `θ_ref(t)`.
    pub fn reference(&self) -> &TimeLaw {
        &self.reference
    }

    /// The same assembly with another reference motion (a sweep point).
    pub fn with_reference(&self, law: TimeLaw) -> Result<Assembly> {
        law.validate("reference")?;
        let mut a = self.clone();
        a.reference = law;
        Ok(a)
    }

    /// The reference state at `t`.
    #[inline]
    pub fn reference_state(&self, t: f64) -> ReferenceState {
        ReferenceState {
            angle: self.reference.value(t),
            speed: self.reference.rate(t),
        }
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    /// Element `id`.
    pub fn element(&self, id: ElementId) -> &dyn ForceElement {
        self.elements[id.index()].as_ref()
    }

    /// Name of element `id`.
    pub fn element_name(&self, id: ElementId) -> &str {
        &self.element_names[id.index()]
    }

    /// The element called `name`.
    pub fn element_id(&self, name: &str) -> Option<ElementId> {
        self.element_names
            .iter()
            .position(|n| n == name)
            .map(|i| ElementId(i as u32))
    }

    /// The output called `name` (resolve once, then index).
    pub fn output_id(&self, name: &str) -> Option<OutputId> {
        self.output_names
            .iter()
            .position(|n| n == name)
            .map(|i| OutputId(i as u32))
    }

    /// Number of registered outputs (0: the default `q, q', q''` outputs).
    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }

    /// Rotating-frame speed `Ω(t) = ρ θ̇_ref(t)` [rad/s] (0 without a frame).
    pub fn frame_speed(&self, t: f64) -> f64 {
        match &self.frame {
            Some(f) => f.reference_rate * self.reference.rate(t),
            None => 0.0,
        }
    }

    /// The gyroscopic matrix `G` (per unit `Ω`) and centripetal matrix `K_Ω`
    /// (per unit `Ω²`) of the rotating frame (Lin & Parker 1999, Eq. 1):
    /// ```text
    /// M q'' + (C + Ω G) q' + (K − Ω² K_Ω) q = F,   per body: G = [[0, −2m], [2m, 0]],  K_Ω = diag(m, m)
    /// ```
    /// on `(x, y)` of each body in the frame [kg]; zero matrices without a frame.
    pub fn frame_matrices(&self) -> (DenseMatrix, DenseMatrix) {
        let n = self.free_dofs();
        let mut g = DenseMatrix::zeros(n, n);
        let mut k = DenseMatrix::zeros(n, n);
        if let Some(f) = &self.frame {
            for &(x, y, m) in &f.entries {
                g.add(x, y, -2.0 * m);
                g.add(y, x, 2.0 * m);
                k.add(x, x, m);
                k.add(y, y, m);
            }
        }
        (g, k)
    }

    /// The constant force `F_0` of the stamped loads [N or N·m].
    pub fn constant_force(&self) -> &[f64] {
        &self.constant_force
    }

    /// `F(t, q, q')` with the given laws (the hot path in [`EvalMode::Actual`]).
    #[inline]
    pub fn force_with(&self, t: f64, mode: EvalMode, q: &[f64], v: &[f64], f: &mut [f64]) {
        if self.has_constant_force {
            f.copy_from_slice(&self.constant_force);
        } else {
            f.iter_mut().for_each(|x| *x = 0.0);
        }
        for &(i, j, k, c) in &self.linear {
            f[i as usize] -= k * q[j as usize] + c * v[j as usize];
        }
        if let Some(fr) = &self.frame {
            let w = fr.reference_rate * self.reference.rate(t);
            if w != 0.0 {
                for &(x, y, m) in &fr.entries {
                    f[x] += m * w * w * q[x] + 2.0 * m * w * v[y];
                    f[y] += m * w * w * q[y] - 2.0 * m * w * v[x];
                }
            }
        }
        if self.dynamic.is_empty() {
            return;
        }
        match self.phases.len() {
            0 => self.dynamic_forces::<0>(t, mode, q, v, f),
            1..=4 => self.dynamic_forces::<4>(t, mode, q, v, f),
            5..=16 => self.dynamic_forces::<16>(t, mode, q, v, f),
            _ => self.dynamic_forces::<64>(t, mode, q, v, f),
        }
    }

    #[inline]
    fn dynamic_forces<const N: usize>(
        &self,
        t: f64,
        mode: EvalMode,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
    ) {
        let qc = Coordinates::new(q, &self.constraints, t, 0);
        let vc = Coordinates::new(v, &self.constraints, t, 1);
        let reference = self.reference_state(t);
        let mut cache = [PhaseValue::ZERO; N];
        let k = self.phases.len().min(N);
        for (slot, source) in cache.iter_mut().zip(&self.phases) {
            *slot = source.evaluate(&reference, &qc, &vc);
        }
        let ctx = Context::new(t, mode, reference, &cache[..k], &self.phases);
        let mut forces = Forces::new(f);
        for &e in &self.dynamic {
            self.elements[e as usize].add_force(&ctx, &qc, &vc, &mut forces);
        }
    }

    /// Runs `body` with a context at `(t, q, v)` (phases evaluated on demand).
    fn with_context<R>(
        &self,
        t: f64,
        mode: EvalMode,
        q: &[f64],
        v: &[f64],
        body: impl FnOnce(&Context, &Coordinates, &Coordinates) -> R,
    ) -> R {
        let qc = Coordinates::new(q, &self.constraints, t, 0);
        let vc = Coordinates::new(v, &self.constraints, t, 1);
        let ctx = Context::new(t, mode, self.reference_state(t), &[], &self.phases);
        body(&ctx, &qc, &vc)
    }

    /// `∂F/∂q` and `∂F/∂q'` with the given laws and dead-zone rule: analytic
    /// for the linear part and every element that has one, central
    /// differences ([`crate::system::jacobian`]) over the element's coordinates
    /// otherwise. Allocates only on a thread's first call.
    #[allow(clippy::too_many_arguments)] // the kernel's inputs and its two outputs
    pub fn tangent_with(
        &self,
        t: f64,
        mode: EvalMode,
        rule: TangentRule,
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
    ) {
        dq.data.iter_mut().for_each(|x| *x = 0.0);
        dv.data.iter_mut().for_each(|x| *x = 0.0);
        for &(i, j, k, c) in &self.linear {
            dq.add(i as usize, j as usize, -k);
            dv.add(i as usize, j as usize, -c);
        }
        if let Some(fr) = &self.frame {
            let w = fr.reference_rate * self.reference.rate(t);
            for &(x, y, m) in &fr.entries {
                dq.add(x, x, m * w * w);
                dq.add(y, y, m * w * w);
                dv.add(x, y, 2.0 * m * w);
                dv.add(y, x, -2.0 * m * w);
            }
        }
        let qc = Coordinates::new(q, &self.constraints, t, 0);
        let vc = Coordinates::new(v, &self.constraints, t, 1);
        let reference = self.reference_state(t);
        let ctx = Context::new(t, mode, reference, &[], &self.phases).with_rule(rule);
        {
            let mut jac = Jacobian::new(dq, dv);
            for (&e, &analytic) in self.dynamic.iter().zip(&self.analytic) {
                if analytic {
                    self.elements[e as usize].add_jacobian(&ctx, &qc, &vc, &mut jac);
                }
            }
        }
        if self.analytic.iter().any(|a| !a) {
            SCRATCH.with(|cell| {
                let mut scratch = cell.borrow_mut();
                let n = q.len();
                if scratch.len() < 4 * n {
                    scratch.resize(4 * n, 0.0);
                }
                for (&e, &analytic) in self.dynamic.iter().zip(&self.analytic) {
                    if !analytic {
                        self.difference_element(
                            e as usize,
                            (t, mode, rule),
                            q,
                            v,
                            dq,
                            dv,
                            &mut scratch[..4 * n],
                        );
                    }
                }
            });
        }
    }

    /// Central differences ([`crate::system::jacobian`]) of one element's force
    /// over its free coordinates, phases re-evaluated at each perturbed state.
    #[allow(clippy::too_many_arguments)]
    fn difference_element(
        &self,
        e: usize,
        (t, mode, rule): (f64, EvalMode, TangentRule),
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
        scratch: &mut [f64],
    ) {
        let n = q.len();
        let element = &self.elements[e];
        let dofs = element.dofs();
        let (qs, rest) = scratch.split_at_mut(n);
        let (vs, rest) = rest.split_at_mut(n);
        let (fp, fm) = rest.split_at_mut(n);
        qs.copy_from_slice(q);
        vs.copy_from_slice(v);
        let reference = self.reference_state(t);
        for (col, &d) in dofs.iter().enumerate() {
            let Some(j) = d.free_index() else { continue };
            if dofs[..col].contains(&d) {
                continue;
            }
            for velocity in [false, true] {
                let x = if velocity { v[j] } else { q[j] };
                let h = if velocity {
                    velocity_step(x)
                } else {
                    position_step(x)
                };
                for (sign, out) in [(1.0, &mut *fp), (-1.0, &mut *fm)] {
                    if velocity {
                        vs[j] = x + sign * h;
                    } else {
                        qs[j] = x + sign * h;
                    }
                    for r in dofs {
                        if let Some(i) = r.free_index() {
                            out[i] = 0.0;
                        }
                    }
                    let qc = Coordinates::new(qs, &self.constraints, t, 0);
                    let vc = Coordinates::new(vs, &self.constraints, t, 1);
                    let ctx = Context::new(t, mode, reference, &[], &self.phases).with_rule(rule);
                    element.add_force(&ctx, &qc, &vc, &mut Forces::new(out));
                }
                if velocity {
                    vs[j] = x;
                } else {
                    qs[j] = x;
                }
                for (ri, r) in dofs.iter().enumerate() {
                    let Some(i) = r.free_index() else { continue };
                    if dofs[..ri].contains(r) {
                        continue;
                    }
                    let value = (fp[i] - fm[i]) / (2.0 * h);
                    if velocity {
                        dv.add(i, j, value);
                    } else {
                        dq.add(i, j, value);
                    }
                }
            }
        }
    }

    /// The switching functions of every element, in element order.
    fn switching_into(&self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        match self.phases.len() {
            0 => self.switching_with::<0>(t, q, v, g),
            1..=4 => self.switching_with::<4>(t, q, v, g),
            5..=16 => self.switching_with::<16>(t, q, v, g),
            _ => self.switching_with::<64>(t, q, v, g),
        }
    }

    fn switching_with<const N: usize>(&self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        let qc = Coordinates::new(q, &self.constraints, t, 0);
        let vc = Coordinates::new(v, &self.constraints, t, 1);
        let reference = self.reference_state(t);
        let mut cache = [PhaseValue::ZERO; N];
        let k = self.phases.len().min(N);
        for (slot, source) in cache.iter_mut().zip(&self.phases) {
            *slot = source.evaluate(&reference, &qc, &vc);
        }
        let ctx = Context::new(t, EvalMode::Actual, reference, &cache[..k], &self.phases);
        for &(e, offset, count) in &self.switching {
            let (o, c) = (offset as usize, count as usize);
            self.elements[e as usize].switching_functions(&ctx, &qc, &vc, &mut g[o..o + c]);
        }
    }

    /// Every registered output at `(t, q, v)` with the laws of `mode` (accelerations zero).
    pub fn outputs_with(&self, mode: EvalMode, t: f64, q: &[f64], v: &[f64]) -> Vec<f64> {
        let a = vec![0.0; q.len()];
        let qc = Coordinates::new(q, &self.constraints, t, 0);
        let vc = Coordinates::new(v, &self.constraints, t, 1);
        let ctx = Context::new(t, mode, self.reference_state(t), &[], &self.phases);
        self.outputs
            .iter()
            .map(|spec| output_of(self, spec, &ctx, &qc, &vc, &a))
            .collect()
    }

    /// Names of the registered outputs.
    pub fn registered_output_names(&self) -> &[String] {
        &self.output_names
    }

    /// The registered output specs.
    pub fn output_specs(&self) -> &[OutputSpec] {
        &self.outputs
    }

    /// Value of output `spec` at `(t, q, v, a)`.
    pub fn output_value(&self, spec: &OutputSpec, t: f64, q: &[f64], v: &[f64], a: &[f64]) -> f64 {
        self.with_context(t, EvalMode::Actual, q, v, |ctx, qc, vc| {
            output_of(self, spec, ctx, qc, vc, a)
        })
    }
}

fn output_of(
    asm: &Assembly,
    spec: &OutputSpec,
    ctx: &Context,
    q: &Coordinates,
    v: &Coordinates,
    a: &[f64],
) -> f64 {
    match *spec {
        OutputSpec::Position(d) => q.get(d),
        OutputSpec::Velocity(d) => v.get(d),
        OutputSpec::Acceleration(d) => Coordinates::new(a, &asm.constraints, ctx.t, 2).get(d),
        OutputSpec::Element { element, channel } => {
            asm.elements[element.index()].output(ctx, q, v, channel)
        }
        OutputSpec::ReferenceSpeed => ctx.reference.speed,
    }
}

impl StructuralSystem for Assembly {
    fn dofs(&self) -> usize {
        self.masses.len()
    }

    fn dof_name(&self, i: usize) -> String {
        self.names[i].clone()
    }

    /// `M`: the diagonal of the rigid bodies' masses and inertias, with each
    /// flexible body's full block `M_f` in place.
    fn mass_matrix(&self) -> DenseMatrix {
        let mut m = DenseMatrix::from_diagonal(&self.masses);
        for f in &self.flexible {
            let r = f.body.size();
            for j in 0..r {
                for i in 0..r {
                    m[(f.offset + i, f.offset + j)] = f.body.mass[(i, j)];
                }
            }
        }
        m
    }

    #[inline]
    fn force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        self.force_with(t, EvalMode::Actual, q, v, f);
    }

    /// The Newmark iteration matrix: the tangent with every dead zone in
    /// contact ([`TangentRule::Contact`]).
    fn tangent(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        dq: &mut DenseMatrix,
        dv: &mut DenseMatrix,
    ) -> bool {
        self.tangent_with(t, EvalMode::Actual, TangentRule::Contact, q, v, dq, dv);
        true
    }

    /// The linearisation about the static equilibrium under the constant
    /// loads with mean laws ([`super::OperatingPoint::StaticEquilibrium`]);
    /// about the reference configuration `q = 0` when no equilibrium exists
    /// (a free rigid-body motion) — the mean-law tangent is the same there for
    /// every linear element and every mesh in contact.
    fn linearise(&self) -> Linearisation {
        match self.linearise_at(&super::OperatingPoint::static_equilibrium()) {
            Ok(op) => op.linearisation,
            Err(_) => {
                let n = self.free_dofs();
                let zero = vec![0.0; n];
                self.linearisation_at(0.0, EvalMode::Mean, TangentRule::Contact, &zero, &zero)
            }
        }
    }

    fn switching_count(&self) -> usize {
        self.switching_total
    }

    fn switching_functions(&self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        self.switching_into(t, q, v, g);
    }

    fn output_names(&self) -> Vec<String> {
        if self.outputs.is_empty() {
            let n = self.dofs();
            let mut names: Vec<String> = self.names.clone();
            names.extend((0..n).map(|i| format!("d_{}", self.names[i])));
            names.extend((0..n).map(|i| format!("dd_{}", self.names[i])));
            names
        } else {
            self.output_names.clone()
        }
    }

    fn outputs(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        if self.outputs.is_empty() {
            let n = q.len();
            out[..n].copy_from_slice(q);
            out[n..2 * n].copy_from_slice(v);
            out[2 * n..3 * n].copy_from_slice(a);
            return;
        }
        self.with_context(t, EvalMode::Actual, q, v, |ctx, qc, vc| {
            for (o, spec) in out.iter_mut().zip(&self.outputs) {
                *o = output_of(self, spec, ctx, qc, vc, a);
            }
        });
    }
}

impl Assembly {
    /// `M`, `C = −∂F/∂q'`, `K = −∂F/∂q` at `(t, q, v)` with the given laws and rule.
    pub fn linearisation_at(
        &self,
        t: f64,
        mode: EvalMode,
        rule: TangentRule,
        q: &[f64],
        v: &[f64],
    ) -> Linearisation {
        let n = self.free_dofs();
        let mut dq = DenseMatrix::zeros(n, n);
        let mut dv = DenseMatrix::zeros(n, n);
        self.tangent_with(t, mode, rule, q, v, &mut dq, &mut dv);
        dq.data.iter_mut().for_each(|x| *x = -*x);
        dv.data.iter_mut().for_each(|x| *x = -*x);
        Linearisation {
            mass: self.mass_matrix(),
            damping: dv,
            stiffness: dq,
        }
    }
}
