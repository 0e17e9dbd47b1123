//! Flexible bodies: super-elements with a full mass matrix (a Craig–Bampton
//! reduced housing, or any condensed structure).
//!
//! ```text
//! coordinates p (r of them, named body.coordinate), all free
//! M_f p'' + C_f p' + K_f p = F_p        M_f full, symmetric positive definite [kg, kg·m, kg·m²]
//!                                       K_f symmetric positive semi-definite [N/m, N, N·m/rad]
//!                                       C_f symmetric positive semi-definite [N·s/m, …]
//! ```
//! In an [`Assembly`](super::Assembly) the coordinates follow those of the
//! bodies added before, `M_f` becomes a full block of the assembly's mass
//! matrix ([`StructuralSystem::mass_matrix`](crate::system::StructuralSystem::mass_matrix)
//! then is not diagonal; [`FirstOrder`](crate::system::FirstOrder) factorises it by
//! Cholesky, Newmark by LU), and `K_f`, `C_f` are stamped once into the
//! assembly's linear matrices like any linear element. Other bodies connect to
//! the flexible body's coordinates (e.g. its master nodes' `ux … rz`) through
//! ordinary force elements, by the [`DofId`](super::DofId)s of
//! [`AssemblyBuilder::flexible_dofs`](super::AssemblyBuilder::flexible_dofs).
use crate::system::DenseMatrix;
use crate::{Error, Result};

/// A flexible body of `r` coordinates (see the module docs).
///
/// | symbol | field | unit | range |
/// |---|---|---|---|
/// | `M_f` | `mass` | kg, kg·m, kg·m² (by coordinate pair) | `r × r`, symmetric, positive definite |
/// | `K_f` | `stiffness` | N/m, N, N·m/rad | `r × r`, symmetric, no negative eigenvalue |
/// | `C_f` | `damping` | N·s/m, N·s, N·m·s/rad | `r × r`, symmetric |
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleBody {
    /// Name, unique among bodies and flexible bodies; coordinates are named `name.coordinate`.
    pub name: String,
    /// Names of the `r` coordinates (`seat_in.ux`, …, `q1`, …).
    pub coordinates: Vec<String>,
    /// `M_f` (`r × r`).
    pub mass: DenseMatrix,
    /// `K_f` (`r × r`).
    pub stiffness: DenseMatrix,
    /// `C_f` (`r × r`; zeros for an undamped body).
    pub damping: DenseMatrix,
}

/// Relative asymmetry accepted in `M_f`, `K_f`, `C_f` (round-off of a projection `Tᵀ A T`).
pub const FLEXIBLE_SYMMETRY_TOLERANCE: f64 = 1e-9;

impl FlexibleBody {
    /// Number of coordinates `r`.
    pub fn size(&self) -> usize {
        self.coordinates.len()
    }

    /// Full name of coordinate `k`: `name.coordinate`.
    pub fn coordinate_name(&self, k: usize) -> String {
        format!("{}.{}", self.name, self.coordinates[k])
    }

    /// Checks the name, the sizes, finiteness, symmetry and that `M_f` is
    /// positive definite (a Cholesky factorisation); errors name the body and matrix.
    pub fn validate(&self) -> Result<()> {
        if self.name.is_empty() || self.name.contains(char::is_whitespace) {
            return Err(Error::mechanism(format!(
                "flexible body name {:?}: must be non-empty without spaces",
                self.name
            )));
        }
        let r = self.size();
        if r == 0 {
            return Err(Error::mechanism(format!(
                "flexible body {}: has no coordinates",
                self.name
            )));
        }
        for (k, c) in self.coordinates.iter().enumerate() {
            if c.is_empty() || self.coordinates[..k].contains(c) {
                return Err(Error::mechanism(format!(
                    "flexible body {}: coordinate name {c:?} is empty or used twice",
                    self.name
                )));
            }
        }
        for (what, m) in [
            ("mass", &self.mass),
            ("stiffness", &self.stiffness),
            ("damping", &self.damping),
        ] {
            if m.rows != r || m.cols != r {
                return Err(Error::Dimension {
                    what: format!("flexible body {} {what} matrix (rows = columns)", self.name),
                    expected: r,
                    actual: if m.rows != r { m.rows } else { m.cols },
                });
            }
            if let Some(x) = m.data.iter().find(|x| !x.is_finite()) {
                return Err(Error::out_of_range(
                    &format!("flexible body {} {what} matrix entry", self.name),
                    *x,
                    "",
                    "finite",
                ));
            }
            let a = m.asymmetry();
            if a > FLEXIBLE_SYMMETRY_TOLERANCE {
                return Err(Error::out_of_range(
                    &format!(
                        "flexible body {} {what} matrix asymmetry max|a_ij − a_ji|/max|a|",
                        self.name
                    ),
                    a,
                    "",
                    &format!("<= {FLEXIBLE_SYMMETRY_TOLERANCE:e} (symmetric)"),
                ));
            }
        }
        crate::linalg::Cholesky::new(
            &self.mass,
            &format!("flexible body {} mass matrix", self.name),
        )?;
        Ok(())
    }
}

/// A flexible body of an assembly (index in the order of addition).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FlexibleId(pub(crate) u32);

impl FlexibleId {
    /// 0-based index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A flexible body of an assembly and where its coordinates start.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleRecord {
    /// The body as given.
    pub body: FlexibleBody,
    /// Index of its first coordinate in the state `q` (its coordinates are contiguous).
    pub offset: usize,
}

/// Who owns a free coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateOwner {
    /// Axis `Axis` of rigid body `BodyId`.
    Body(super::BodyId, super::Axis),
    /// Coordinate `k` of flexible body `FlexibleId`.
    Flexible(FlexibleId, usize),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{AppliedLoad, LinearSpring};
    use crate::integrate::{integrate, Method, Recorder, Span};
    use crate::system::assembly::{
        AssemblyBuilder, Axis, Body, Coupling, OutputSpec, PhaseSource, RotatingFrame, TimeLaw,
    };
    use crate::system::{FirstOrder, StructuralSystem};

    /// A two-node bar element, consistent mass: `M = m/6 [2 1; 1 2]`, `K = k [1 −1; −1 1]`.
    fn bar(name: &str, m: f64, k: f64) -> FlexibleBody {
        let mut mass = DenseMatrix::zeros(2, 2);
        let mut stiffness = DenseMatrix::zeros(2, 2);
        for i in 0..2 {
            for j in 0..2 {
                mass[(i, j)] = m / 6.0 * if i == j { 2.0 } else { 1.0 };
                stiffness[(i, j)] = k * if i == j { 1.0 } else { -1.0 };
            }
        }
        FlexibleBody {
            name: name.into(),
            coordinates: vec!["u0".into(), "u1".into()],
            mass,
            stiffness,
            damping: DenseMatrix::zeros(2, 2),
        }
    }

    #[test]
    fn a_free_bar_has_the_consistent_mass_frequency_and_oscillates_at_it() {
        // Free–free two-node bar with consistent mass: λ = 0 and λ = 12 k/m
        // (K x = λ M x for x = (1, −1): 2k = λ m/6). The full M goes through
        // FirstOrder's Cholesky; an initial state in the mode oscillates as
        // a cos(ω t) (closed form), RK4 at 400 steps per period.
        let (m, k) = (3.0, 4.0e6);
        let mut b = AssemblyBuilder::new();
        let id = b.add_flexible_body(bar("bar", m, k)).unwrap();
        let dofs = b.flexible_dofs(id).unwrap();
        assert_eq!(b.flexible_dof(id, "u1").unwrap(), dofs[1]);
        assert!(b.flexible_dof(id, "u2").is_err());
        let a = b.build().unwrap();
        assert!(a.has_full_mass());
        assert_eq!(a.dof_name(1), "bar.u1");
        assert_eq!(a.mass_matrix()[(0, 1)], m / 6.0);
        assert_eq!(a.coordinate_owner(1), CoordinateOwner::Flexible(id, 1));
        let lin = a.linearise_at(&crate::system::assembly::OperatingPoint::Reference { t: 0.0 });
        let lin = lin.unwrap().linearisation;
        let modes =
            crate::modal::generalized_eigen(&lin.mass.data, &lin.stiffness.data, 2).unwrap();
        let w = (12.0 * k / m).sqrt();
        assert_eq!(modes.frequencies_hz[0], 0.0);
        assert!((modes.frequencies_hz[1] * std::f64::consts::TAU - w).abs() < 1e-12 * w);
        let sys = FirstOrder::new(&a).unwrap();
        let amp = 1e-4;
        let period = std::f64::consts::TAU / w;
        let span = Span::new(0.0, 3.0 * period, period / 8.0);
        let mut rec = Recorder::new(a.output_names(), span.sample_count());
        integrate(
            &sys,
            &Method::Rk4 {
                step: period / 400.0,
            },
            &[amp, -amp, 0.0, 0.0],
            &span,
            &mut rec,
        )
        .unwrap();
        for (k, &t) in rec.times.iter().enumerate() {
            let exact = amp * (w * t).cos();
            let got = rec.values[k * rec.names.len()];
            assert!(
                (got - exact).abs() < 1e-8 * amp,
                "t = {t}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn flexible_bodies_connect_through_elements_and_are_validated() {
        // A rigid mass on a spring to the bar's node 1; the bar's node 0 on a spring
        // to ground: K and M as assembled by hand.
        let (m, k, mr, ks, kg) = (3.0, 4.0e6, 2.0, 1.0e6, 5.0e5);
        let mut b = AssemblyBuilder::new();
        let r = b
            .add_body(
                Body::new("mass", crate::system::assembly::DofSet::of(&[Axis::X])).with_mass(mr),
            )
            .unwrap();
        let x = b.dof(r, Axis::X).unwrap();
        let id = b.add_flexible_body(bar("bar", m, k)).unwrap();
        let d = b.flexible_dofs(id).unwrap();
        b.add_element(
            "link",
            LinearSpring::new(Coupling::new(&[(x, 1.0), (d[1], -1.0)]).unwrap(), ks, 0.0).unwrap(),
        )
        .unwrap();
        b.add_element(
            "ground",
            LinearSpring::new(Coupling::new(&[(d[0], 1.0)]).unwrap(), kg, 0.0).unwrap(),
        )
        .unwrap();
        let a = b.build().unwrap();
        let l = a.linearise();
        let k_hand = [[ks, 0.0, -ks], [0.0, k + kg, -k], [-ks, -k, k + ks]];
        let m_hand = [
            [mr, 0.0, 0.0],
            [0.0, m / 3.0, m / 6.0],
            [0.0, m / 6.0, m / 3.0],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (l.stiffness[(i, j)] - k_hand[i][j]).abs() < 1e-9 * k,
                    "K[{i},{j}]"
                );
                assert_eq!(l.mass[(i, j)], m_hand[i][j], "M[{i},{j}]");
            }
        }
        // Validation: asymmetric, indefinite, duplicate names, name clash with a body.
        let mut bad = bar("b", m, k);
        bad.mass[(0, 1)] *= 1.1;
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("asymmetry"));
        let mut bad = bar("b", m, k);
        bad.mass[(0, 0)] = -1.0;
        assert!(bad.validate().is_err());
        let mut bad = bar("b", m, k);
        bad.coordinates[1] = "u0".into();
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("used twice"));
        let mut b = AssemblyBuilder::new();
        b.add_body(Body::planar("bar", 1.0, 1.0)).unwrap();
        assert!(b.add_flexible_body(bar("bar", m, k)).is_err());
        // Gyroscopic modes need a diagonal M.
        let mut b = AssemblyBuilder::new();
        let c = b.add_body(Body::planar("carrier", 1.0, 1.0)).unwrap();
        b.add_flexible_body(bar("bar", m, k)).unwrap();
        b.set_rotating_frame(RotatingFrame {
            reference_rate: 1.0,
            bodies: vec![c],
        })
        .unwrap();
        let a = b.build().unwrap();
        let e = a
            .linearise_gyroscopic(&crate::system::assembly::OperatingPoint::Reference { t: 0.0 })
            .unwrap_err()
            .to_string();
        assert!(e.contains("diagonal mass"), "{e}");
    }

    #[test]
    fn into_builder_keeps_everything_and_remove_element_renumbers_outputs() {
        // An assembly with a reference law, a phase, a frame, elements and outputs,
        // re-opened and rebuilt unchanged: the same forces, outputs and frame speed.
        let mut b = AssemblyBuilder::new();
        b.set_reference(TimeLaw::Polynomial {
            coefficients: [0.0, 30.0, 4.0],
        })
        .unwrap();
        let g = b.add_body(Body::planar("gear", 2.0, 0.01)).unwrap();
        let h = b.add_body(Body::planar("hub", 3.0, 0.02)).unwrap();
        b.add_phase(PhaseSource::nominal(0.5, 0.1)).unwrap();
        let (gx, hx) = (b.dof(g, Axis::X).unwrap(), b.dof(h, Axis::X).unwrap());
        b.add_element(
            "s1",
            LinearSpring::new(Coupling::new(&[(gx, 1.0)]).unwrap(), 1e5, 3.0).unwrap(),
        )
        .unwrap();
        b.add_element(
            "s2",
            LinearSpring::new(Coupling::new(&[(gx, 1.0), (hx, -1.0)]).unwrap(), 2e5, 0.0).unwrap(),
        )
        .unwrap();
        b.add_element(
            "load",
            AppliedLoad::new(hx, TimeLaw::Constant(5.0)).unwrap(),
        )
        .unwrap();
        let s2 = b.element_id("s2").unwrap();
        let spec = b.element_output(s2, "force").unwrap();
        b.add_output("f2", spec).unwrap();
        b.add_output("hx", OutputSpec::Position(hx)).unwrap();
        b.set_rotating_frame(RotatingFrame {
            reference_rate: 0.25,
            bodies: vec![g],
        })
        .unwrap();
        let a = b.build().unwrap();
        let again = a.clone().into_builder().build().unwrap();
        let n = a.dofs();
        let q: Vec<f64> = (0..n).map(|i| 1e-4 * (i as f64 + 1.0)).collect();
        let v: Vec<f64> = (0..n).map(|i| 1e-2 * (i as f64 - 2.0)).collect();
        let (mut f1, mut f2) = (vec![0.0; n], vec![0.0; n]);
        a.force(0.3, &q, &v, &mut f1);
        again.force(0.3, &q, &v, &mut f2);
        assert_eq!(f1, f2);
        assert_eq!(a.frame_speed(0.3), again.frame_speed(0.3));
        assert_eq!(
            a.outputs_with(crate::system::assembly::EvalMode::Actual, 0.3, &q, &v),
            again.outputs_with(crate::system::assembly::EvalMode::Actual, 0.3, &q, &v)
        );
        // Removing s1 moves s2 up; the output of s2 follows it.
        let mut b = a.clone().into_builder();
        assert!(b.remove_element("s1").is_ok());
        let c = b.build().unwrap();
        assert_eq!(c.element_id("s2").map(|e| e.index()), Some(0));
        let out_a = a.outputs_with(crate::system::assembly::EvalMode::Actual, 0.3, &q, &v);
        let out_c = c.outputs_with(crate::system::assembly::EvalMode::Actual, 0.3, &q, &v);
        assert_eq!(out_a, out_c);
        a.force(0.3, &q, &v, &mut f1);
        c.force(0.3, &q, &v, &mut f2);
        assert!((f1[0] - f2[0] - (-1e5 * q[0] - 3.0 * v[0])).abs() < 1e-12);
        // An element an output reads cannot go; an unknown one is an error naming the others.
        let mut b = a.into_builder();
        let e = b.remove_element("s2").err().unwrap().to_string();
        assert!(e.contains("output \"f2\""), "{e}");
        let e = b.remove_element("nope").err().unwrap().to_string();
        assert!(e.contains("s1, s2, load"), "{e}");
    }
}
