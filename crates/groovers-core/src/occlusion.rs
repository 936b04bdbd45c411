//! Ambient-occlusion map of a baked surface (docs/maps.md "Ambient occlusion"): at each texel's
//! top surface ([`crate::maps`]), the fraction of cosine-weighted hemisphere rays about its
//! normal that reach `max_distance` without entering the solid, each ray traced exactly
//! through the same data as the renderer ([`crate::cpu::ray::first_hit`]).
//!
//! Sampling: per texel, `samples` directions from a randomly shifted Hammersley set (the
//! first coordinate stratified, k + ½ over N; the second the base-2 radical inverse of k),
//! shifted by a hash of the seed and the texel index (Cranley–Patterson rotation), then mapped
//! to the cosine-weighted hemisphere (Malley's method: uniform on the unit disk, lifted). So a
//! bake is deterministic for a seed, and neighbouring texels do not share their pattern (no
//! banding, only fine noise). With cosine-weighted directions the plain mean of the rays'
//! visibility is the estimate of the cosine-weighted visible fraction (1 = open, 0 = closed).

use crate::bake::BakedSurface;
use crate::cpu::ray::{RayScratch, first_hit};
use crate::maps::Maps;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How an ambient-occlusion map is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AoOptions {
    /// Rays per texel (at least 1).
    pub samples: u32,
    /// How far a ray looks for an occluder, in texture units; beyond it the ray counts as open.
    pub max_distance: f64,
    /// Seed of the per-texel pattern shift.
    pub seed: u64,
}

impl AoOptions {
    /// The default maximum distance for a surface of height range `(h_min, h_max)`: 8 × its
    /// depth range, past which an occluder no taller than the range subtends under 7°; 1 for a
    /// flat surface (nothing occludes there, but the distance must be positive).
    pub fn default_distance(slab: (f64, f64)) -> f64 {
        let range = slab.1 - slab.0;
        if range > 0.0 { 8.0 * range } else { 1.0 }
    }
}

/// SplitMix64: a well-mixed 64-bit hash, for the per-texel shift.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in [0, 1) from the top 53 bits of `z`.
fn unit(z: u64) -> f64 {
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The base-2 radical inverse of `k` (van der Corput).
fn radical_inverse(k: u32) -> f64 {
    k.reverse_bits() as f64 * (1.0 / 4_294_967_296.0)
}

/// An orthonormal pair perpendicular to the unit vector `n` (Duff et al. 2017).
fn basis(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// Sample `k` of `n` for texel `texel`: a unit direction in the cosine-weighted hemisphere about
/// `normal`.
pub fn direction(normal: DVec3, texel: u64, k: u32, n: u32, seed: u64) -> DVec3 {
    let h = mix(seed ^ mix(texel));
    let shift = DVec2::new(unit(h), unit(mix(h)));
    let u1 = ((k as f64 + 0.5) / n as f64 + shift.x).fract();
    let u2 = (radical_inverse(k) + shift.y).fract();
    let (r, phi) = (u1.sqrt(), std::f64::consts::TAU * u2);
    let (t, b) = basis(normal);
    let z = (1.0 - u1).max(0.0).sqrt();
    (t * (r * phi.cos()) + b * (r * phi.sin()) + normal * z).normalize()
}

/// The ambient occlusion of `maps` (baked from `baked`): one value a texel, row-major as the
/// maps, 1 where every ray is open, rows in parallel.
///
/// A ray starts 4 ε above the texel's top surface along its normal (ε: the bake's tolerance),
/// so that it does not meet the surface it leaves. `rows_done` counts the rows finished, for a
/// progress display that reads it from another thread.
pub fn bake_occlusion(
    baked: &BakedSurface,
    maps: &Maps,
    options: &AoOptions,
    rows_done: &AtomicUsize,
) -> Vec<f32> {
    let (w, h) = (maps.width as usize, maps.height as usize);
    let n = options.samples.max(1);
    let extent = baked.grid.extent;
    let texel = extent / DVec2::new(w as f64, h as f64);
    let lift = 4.0 * baked.epsilon;
    let mut out = vec![1.0f32; w * h];
    out.par_chunks_mut(w)
        .enumerate()
        .for_each_init(RayScratch::default, |scratch, (j, row)| {
            let v = extent.y - (j as f64 + 0.5) * texel.y;
            for (i, value) in row.iter_mut().enumerate() {
                let t = j * w + i;
                let normal = DVec3::from_array(maps.normals[t].map(f64::from)).normalize();
                let u = (i as f64 + 0.5) * texel.x;
                let origin = DVec3::new(u, v, maps.heights[t] as f64) + normal * lift;
                let open = (0..n)
                    .filter(|&k| {
                        let d = direction(normal, t as u64, k, n, options.seed);
                        first_hit(baked, origin, d, 0.0, options.max_distance, scratch).is_none()
                    })
                    .count();
                *value = (open as f64 / n as f64) as f32;
            }
            rows_done.fetch_add(1, Ordering::Relaxed);
        });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::bake_maps;

    fn scene(paths: &str) -> (BakedSurface, crate::Scene) {
        let text = format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                           "projection": "orthographic", "ortho_height": 1}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                 "profiles": {{"slot": {{"points": [[-0.02, 0], [-0.02, -0.05], [0.02, -0.05], [0.02, 0]]}}}},
                 "paths": [{paths}]}}}}"#
        );
        let scene = crate::parse_scene_json(&text).unwrap();
        (
            BakedSurface::bake(&scene.surface, &scene.mesh).unwrap(),
            scene,
        )
    }

    #[test]
    fn directions_are_cosine_weighted_and_deterministic() {
        let n = DVec3::new(0.3, -0.2, 0.9).normalize();
        let mut mean_cos = 0.0;
        for k in 0..4096 {
            let d = direction(n, 17, k, 4096, 3);
            assert!((d.length() - 1.0).abs() < 1e-12 && d.dot(n) >= 0.0);
            mean_cos += d.dot(n) / 4096.0;
        }
        // E[cos θ] under the cosine-weighted hemisphere is 2/3.
        assert!((mean_cos - 2.0 / 3.0).abs() < 2e-3, "{mean_cos}");
        assert_eq!(direction(n, 5, 2, 8, 1), direction(n, 5, 2, 8, 1));
        assert_ne!(direction(n, 5, 2, 8, 1), direction(n, 6, 2, 8, 1));
    }

    /// On the floor's centre line of a long slot (half-width a, depth d) a cosine-weighted ray
    /// escapes iff |d_y / d_z| < a / d; with (d_x, d_y) uniform on the unit disk that fraction
    /// is a / √(a² + d²) (docs/maps.md).
    #[test]
    fn a_slot_floor_matches_the_closed_form() {
        let (b, s) =
            scene(r#"{"points": [[0.0, 0.5], [1.0, 0.5]], "profile": "slot", "cap": "butt"}"#);
        let maps = bake_maps(&b, &s.surface, 64, 64);
        let options = AoOptions {
            samples: 512,
            max_distance: 100.0,
            seed: 1,
        };
        let rows = AtomicUsize::new(0);
        let ao = bake_occlusion(&b, &maps, &options, &rows);
        assert_eq!(rows.into_inner(), maps.height as usize);
        // Row 31's centre is v = 1 − 31.5/64 = 0.5078: 0.0078 off the centre line, well
        // inside the 0.04-wide floor; the closed form for an off-centre point sums both walls:
        // ½ (a₁/√(a₁² + d²) + a₂/√(a₂² + d²)).
        let off = 1.0 - 31.5 / 64.0 - 0.5;
        let d: f64 = 0.05;
        let half = |a: f64| a / (a * a + d * d).sqrt();
        let expected = 0.5 * (half(0.02 - off) + half(0.02 + off));
        // Away from the slot's open ends (u in 0.3 … 0.7: the ends are 0.3 away, where the
        // rays that escape along the slot are ≤ 2 %).
        for i in 20..44 {
            let got = ao[31 * 64 + i] as f64;
            assert!(
                (got - expected).abs() < 0.03,
                "texel {i}: {got} vs {expected}"
            );
        }
        // The flat base beside it sees nothing (no ridges: nothing rises above h = 0).
        assert!(ao[5 * 64..6 * 64].iter().all(|&a| a == 1.0));
    }
}
