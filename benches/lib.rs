//! Workloads shared by the benchmarks: random surfaces of a given number of segments.

use glam::DVec2;
use groovers_core::scene::{Cap, GridSpec, Material, PathFeature, Perturb, Profile, Surface};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// A unit-square surface of `segments` random straight scratches (one segment each), with
/// three profiles of widths 0.004 to 0.02, reproducible from `seed`.
pub fn random_scratches(segments: usize, seed: u64) -> Surface {
    random_scratches_on(segments, seed, 1.0)
}

/// The side of the square [`random_scratches_on`] spreads `segments` over to keep the density
/// of the 10k case (10,000 scratches per unit square): 1 up to 10k, then growing as √n.
pub fn side_for(segments: usize) -> f64 {
    (segments as f64 / 10_000.0).sqrt().max(1.0)
}

/// As [`random_scratches`], on the square [0, side]².
pub fn random_scratches_on(segments: usize, seed: u64, side: f64) -> Surface {
    let mut rng = StdRng::seed_from_u64(seed);
    let profile = |half: f64, depth: f64| Profile {
        points: vec![
            DVec2::new(-half, 0.0),
            DVec2::new(0.0, -depth),
            DVec2::new(half, 0.0),
        ],
        facet_materials: vec![None, None],
    };
    let paths = (0..segments)
        .map(|_| {
            let a = DVec2::new(rng.random_range(0.0..side), rng.random_range(0.0..side));
            let dir = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU));
            let b = (a + dir * rng.random_range(0.01..0.1)).clamp(DVec2::ZERO, DVec2::splat(side));
            let b = if b.distance(a) < 1e-3 {
                a + DVec2::new(0.01, 0.0)
            } else {
                b
            };
            PathFeature {
                points: vec![a, b],
                profile: rng.random_range(0..3),
                material: 1,
                closed: false,
                cap: Cap::Butt,
                perturb: Perturb::NONE,
            }
        })
        .collect();
    let material = |d: f64| Material {
        diffuse: glam::DVec3::splat(d),
        specular: glam::DVec3::ZERO,
        shininess: 1.0,
    };
    Surface {
        base_material: 0,
        materials: vec![
            ("base".into(), material(0.6)),
            ("scratch".into(), material(0.3)),
        ],
        profiles: vec![
            ("fine".into(), profile(0.002, 0.001)),
            ("mid".into(), profile(0.005, 0.003)),
            ("wide".into(), profile(0.01, 0.004)),
        ],
        paths,
        grid: GridSpec::Auto,
    }
}

/// A running-bond brick wall of `courses × per_course` bricks on a surface of
/// `per_course × brick_w` by `courses × brick_h` … scaled into the unit square: one path per
/// horizontal mortar joint, one per vertical joint (each ending on the joints above and below:
/// two T-junctions), a square mortar profile whose top facets use the brick material.
pub fn brick_wall(courses: usize, per_course: usize) -> Surface {
    let (w, h) = (1.0 / per_course as f64, 1.0 / courses as f64);
    let half = 0.06 * h;
    let mortar = Profile {
        points: vec![
            DVec2::new(-half, 0.0),
            DVec2::new(-half, -half),
            DVec2::new(half, -half),
            DVec2::new(half, 0.0),
        ],
        facet_materials: vec![Some(0), None, Some(0)],
    };
    let mut paths = Vec::with_capacity(courses * (per_course + 1) + 1);
    let line = |a: DVec2, b: DVec2| PathFeature {
        points: vec![a, b],
        profile: 0,
        material: 1,
        closed: false,
        cap: Cap::Butt,
        perturb: Perturb::NONE,
    };
    for j in 0..=courses {
        let y = j as f64 * h;
        paths.push(line(DVec2::new(0.0, y), DVec2::new(1.0, y)));
    }
    for j in 0..courses {
        let offset = if j % 2 == 1 { 0.5 * w } else { 0.0 };
        for i in 0..per_course {
            let x = offset + i as f64 * w;
            if x > 0.0 && x < 1.0 {
                paths.push(line(
                    DVec2::new(x, j as f64 * h),
                    DVec2::new(x, (j + 1) as f64 * h),
                ));
            }
        }
    }
    let material = |r: f64, g: f64, b: f64| Material {
        diffuse: glam::DVec3::new(r, g, b),
        specular: glam::DVec3::ZERO,
        shininess: 1.0,
    };
    Surface {
        base_material: 0,
        materials: vec![
            ("brick".into(), material(0.55, 0.25, 0.18)),
            ("mortar".into(), material(0.7, 0.68, 0.62)),
        ],
        profiles: vec![("mortar".into(), mortar)],
        paths,
        grid: GridSpec::Auto,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use groovers_core::BakedSurface;
    use groovers_core::geometry::segments::EndKind;
    use groovers_core::scene::Mesh;

    #[test]
    fn workloads_bake() {
        let mesh = Mesh::Plane { size: DVec2::ONE };
        let baked = BakedSurface::bake(&random_scratches(500, 1), &mesh).unwrap();
        assert_eq!(baked.stats.segments, 500);
        let wall = BakedSurface::bake(&brick_wall(4, 5), &mesh).unwrap();
        // 5 horizontal joints, and 4 or 5 vertical joints per course (4 + 5 + 4 + 5).
        assert_eq!(wall.stats.segments, 5 + 18);
        let t_ends = wall
            .segments
            .iter()
            .flat_map(|s| [s.start.kind, s.end.kind])
            .filter(|k| matches!(k, EndKind::Intersected { .. }))
            .count();
        assert_eq!(
            t_ends,
            2 * 18,
            "every vertical joint ends on the joints above and below"
        );
    }
}
