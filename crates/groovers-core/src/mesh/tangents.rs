//! Per-vertex tangent frames by MikkTSpace (`bevy_mikktspace`), as glTF, Blender and Unity
//! compute them (docs/semantics.md "Meshes"), and the height scale of each vertex.
//!
//! A fragment traces its rays in the tangent frame (T, B, N) interpolated from its triangle's
//! vertices: the paper's §3 local-planarity assumption, exact where the mesh is flat. MikkTSpace
//! may give one vertex different frames in different triangles (at UV seams, mirrored UVs and
//! hard edges); such a vertex is split, so each output vertex has one frame.
//!
//! Height scale (docs/semantics.md "Meshes"): a texture unit of height spans the local mean of |∂P/∂u| and
//! |∂P/∂v|. MikkTSpace reports exactly these magnitudes per vertex (its `fMagS`, `fMagT`: the
//! lengths of ∂P/∂u and ∂P/∂v projected into the tangent plane, averaged over the triangles
//! sharing the vertex's frame), so the scale is their mean.

use super::builtin::Triangles;
use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// A triangle mesh with one tangent frame a vertex.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TangentFrames {
    /// World positions.
    pub positions: Vec<DVec3>,
    /// World unit normals.
    pub normals: Vec<DVec3>,
    /// Texture-space (u, v).
    pub uvs: Vec<DVec2>,
    /// World unit tangents along +u (MikkTSpace's, orthogonal to the normal) and in w the sign
    /// of the bitangent: B = w · (N × T) points along +v (glTF's convention).
    pub tangents: Vec<[f64; 4]>,
    /// World length of one texture unit of height: the mean of |∂P/∂u| and |∂P/∂v| here.
    pub height_scale: Vec<f64>,
    /// World lengths of one texture unit along u and along v here: |∂P/∂u| and |∂P/∂v|
    /// (MikkTSpace's magnitudes), which turn a world direction into texture space.
    pub uv_lengths: Vec<[f64; 2]>,
    /// Vertex indices, three a triangle (wound as the input's).
    pub indices: Vec<[u32; 3]>,
}

struct Corners<'a> {
    mesh: &'a Triangles,
    out: Vec<Option<TangentSpace>>,
}

impl Corners<'_> {
    fn index(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face][vert] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.index(face, vert)]
            .as_vec3()
            .to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.index(face, vert)]
            .as_vec3()
            .to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.index(face, vert)].as_vec2().to_array()
    }
    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        self.out[face * 3 + vert] = tangent_space;
    }
}

/// The tangent frames of `mesh` (vertices split where MikkTSpace gives a vertex more than one
/// frame). A corner MikkTSpace leaves without a frame (a degenerate triangle with no
/// neighbour to borrow from) gets a tangent perpendicular to its normal and a height scale of 1.
pub fn tangent_frames(mesh: &Triangles) -> TangentFrames {
    let mut corners = Corners {
        mesh,
        out: vec![None; mesh.indices.len() * 3],
    };
    // The error type has no variants: generation cannot fail.
    let _ = generate_tangents(&mut corners);
    let mut out = TangentFrames::default();
    // (input vertex, the frame's bits) → output vertex: corners with the same frame share it.
    let mut seen: HashMap<(u32, [u32; 4], [u32; 2]), u32> = HashMap::new();
    for (face, tri) in mesh.indices.iter().enumerate() {
        let mut new = [0u32; 3];
        for (k, &v) in tri.iter().enumerate() {
            let n = mesh.normals[v as usize];
            let (t, lengths) = match corners.out[face * 3 + k] {
                Some(ts) => (
                    ts.tangent_encoded(),
                    [ts.tangent_magnitude(), ts.bi_tangent_magnitude()],
                ),
                None => {
                    let t = n.any_orthonormal_vector().as_vec3();
                    ([t.x, t.y, t.z, 1.0], [1.0, 1.0])
                }
            };
            let scale = (lengths[0] + lengths[1]) / 2.0;
            let key = (v, t.map(f32::to_bits), lengths.map(f32::to_bits));
            new[k] = *seen.entry(key).or_insert_with(|| {
                out.positions.push(mesh.positions[v as usize]);
                out.normals.push(n);
                out.uvs.push(mesh.uvs[v as usize]);
                out.tangents.push(t.map(f64::from));
                out.height_scale.push(f64::from(scale));
                out.uv_lengths.push(lengths.map(f64::from));
                (out.positions.len() - 1) as u32
            });
        }
        out.indices.push(new);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::builtin_triangles;
    use crate::scene::Mesh;

    fn frames(mesh: Mesh) -> TangentFrames {
        tangent_frames(&builtin_triangles(&mesh).unwrap())
    }

    /// On a plane and a box the frames are the faces' own axes and the scale is 1: the box is
    /// the plane six times over.
    #[test]
    fn flat_faces_get_their_axes_and_unit_scale() {
        for mesh in [
            Mesh::Plane {
                size: DVec2::new(2.0, 1.0),
            },
            Mesh::Box {
                size: DVec3::new(1.0, 2.0, 3.0),
            },
        ] {
            let f = frames(mesh.clone());
            for tri in &f.indices {
                let [a, b, c] = tri.map(|i| i as usize);
                // ∂P/∂u of the triangle, from its edges.
                let (e1, e2) = (
                    f.positions[b] - f.positions[a],
                    f.positions[c] - f.positions[a],
                );
                let (d1, d2) = (f.uvs[b] - f.uvs[a], f.uvs[c] - f.uvs[a]);
                let det = d1.perp_dot(d2);
                let dpdu = (e1 * d2.y - e2 * d1.y) / det;
                for i in [a, b, c] {
                    let t = f.tangents[i];
                    let t3 = DVec3::new(t[0], t[1], t[2]);
                    assert!(
                        (t3 - dpdu.normalize()).length() < 1e-6,
                        "{mesh:?}: {t3} vs {dpdu}"
                    );
                    assert_eq!(t[3], 1.0, "{mesh:?}: (T, B, N) is right-handed");
                    assert!((f.height_scale[i] - 1.0).abs() < 1e-6);
                    assert!(f.uv_lengths[i].iter().all(|l| (l - 1.0).abs() < 1e-6));
                }
            }
        }
    }

    /// On a sphere T is along the parallels, B = w·(N × T) along the meridians towards the
    /// north pole, and the scale is the mean of sin θ and 1, within the faceting: a triangle's
    /// ∂P/∂u is its chord's direction, off the parallel by half a segment's angle, which the
    /// triangles on both sides of a vertex cancel, except at the UV seam, where only one side
    /// belongs to each copy of the vertex.
    #[test]
    fn sphere_frames_follow_longitude_and_latitude() {
        let (r, nu) = (2.0, 64);
        let half_step = std::f64::consts::PI / f64::from(nu);
        let f = frames(Mesh::Sphere {
            radius: r,
            segments: [nu, 32],
        });
        for (i, p) in f.positions.iter().enumerate() {
            let theta = f.uvs[i].y / r;
            if !(0.3..=std::f64::consts::PI - 0.3).contains(&theta) {
                continue; // the pole fans, whose frames MikkTSpace averages over few triangles
            }
            let on_seam = f.uvs[i].x < 1e-9 || f.uvs[i].x > 2.0 * std::f64::consts::PI * r - 1e-9;
            let t = f.tangents[i];
            let t3 = DVec3::new(t[0], t[1], t[2]);
            let east = DVec3::new(-p.y, p.x, 0.0).normalize();
            let off = t3.angle_between(east);
            let allowed = if on_seam { half_step * 1.05 } else { 0.002 };
            assert!(
                off < allowed,
                "T at {p} (seam: {on_seam}): {t3}, {off} rad off east"
            );
            let b = t[3] * f.normals[i].cross(t3);
            assert!(b.z > 0.0, "B at {p} points south: {b}");
            let expected = (theta.sin() + 1.0) / 2.0;
            assert!(
                (f.height_scale[i] - expected).abs() < 0.01,
                "scale at θ = {theta}: {} vs {expected}",
                f.height_scale[i]
            );
        }
    }

    /// The cylinder's seam (u = 0 and u = 2πr): each copy of a seam vertex has only its own
    /// side's triangles, whose chord leans by Δ/2, but MikkTSpace projects it into the vertex
    /// normal's plane, which leaves +y on both copies: one frame across the seam. The height
    /// scale is the mean of 1 (along z) and the chord's sin(Δ/2)/(Δ/2) ≈ 1 − Δ²/24.
    #[test]
    fn the_cylinder_seam_has_one_frame_on_both_sides() {
        let nu = 32;
        let step = 2.0 * std::f64::consts::PI / f64::from(nu);
        let f = frames(Mesh::Cylinder {
            radius: 0.5,
            height: 1.0,
            segments: [nu, 1],
        });
        let seam: Vec<usize> = (0..f.positions.len())
            .filter(|&i| {
                f.normals[i].z == 0.0 && f.positions[i].y.abs() < 1e-12 && f.positions[i].x > 0.0
            })
            .collect();
        assert_eq!(
            seam.len(),
            4,
            "two seam vertices at u = 0 and two at u = 2πr"
        );
        let chord = (step / 2.0).sin() / (step / 2.0);
        for &i in &seam {
            let t = f.tangents[i];
            let t3 = DVec3::new(t[0], t[1], t[2]);
            assert!((t3 - DVec3::Y).length() < 1e-6, "T at the seam: {t3}");
            assert_eq!(t[3], 1.0);
            assert!((f.height_scale[i] - (chord + 1.0) / 2.0).abs() < 1e-6);
        }
    }
}
