//! Workloads shared by the benchmarks: random surfaces of a given number of segments.

use glam::DVec2;
use groovers_core::scene::{Cap, GridSpec, Material, PathFeature, Profile, Surface};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// A unit-square surface of `segments` random straight scratches (one segment each), with
/// three profiles of widths 0.004 to 0.02, reproducible from `seed`.
pub fn random_scratches(segments: usize, seed: u64) -> Surface {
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
            let a = DVec2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
            let dir = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU));
            let b = (a + dir * rng.random_range(0.01..0.1)).clamp(DVec2::ZERO, DVec2::ONE);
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
