//! Assembly of an FE model from a Gmsh mesh: stiffness, consistent mass,
//! clamped node sets and spring supports on named surfaces.
//!
//! ```text
//! K = Σ_e K_e + Σ_springs K_s,   M = Σ_e M_e                       [N/m], [kg]
//! DOFs: 3 per node (x, y, z), node-major, only nodes of solid elements, clamped nodes removed
//! spring support of total stiffness k_c [N/m] in global direction c on a surface of area A:
//!   K_s,ab,cc = (k_c / A) ∫_S N_a N_b dA        (consistent: a rigid translation t_c
//!                                                 stores ½ k_c t_c², the load is spread by area)
//! surface mass m [kg] on a surface of area A (a part carried by the surface, e.g. gears and
//! shafts on a bearing seat, smeared by area):
//!   M_s,ab,cc = (m / A) ∫_S N_a N_b dA   for c = x, y, z  (a rigid translation carries m)
//! surface node weights (distributing couplings): w_a = A · m_aa / Σ_b m_bb  with
//!   m_ab = ∫_S N_a N_b dA  (HRZ diagonal scaling: positive for every face type, Σ w_a = A)
//! ```
use super::gmsh::Mesh;
use super::shape::Reference;
use super::solid::{Material, SolidElement, Tabulated};
use super::sparse::{multiply, Pattern};
use crate::{Error, Result};
use std::collections::HashMap;

/// How a named surface (or node set) is supported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum SupportKind {
    /// Every node of the group clamped (all three displacements zero).
    Fixed,
    /// Springs to ground, total stiffness `[k_x, k_y, k_z]` [N/m] spread over the surface by area.
    Spring {
        /// Total stiffness per global direction [N/m], each `≥ 0`.
        stiffness: [f64; 3],
    },
}

/// A support on a physical group.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Support {
    /// Physical group name in the mesh.
    pub group: String,
    /// Clamp or springs.
    pub kind: SupportKind,
}

/// What an FE model is built from (besides the mesh).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec {
    /// Metres per mesh length unit (1 for a mesh in m, 1e-3 in mm), `> 0`.
    pub length_unit: f64,
    /// Material of each physical volume group, by group name.
    pub materials: Vec<(String, Material)>,
    /// Supports; none means free–free.
    pub supports: Vec<Support>,
    /// Masses smeared over physical surfaces: `(group, mass [kg])`, each `≥ 0`.
    pub masses: Vec<(String, f64)>,
}

/// A solid cell of the model, for output (VTK) and recovery.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Gmsh element type.
    pub gmsh_type: i32,
    /// Node indices (mesh numbering), Gmsh order.
    pub nodes: Vec<usize>,
}

/// An assembled FE model.
#[derive(Debug, Clone)]
pub struct FeModel {
    /// Node positions [m] (every mesh node, mesh numbering).
    pub positions: Vec<[f64; 3]>,
    /// First DOF of each node (`3 k`), `None` for a node outside the solid or clamped.
    pub dof_of: Vec<Option<usize>>,
    /// True for clamped nodes.
    pub clamped: Vec<bool>,
    /// Number of DOFs.
    pub n_dof: usize,
    /// Shared sparsity pattern of `K` and `M`.
    pub pattern: Pattern,
    /// Stiffness values on [`FeModel::pattern`] [N/m].
    pub stiffness: Vec<f64>,
    /// Consistent mass values on [`FeModel::pattern`] [kg].
    pub mass: Vec<f64>,
    /// Solid cells.
    pub cells: Vec<Cell>,
    /// Total volume of the solid [m³].
    pub volume: f64,
    /// Total mass `Σ ρ V` [kg].
    pub total_mass: f64,
}

/// A spring support as assembled: its index, faces `(gmsh type, nodes)` and area [m²].
type SpringFaces = (usize, Vec<(i32, Vec<usize>)>, f64);

/// A node of a surface with its area weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedNode {
    /// Node index (mesh numbering).
    pub node: usize,
    /// Weight [m²] (area share; for point or curve groups 1 per node).
    pub weight: f64,
}

impl FeModel {
    /// Assembles `K` and `M` of `mesh` with `spec`.
    pub fn assemble(mesh: &Mesh, spec: &ModelSpec) -> Result<FeModel> {
        let scale = spec.length_unit;
        let positions: Vec<[f64; 3]> = mesh
            .nodes
            .iter()
            .map(|p| [p[0] * scale, p[1] * scale, p[2] * scale])
            .collect();
        // Solid cells with their material, each volume entity in exactly one material group.
        let mut entity_material: HashMap<i32, (usize, &str)> = HashMap::new();
        for (k, (group, _)) in spec.materials.iter().enumerate() {
            let (dim, tag) = mesh.physical_group(group).ok_or_else(|| {
                Error::fem(format!(
                    "material group \"{group}\" is not a physical group of the mesh"
                ))
            })?;
            if dim != 3 {
                return Err(Error::fem(format!(
                    "material group \"{group}\" has dimension {dim}, a material needs a physical volume (3)"
                )));
            }
            for e in mesh
                .entities
                .iter()
                .filter(|e| e.dim == 3 && e.physical_tags.contains(&tag))
            {
                if let Some((_, other)) = entity_material.insert(e.tag, (k, group)) {
                    return Err(Error::fem(format!(
                        "volume entity {} is in two material groups, \"{other}\" and \"{group}\"",
                        e.tag
                    )));
                }
            }
        }
        let mut cells = Vec::new();
        let mut cell_material = Vec::new();
        let mut cell_tags = Vec::new();
        for b in mesh.blocks.iter().filter(|b| b.dim == 3) {
            let Some(&(k, _)) = entity_material.get(&b.entity) else {
                return Err(Error::fem(format!(
                    "volume entity {} has no material: give a [[material]] for a physical volume containing it",
                    b.entity
                )));
            };
            if SolidElement::of_gmsh(b.element_type).is_none() {
                return Err(Error::fem(format!(
                    "volume entity {} holds Gmsh element type {}, which is not supported \
                     (tet4 = 4, tet10 = 11, hex8 = 5, hex20 = 17, hex27 = 12)",
                    b.entity, b.element_type
                )));
            }
            for e in 0..b.len() {
                cells.push(Cell {
                    gmsh_type: b.element_type,
                    nodes: b.element(e).to_vec(),
                });
                cell_material.push(k);
                cell_tags.push(b.tags[e]);
            }
        }
        if cells.is_empty() {
            return Err(Error::fem("the mesh has no solid (3D) elements"));
        }
        let nn = mesh.nodes.len();
        let mut clamped = vec![false; nn];
        for s in &spec.supports {
            if s.kind == SupportKind::Fixed {
                for v in mesh.group_nodes(&s.group)? {
                    clamped[v] = true;
                }
            }
        }
        let mut in_solid = vec![false; nn];
        for c in &cells {
            for &v in &c.nodes {
                in_solid[v] = true;
            }
        }
        let mut dof_of = vec![None; nn];
        let mut n_dof = 0;
        for v in 0..nn {
            if in_solid[v] && !clamped[v] {
                dof_of[v] = Some(n_dof);
                n_dof += 3;
            }
        }
        if n_dof == 0 {
            return Err(Error::fem("every node of the solid is clamped"));
        }
        // Node graph: solid cells and spring-support faces.
        let mut adjacency: Vec<Vec<u32>> = vec![Vec::new(); nn];
        let mut link = |nodes: &[usize]| {
            for &b in nodes {
                let adj = &mut adjacency[b];
                for &a in nodes {
                    if !adj.contains(&(a as u32)) {
                        adj.push(a as u32);
                    }
                }
            }
        };
        for c in &cells {
            link(&c.nodes);
        }
        let spring_faces: Vec<SpringFaces> = spec
            .supports
            .iter()
            .enumerate()
            .filter(|(_, s)| matches!(s.kind, SupportKind::Spring { .. }))
            .map(|(k, s)| {
                let faces = surface_faces(mesh, &s.group)?;
                let area = faces_area(&faces, &positions)?;
                Ok((k, faces, area))
            })
            .collect::<Result<_>>()?;
        let mass_faces: Vec<SpringFaces> = spec
            .masses
            .iter()
            .enumerate()
            .map(|(k, (group, _))| {
                let faces = surface_faces(mesh, group)?;
                let area = faces_area(&faces, &positions)?;
                Ok((k, faces, area))
            })
            .collect::<Result<_>>()?;
        for (_, faces, _) in spring_faces.iter().chain(&mass_faces) {
            for (_, nodes) in faces {
                link(nodes);
            }
        }
        for adj in &mut adjacency {
            adj.sort_unstable();
        }
        let pattern = Pattern::from_node_graph(&adjacency, &dof_of, n_dof);
        drop(adjacency);
        let mut stiffness = vec![0.0; pattern.nnz()];
        let mut mass = vec![0.0; pattern.nnz()];
        let mut elements: HashMap<i32, SolidElement> = HashMap::new();
        let mut volume = 0.0;
        let mut total_mass = 0.0;
        let (mut ke, mut me, mut grad, mut x) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (ci, c) in cells.iter().enumerate() {
            let el = elements
                .entry(c.gmsh_type)
                .or_insert_with(|| SolidElement::of_gmsh(c.gmsh_type).expect("checked above"));
            let n = c.nodes.len();
            ke.resize(9 * n * n, 0.0);
            me.resize(n * n, 0.0);
            grad.resize(n, [0.0; 3]);
            x.clear();
            x.extend(c.nodes.iter().map(|&v| positions[v]));
            let material = &spec.materials[cell_material[ci]].1;
            let v = el.matrices(&x, material, cell_tags[ci], &mut ke, &mut me, &mut grad)?;
            volume += v;
            total_mass += v * material.density;
            let nd = 3 * n;
            for (b, &vb) in c.nodes.iter().enumerate() {
                let Some(db) = dof_of[vb] else { continue };
                for (a, &va) in c.nodes.iter().enumerate() {
                    let Some(da) = dof_of[va] else { continue };
                    let m_ab = me[b * n + a];
                    for j in 0..3 {
                        for i in 0..3 {
                            let p = pattern
                                .find(da + i, db + j)
                                .expect("pattern holds every element pair");
                            stiffness[p] += ke[(3 * b + j) * nd + 3 * a + i];
                            if i == j {
                                mass[p] += m_ab;
                            }
                        }
                    }
                }
            }
        }
        for (k, faces, area) in &spring_faces {
            let SupportKind::Spring { stiffness: ks } = spec.supports[*k].kind else {
                continue;
            };
            for (t, nodes) in faces {
                let m = face_mass(*t, nodes, &positions)?;
                let n = nodes.len();
                for (b, &vb) in nodes.iter().enumerate() {
                    let Some(db) = dof_of[vb] else { continue };
                    for (a, &va) in nodes.iter().enumerate() {
                        let Some(da) = dof_of[va] else { continue };
                        for c in 0..3 {
                            let p = pattern.find(da + c, db + c).ok_or_else(|| {
                                Error::fem(format!(
                                    "support \"{}\": a face node is not in the solid mesh",
                                    spec.supports[*k].group
                                ))
                            })?;
                            stiffness[p] += ks[c] / area * m[b * n + a];
                        }
                    }
                }
            }
        }
        for (k, faces, area) in &mass_faces {
            let (group, m_kg) = &spec.masses[*k];
            total_mass += m_kg;
            for (t, nodes) in faces {
                let m = face_mass(*t, nodes, &positions)?;
                let n = nodes.len();
                for (b, &vb) in nodes.iter().enumerate() {
                    let Some(db) = dof_of[vb] else { continue };
                    for (a, &va) in nodes.iter().enumerate() {
                        let Some(da) = dof_of[va] else { continue };
                        for c in 0..3 {
                            let p = pattern.find(da + c, db + c).ok_or_else(|| {
                                Error::fem(format!(
                                    "mass on \"{group}\": a face node is not in the solid mesh"
                                ))
                            })?;
                            mass[p] += m_kg / area * m[b * n + a];
                        }
                    }
                }
            }
        }
        Ok(FeModel {
            positions,
            dof_of,
            clamped,
            n_dof,
            pattern,
            stiffness,
            mass,
            cells,
            volume,
            total_mass,
        })
    }

    /// `y = K x`.
    pub fn stiffness_times(&self, x: &[f64], y: &mut [f64]) {
        multiply(&self.pattern, &self.stiffness, x, y);
    }

    /// `y = M x`.
    pub fn mass_times(&self, x: &[f64], y: &mut [f64]) {
        multiply(&self.pattern, &self.mass, x, y);
    }

    /// Dense copies of `K` and `M` (column-major `n × n`), for small models and tests.
    pub fn dense(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_dof;
        let (mut k, mut m) = (vec![0.0; n * n], vec![0.0; n * n]);
        for c in 0..n {
            for p in self.pattern.col_ptr[c]..self.pattern.col_ptr[c + 1] {
                let r = self.pattern.row_idx[p];
                k[c * n + r] = self.stiffness[p];
                m[c * n + r] = self.mass[p];
            }
        }
        (k, m)
    }

    /// Rigid-body motion vectors (3 translations, 3 rotations about `origin` [m]) on the DOFs.
    ///
    /// ```text
    /// translation c:  u_a = e_c;     rotation c:  u_a = e_c × (x_a − origin)
    /// ```
    pub fn rigid_body_modes(&self, origin: [f64; 3]) -> Vec<f64> {
        let n = self.n_dof;
        let mut r = vec![0.0; 6 * n];
        for (v, d) in self.dof_of.iter().enumerate() {
            let Some(d) = *d else { continue };
            let p = self.positions[v];
            let x = [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]];
            for c in 0..3 {
                r[c * n + d + c] = 1.0;
            }
            // e_x × x = (0, −z, y), e_y × x = (z, 0, −x), e_z × x = (−y, x, 0)
            r[3 * n + d + 1] = -x[2];
            r[3 * n + d + 2] = x[1];
            r[4 * n + d] = x[2];
            r[4 * n + d + 2] = -x[0];
            r[5 * n + d] = -x[1];
            r[5 * n + d + 1] = x[0];
        }
        r
    }

    /// Area-weighted nodes of the physical group `group` (see the module docs);
    /// a point or curve group gives weight 1 per node.
    pub fn weighted_nodes(&self, mesh: &Mesh, group: &str) -> Result<Vec<WeightedNode>> {
        let (dim, _) = mesh.physical_group(group).ok_or_else(|| {
            Error::fem(format!("no physical group named \"{group}\" in the mesh"))
        })?;
        if dim != 2 {
            return Ok(mesh
                .group_nodes(group)?
                .into_iter()
                .map(|node| WeightedNode { node, weight: 1.0 })
                .collect());
        }
        let faces = surface_faces(mesh, group)?;
        let mut w: HashMap<usize, f64> = HashMap::new();
        for (t, nodes) in &faces {
            let m = face_mass(*t, nodes, &self.positions)?;
            let n = nodes.len();
            let area: f64 = m.iter().sum();
            let diag: f64 = (0..n).map(|a| m[a * n + a]).sum();
            for (a, &v) in nodes.iter().enumerate() {
                *w.entry(v).or_insert(0.0) += area * m[a * n + a] / diag;
            }
        }
        let mut out: Vec<WeightedNode> = w
            .into_iter()
            .map(|(node, weight)| WeightedNode { node, weight })
            .collect();
        out.sort_by_key(|w| w.node);
        Ok(out)
    }
}

/// The 2D elements of the physical surface `group`: `(gmsh type, nodes)`.
fn surface_faces(mesh: &Mesh, group: &str) -> Result<Vec<(i32, Vec<usize>)>> {
    let (dim, tag) = mesh
        .physical_group(group)
        .ok_or_else(|| Error::fem(format!("no physical group named \"{group}\" in the mesh")))?;
    if dim != 2 {
        return Err(Error::fem(format!(
            "group \"{group}\" has dimension {dim}; a spring support or a surface mass needs a physical surface (2)"
        )));
    }
    let mut out = Vec::new();
    for b in mesh.group_blocks(dim, tag) {
        for e in 0..b.len() {
            out.push((b.element_type, b.element(e).to_vec()));
        }
    }
    if out.is_empty() {
        return Err(Error::fem(format!(
            "surface group \"{group}\" has no elements"
        )));
    }
    Ok(out)
}

fn faces_area(faces: &[(i32, Vec<usize>)], positions: &[[f64; 3]]) -> Result<f64> {
    let mut a = 0.0;
    for (t, nodes) in faces {
        a += face_mass(*t, nodes, positions)?.iter().sum::<f64>();
    }
    Ok(a)
}

/// `m_ab = ∫ N_a N_b dA` [m²] of one face (row-major `n × n`).
pub fn face_mass(gmsh_type: i32, nodes: &[usize], positions: &[[f64; 3]]) -> Result<Vec<f64>> {
    let r = Reference::of_gmsh(gmsh_type)
        .filter(|r| r.dim == 2)
        .ok_or_else(|| Error::fem(format!("surface element type {gmsh_type} is not supported")))?;
    let t = Tabulated::new(r, true);
    let n = nodes.len();
    let mut m = vec![0.0; n * n];
    for q in 0..t.points() {
        let (mut d1, mut d2) = ([0.0; 3], [0.0; 3]);
        for (a, &v) in nodes.iter().enumerate() {
            let g = t.dn[q * n + a];
            for c in 0..3 {
                d1[c] += positions[v][c] * g[0];
                d2[c] += positions[v][c] * g[1];
            }
        }
        let cr = [
            d1[1] * d2[2] - d1[2] * d2[1],
            d1[2] * d2[0] - d1[0] * d2[2],
            d1[0] * d2[1] - d1[1] * d2[0],
        ];
        let w = t.weights[q] * (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
        for b in 0..n {
            for a in 0..n {
                m[b * n + a] += w * t.n[q * n + a] * t.n[q * n + b];
            }
        }
    }
    Ok(m)
}
