//! The mesh's geometry when it is given as triangles (the exact mesh of
//! `groovers.exact_mesh`, docs/export-mesh.md): a triangle list with a normal and a material
//! per triangle, closed at the plane's border by walls of bare base and surrounded by the base
//! ring, as the vertex grid is ([`super::geometry`]).

use super::geometry::{RING, VERTEX_BYTES};
use bytemuck::{Pod, Zeroable};
use glam::{DVec2, DVec3};

/// A triangle mesh of a surface's solid, borrowed: texture-space vertices (u, v, h), triangles
/// (indices into the vertices, counter-clockwise seen from outside the solid) and each
/// triangle's material index.
#[derive(Debug, Clone, Copy)]
pub struct TrianglesRef<'a> {
    /// Vertex positions (u, v, h).
    pub vertices: &'a [[f64; 3]],
    /// Triangles, counter-clockwise from outside.
    pub triangles: &'a [[u32; 3]],
    /// Per triangle, its material index.
    pub materials: &'a [u32],
}

/// What the shading pass reads of a vertex besides its position, byte for byte as locations 1
/// and 2 of `vs_exact` in `mesh.wgsl`: the triangle's unit normal and its material (the same
/// at its three vertices, read flat).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct VertexAttributes {
    /// The triangle's outward unit normal (world space; on a plane, texture space).
    pub normal: [f32; 3],
    /// The triangle's material index.
    pub material: u32,
}

/// Bytes of one [`VertexAttributes`].
pub(crate) const ATTRIBUTE_BYTES: usize = std::mem::size_of::<VertexAttributes>();

/// Triangles the border walls and the base ring add to a mesh's own: two a wall, two a quad
/// of the ring.
pub(crate) const EXTRA_TRIANGLES: usize = 4 * 2 + 4 * 2;

/// Bytes of the vertex buffers of a mesh of `triangles` triangles with its border walls and
/// base ring: three vertices a triangle (a triangle list, each vertex carrying its triangle's
/// normal and material), 12 bytes of position and 16 of attributes each.
pub fn triangle_geometry_bytes(triangles: usize) -> usize {
    (triangles + EXTRA_TRIANGLES) * 3 * (VERTEX_BYTES + ATTRIBUTE_BYTES)
}

/// Checks a mesh's indices, finiteness and materials against a table of `material_count`.
pub(crate) fn validate(mesh: &TrianglesRef, material_count: usize) -> Result<(), String> {
    if mesh.triangles.len() != mesh.materials.len() {
        return Err(format!(
            "{} triangles but {} triangle materials",
            mesh.triangles.len(),
            mesh.materials.len()
        ));
    }
    if mesh.vertices.iter().flatten().any(|c| !c.is_finite()) {
        return Err("the vertices must be finite".into());
    }
    let n = mesh.vertices.len();
    if let Some(t) = mesh
        .triangles
        .iter()
        .find(|t| t.iter().any(|&i| i as usize >= n))
    {
        return Err(format!("triangle {t:?} indexes past the {n} vertices"));
    }
    if let Some(m) = mesh
        .materials
        .iter()
        .find(|&&m| m as usize >= material_count)
    {
        return Err(format!(
            "a triangle has material {m}, but there are {material_count} materials"
        ));
    }
    Ok(())
}

/// The triangle list to draw: the mesh's triangles with their normals (from their vertices, in
/// f64) and materials; then, beyond the plane's rectangle (which is bare base,
/// docs/semantics.md), walls on its four sides from `bottom` up to h = 0 facing into the
/// rectangle (the bare base that ends a groove running off the edge: the mesh is clipped to
/// the rectangle's column and leaves the groove open there), of `base_material`; last, the
/// flat base ring at h = 0 around the rectangle, [`RING`] times its larger side wide. Returns
/// the positions, the attributes, and how many vertices come before the ring's (the shadow
/// casters).
pub(crate) fn triangle_geometry(
    mesh: &TrianglesRef,
    size: DVec2,
    bottom: f64,
    base_material: u32,
) -> (Vec<[f32; 3]>, Vec<VertexAttributes>, u32) {
    let count = (mesh.triangles.len() + EXTRA_TRIANGLES) * 3;
    let mut positions = Vec::with_capacity(count);
    let mut attributes = Vec::with_capacity(count);
    let mut push = |corners: [DVec3; 3], normal: DVec3, material: u32| {
        let n = normal.normalize_or(DVec3::Z).as_vec3().to_array();
        for c in corners {
            positions.push(c.as_vec3().to_array());
            attributes.push(VertexAttributes {
                normal: n,
                material,
            });
        }
    };
    for (t, &material) in mesh.triangles.iter().zip(mesh.materials) {
        let [a, b, c] = t.map(|i| DVec3::from_array(mesh.vertices[i as usize]));
        push([a, b, c], (b - a).cross(c - a), material);
    }
    let (sx, sy) = (size.x, size.y);
    let at = |x: f64, y: f64, h: f64| DVec3::new(x, y, h);
    let quad = |push: &mut dyn FnMut([DVec3; 3], DVec3, u32), q: [DVec3; 4], n: DVec3| {
        push([q[0], q[1], q[2]], n, base_material);
        push([q[0], q[2], q[3]], n, base_material);
    };
    // The walls on the sides, facing into the rectangle.
    for (q, n) in [
        ([(0.0, 0.0), (0.0, sy)], DVec3::X),
        ([(sx, 0.0), (sx, sy)], -DVec3::X),
        ([(0.0, 0.0), (sx, 0.0)], DVec3::Y),
        ([(0.0, sy), (sx, sy)], -DVec3::Y),
    ] {
        let [(x0, y0), (x1, y1)] = q;
        let corners = [
            at(x0, y0, bottom),
            at(x1, y1, bottom),
            at(x1, y1, 0.0),
            at(x0, y0, 0.0),
        ];
        quad(&mut push, corners, n);
    }
    let casters = positions_len(mesh.triangles.len() + 8);
    let r = RING * sx.max(sy);
    let inner = [
        at(0.0, 0.0, 0.0),
        at(sx, 0.0, 0.0),
        at(sx, sy, 0.0),
        at(0.0, sy, 0.0),
    ];
    let outer = [
        at(-r, -r, 0.0),
        at(sx + r, -r, 0.0),
        at(sx + r, sy + r, 0.0),
        at(-r, sy + r, 0.0),
    ];
    for k in 0..4 {
        let next = (k + 1) % 4;
        quad(
            &mut push,
            [inner[k], outer[k], outer[next], inner[next]],
            DVec3::Z,
        );
    }
    (positions, attributes, casters)
}

fn positions_len(triangles: usize) -> u32 {
    (triangles * 3) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_carry_their_normals_and_materials_then_walls_and_ring() {
        let vertices = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, -0.5],
        ];
        let triangles = [[0, 1, 2], [0, 3, 1]];
        let mesh = TrianglesRef {
            vertices: &vertices,
            triangles: &triangles,
            materials: &[2, 1],
        };
        assert!(validate(&mesh, 3).is_ok());
        assert!(validate(&mesh, 2).is_err());
        let (p, a, casters) = triangle_geometry(&mesh, DVec2::new(2.0, 1.0), -0.5, 0);
        assert_eq!(p.len(), (2 + EXTRA_TRIANGLES) * 3);
        assert_eq!(a.len(), p.len());
        assert_eq!(
            p[3..6],
            [[0.0, 0.0, 0.0], [0.0, 0.0, -0.5], [1.0, 0.0, 0.0]]
        );
        assert_eq!(
            a[0],
            VertexAttributes {
                normal: [0.0, 0.0, 1.0],
                material: 2
            }
        );
        assert_eq!(
            a[5],
            VertexAttributes {
                normal: [0.0, -1.0, 0.0],
                material: 1
            }
        );
        // The wall at u = 0 faces +u, into the rectangle, base material.
        assert_eq!(
            a[6],
            VertexAttributes {
                normal: [1.0, 0.0, 0.0],
                material: 0
            }
        );
        assert_eq!(casters as usize, (2 + 8) * 3);
        // The ring reaches 4 times the larger side out, at h = 0.
        assert!(
            p[casters as usize..]
                .iter()
                .any(|v| *v == [-8.0, -8.0, 0.0])
        );
        assert!(p[casters as usize..].iter().all(|v| v[2] == 0.0));
        assert_eq!(triangle_geometry_bytes(2), p.len() * (12 + 16));
    }

    #[test]
    fn bad_indices_are_refused() {
        let mesh = TrianglesRef {
            vertices: &[[0.0; 3]; 3],
            triangles: &[[0, 1, 3]],
            materials: &[0],
        };
        assert!(validate(&mesh, 1).unwrap_err().contains("indexes past"));
    }
}
