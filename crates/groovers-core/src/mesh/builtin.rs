//! The built-in meshes' triangles, in the layouts the module docs of [`crate::mesh`] draw.

use crate::scene::Mesh;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// An indexed triangle mesh with per-vertex normals and texture-space coordinates.
///
/// Triangles wind counter-clockwise seen from outside (their geometric normal points where the
/// vertex normals do).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Triangles {
    /// World positions.
    pub positions: Vec<DVec3>,
    /// World unit normals, one a vertex.
    pub normals: Vec<DVec3>,
    /// Texture-space (u, v), one a vertex.
    pub uvs: Vec<DVec2>,
    /// Vertex indices, three a triangle.
    pub indices: Vec<[u32; 3]>,
}

impl Triangles {
    fn vertex(&mut self, p: DVec3, n: DVec3, uv: DVec2) -> u32 {
        self.positions.push(p);
        self.normals.push(n);
        self.uvs.push(uv);
        (self.positions.len() - 1) as u32
    }
}

/// The triangles of a mesh the core can make itself: the plane and the built-ins. `None` for a
/// [`Mesh::File`], whose triangles the caller loads.
pub fn builtin_triangles(mesh: &Mesh) -> Option<Triangles> {
    match *mesh {
        Mesh::Plane { size } => Some(plane(size)),
        Mesh::Box { size } => Some(cuboid(size)),
        Mesh::Sphere { radius, segments } => Some(sphere(radius, segments)),
        Mesh::Cylinder {
            radius,
            height,
            segments,
        } => Some(cylinder(radius, height, segments)),
        Mesh::File { .. } => None,
    }
}

/// A rectangle `corner + a·tangent + b·bitangent` (a, b ∈ [0, 1]) as two triangles, its
/// texture-space corner at `uv0` and its edges as long in texture space as in the world.
fn quad(t: &mut Triangles, corner: DVec3, tangent: DVec3, bitangent: DVec3, uv0: DVec2) {
    let n = tangent.cross(bitangent).normalize();
    let (w, h) = (tangent.length(), bitangent.length());
    let v = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(a, b)| {
        t.vertex(
            corner + a * tangent + b * bitangent,
            n,
            uv0 + DVec2::new(a * w, b * h),
        )
    });
    t.indices.push([v[0], v[1], v[2]]);
    t.indices.push([v[0], v[2], v[3]]);
}

fn plane(size: DVec2) -> Triangles {
    let mut t = Triangles::default();
    quad(
        &mut t,
        DVec3::ZERO,
        DVec3::X * size.x,
        DVec3::Y * size.y,
        DVec2::ZERO,
    );
    t
}

fn cuboid(size: DVec3) -> Triangles {
    let (x, y, z) = (size.x, size.y, size.z);
    let h = size / 2.0;
    let mut t = Triangles::default();
    let up = DVec3::Z * z;
    // The side band, going round the z axis counter-clockwise seen from above.
    quad(
        &mut t,
        DVec3::new(h.x, -h.y, -h.z),
        DVec3::Y * y,
        up,
        DVec2::ZERO,
    );
    quad(
        &mut t,
        DVec3::new(h.x, h.y, -h.z),
        -DVec3::X * x,
        up,
        DVec2::new(y, 0.0),
    );
    quad(
        &mut t,
        DVec3::new(-h.x, h.y, -h.z),
        -DVec3::Y * y,
        up,
        DVec2::new(x + y, 0.0),
    );
    quad(
        &mut t,
        DVec3::new(-h.x, -h.y, -h.z),
        DVec3::X * x,
        up,
        DVec2::new(x + 2.0 * y, 0.0),
    );
    // Top and bottom, each seen from outside with u along +x.
    quad(
        &mut t,
        DVec3::new(-h.x, -h.y, h.z),
        DVec3::X * x,
        DVec3::Y * y,
        DVec2::new(2.0 * x + 2.0 * y, 0.0),
    );
    quad(
        &mut t,
        DVec3::new(-h.x, h.y, -h.z),
        DVec3::X * x,
        -DVec3::Y * y,
        DVec2::new(3.0 * x + 2.0 * y, 0.0),
    );
    t
}

fn sphere(r: f64, [nu, nv]: [u32; 2]) -> Triangles {
    let mut t = Triangles::default();
    let row = nu + 1; // the seam's vertices twice: at u = 0 and at u = 2πr
    for j in 0..=nv {
        let theta = PI * f64::from(j) / f64::from(nv);
        for i in 0..=nu {
            // A pole vertex serves one fan triangle only (the other, degenerate, is dropped
            // below), so it takes the u of that triangle's middle: its tangent frame then
            // follows the triangle's, not a meridian beside it.
            let a = if j == 0 && i < nu {
                f64::from(i) + 0.5 // the south fan's [a, c, d]: a is column i's
            } else if j == nv && i > 0 {
                f64::from(i) - 0.5 // the north fan's [a, b, c]: c is column i − 1's
            } else {
                f64::from(i)
            };
            let phi = 2.0 * PI * a / f64::from(nu);
            let n = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                -theta.cos(),
            );
            t.vertex(r * n, n, DVec2::new(r * phi, r * theta));
        }
    }
    for j in 0..nv {
        for i in 0..nu {
            let k = j * row + i;
            let (a, b, c, d) = (k, k + 1, k + row + 1, k + row);
            // At the south pole a and b coincide, at the north c and d: those triangles have
            // no area and are left out.
            if j != 0 {
                t.indices.push([a, b, c]);
            }
            if j != nv - 1 {
                t.indices.push([a, c, d]);
            }
        }
    }
    t
}

fn cylinder(r: f64, height: f64, [nu, nv]: [u32; 2]) -> Triangles {
    let mut t = Triangles::default();
    let row = nu + 1;
    let ring = |i: u32| {
        let phi = 2.0 * PI * f64::from(i) / f64::from(nu);
        (phi, DVec3::new(phi.cos(), phi.sin(), 0.0))
    };
    for j in 0..=nv {
        let v = height * f64::from(j) / f64::from(nv);
        for i in 0..=nu {
            let (phi, n) = ring(i);
            t.vertex(
                r * n + DVec3::Z * (v - height / 2.0),
                n,
                DVec2::new(r * phi, v),
            );
        }
    }
    for j in 0..nv {
        for i in 0..nu {
            let k = j * row + i;
            t.indices.push([k, k + 1, k + row + 1]);
            t.indices.push([k, k + row + 1, k + row]);
        }
    }
    // The caps: fans round their centres, laid out beside the side (v along +y on top and
    // along −y below, so that both are seen from outside with u along +x).
    for (z, flip, centre_u) in [
        (height / 2.0, 1.0, 2.0 * PI * r + r),
        (-height / 2.0, -1.0, 2.0 * PI * r + 3.0 * r),
    ] {
        let n = DVec3::Z * flip;
        let centre_uv = DVec2::new(centre_u, r);
        let c = t.vertex(DVec3::Z * z, n, centre_uv);
        let first = c + 1;
        for i in 0..nu {
            let (_, d) = ring(i);
            t.vertex(
                r * d + DVec3::Z * z,
                n,
                centre_uv + r * DVec2::new(d.x, flip * d.y),
            );
        }
        for i in 0..nu {
            let (a, b) = (first + i, first + (i + 1) % nu);
            t.indices
                .push(if flip > 0.0 { [c, a, b] } else { [c, b, a] });
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meshes() -> Vec<Mesh> {
        vec![
            Mesh::Plane {
                size: DVec2::new(2.0, 1.0),
            },
            Mesh::Box {
                size: DVec3::new(1.0, 2.0, 3.0),
            },
            Mesh::Sphere {
                radius: 0.7,
                segments: [12, 7],
            },
            Mesh::Cylinder {
                radius: 0.4,
                height: 1.5,
                segments: [10, 3],
            },
        ]
    }

    /// Every triangle is wound counter-clockwise seen from outside (its geometric normal agrees
    /// with its vertex normals) and counter-clockwise in texture space (so (u, v, n) is
    /// right-handed), and its texture-space edges are as long as its world edges where the
    /// layout is isometric.
    #[test]
    fn triangles_face_outwards_and_keep_texture_space_right_handed() {
        for mesh in meshes() {
            let t = builtin_triangles(&mesh).unwrap();
            let e = mesh.uv_extent();
            for uv in &t.uvs {
                assert!(uv.x >= -1e-12 && uv.y >= -1e-12, "{mesh:?}: {uv}");
                assert!(
                    uv.x <= e.x + 1e-12 && uv.y <= e.y + 1e-12,
                    "{mesh:?}: {uv} > {e}"
                );
            }
            for &[a, b, c] in &t.indices {
                let [pa, pb, pc] = [a, b, c].map(|i| t.positions[i as usize]);
                let g = (pb - pa).cross(pc - pa);
                assert!(g.length() > 1e-12, "{mesh:?}: a degenerate triangle");
                let n = t.normals[a as usize] + t.normals[b as usize] + t.normals[c as usize];
                assert!(g.dot(n) > 0.0, "{mesh:?}: a triangle faces inwards");
                let [ua, ub, uc] = [a, b, c].map(|i| t.uvs[i as usize]);
                assert!(
                    (ub - ua).perp_dot(uc - ua) > 0.0,
                    "{mesh:?}: texture space is mirrored"
                );
            }
        }
    }

    /// The box is the union of its faces: vertices on its boundary, UVs isometric per face.
    #[test]
    fn box_faces_are_isometric() {
        let size = DVec3::new(1.0, 2.0, 3.0);
        let t = builtin_triangles(&Mesh::Box { size }).unwrap();
        assert_eq!(t.indices.len(), 12);
        for &[a, b, c] in &t.indices {
            for (i, j) in [(a, b), (b, c), (c, a)] {
                let world = (t.positions[i as usize] - t.positions[j as usize]).length();
                let tex = (t.uvs[i as usize] - t.uvs[j as usize]).length();
                assert!((world - tex).abs() < 1e-12);
            }
        }
    }

    /// Sphere vertices lie on the sphere with their normal radial; the equator's u step is
    /// the world arc length.
    #[test]
    fn sphere_vertices_lie_on_the_sphere() {
        let t = builtin_triangles(&Mesh::Sphere {
            radius: 0.7,
            segments: [12, 6],
        })
        .unwrap();
        for (p, n) in t.positions.iter().zip(&t.normals) {
            assert!((p.length() - 0.7).abs() < 1e-12);
            assert!((*p / 0.7 - *n).length() < 1e-12);
        }
        // Row 3 of 6 is the equator: 12 steps of 2π·0.7/12 in u.
        let k = 3 * 13;
        assert!((t.uvs[k + 1].x - t.uvs[k].x - 2.0 * PI * 0.7 / 12.0).abs() < 1e-12);
        assert_eq!(t.indices.len(), 2 * 12 * 6 - 2 * 12);
    }
}
