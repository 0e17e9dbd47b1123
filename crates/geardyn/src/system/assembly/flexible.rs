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
