//! Golden digests of whole bakes: seeded random surfaces baked, and everything the bake
//! produces (segments and their ends, cell lists, both textures, slab, grid) hashed bit for bit.
//!
//! The digests were recorded from the bake as it stood before issue 7's throughput work (with
//! format version 3's list entries near an end stored negated: they were taken again, from the
//! serial bake, when that format change met the faster bake), so that a faster bake is shown to
//! produce exactly the same output. Format version 4 (segment scales for perturbed paths) changed
//! only the version texel of these unperturbed bakes: with the version set back to 3 the old
//! digests still held, and these are the same bakes with 4. A change meant to alter the
//! output must update them, and say why. The surfaces are made without trigonometry (only
//! arithmetic that IEEE 754 fixes exactly), so the digests do not depend on the platform's
//! libm.

use super::BakedSurface;
use crate::geometry::segments::EndKind;
use crate::scene::{Cap, GridSpec, Material, Mesh, PathFeature, Perturb, Profile, Surface};
use glam::DVec2;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Digest {
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }

    fn f64(&mut self, x: f64) {
        self.word(x.to_bits());
    }

    fn vec2(&mut self, p: DVec2) {
        self.f64(p.x);
        self.f64(p.y);
    }
}

/// The digest of everything `baked` holds but the wall-clock time.
fn digest(baked: &BakedSurface) -> u64 {
    let mut d = Digest(0xcbf2_9ce4_8422_2325);
    d.word(baked.grid.nx as u64);
    d.word(baked.grid.ny as u64);
    d.vec2(baked.grid.cell);
    d.vec2(baked.grid.extent);
    for s in &baked.segments {
        d.word(s.path as u64);
        for p in [s.a, s.b, s.dir, s.left] {
            d.vec2(p);
        }
        d.f64(s.length);
        for end in [&s.start, &s.end] {
            d.word(match end.kind {
                EndKind::Free(Cap::Butt) => 1 << 40,
                EndKind::Free(Cap::Round) => 2 << 40,
                EndKind::Mitre => 3 << 40,
                EndKind::Intersected { by } => (4 << 40) | by as u64,
            });
            d.vec2(end.clip.normal);
            d.f64(end.clip.offset);
        }
        d.word(s.profile as u64);
        d.word(s.material as u64);
    }
    for &o in &baked.lists.offsets {
        d.word(o as u64);
    }
    for &k in &baked.lists.items {
        d.word(k as u64);
    }
    let t = &baked.textures;
    for texel in &t.grid_texels {
        for &c in texel {
            d.word(c as u64);
        }
    }
    for texel in &t.data_texels {
        for &c in texel {
            d.word(c.to_bits() as u64);
        }
    }
    d.word(t.data_width as u64);
    d.word(t.data_height as u64);
    d.f64(baked.slab.0);
    d.f64(baked.slab.1);
    d.f64(baked.epsilon);
    d.word(baked.stats.segments as u64);
    d.word(baked.stats.nonempty_cells as u64);
    d.word(baked.stats.longest_list as u64);
    d.f64(baked.stats.mean_list);
    d.0
}

pub(super) fn surface(paths: Vec<PathFeature>, grid: GridSpec) -> Surface {
    let material = |d: f64| Material {
        diffuse: glam::DVec3::splat(d),
        specular: glam::DVec3::ZERO,
        shininess: 1.0,
    };
    let profile = |points: &[[f64; 2]], materials: Vec<Option<usize>>| Profile {
        points: points.iter().map(|&p| DVec2::from(p)).collect(),
        facet_materials: materials,
    };
    Surface {
        base_material: 0,
        materials: vec![("a".into(), material(0.6)), ("b".into(), material(0.3))],
        profiles: vec![
            (
                "v".into(),
                profile(&[[-0.004, 0.0], [0.0, -0.003], [0.004, 0.0]], vec![None; 2]),
            ),
            (
                "ridge".into(),
                profile(
                    &[[-0.002, 0.0], [0.0, 0.002], [0.005, 0.0]],
                    vec![Some(1), None],
                ),
            ),
            (
                "mixed".into(),
                profile(
                    &[[-0.01, 0.0], [-0.005, 0.003], [0.0, -0.004], [0.008, 0.0]],
                    vec![None, Some(0), None],
                ),
            ),
        ],
        paths,
        grid,
    }
}

/// A random direction of length in [lo, hi), without trigonometry.
fn random_step(rng: &mut StdRng, lo: f64, hi: f64) -> DVec2 {
    loop {
        let v = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.length();
        if n > 0.1 && n <= 1.0 {
            return v / n * rng.random_range(lo..hi);
        }
    }
}

fn path(rng: &mut StdRng, points: Vec<DVec2>, closed: bool) -> PathFeature {
    PathFeature {
        points,
        profile: rng.random_range(0..3),
        material: rng.random_range(0..2),
        closed,
        cap: if rng.random_bool(0.5) {
            Cap::Round
        } else {
            Cap::Butt
        },
        perturb: Perturb::NONE,
    }
}

/// Straight scratches over [0, side]², as the benches' workload.
pub(super) fn scratches(n: usize, seed: u64, side: f64) -> Vec<PathFeature> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let a = DVec2::new(rng.random_range(0.0..side), rng.random_range(0.0..side));
            let b = (a + random_step(&mut rng, 0.01, 0.1)).clamp(DVec2::ZERO, DVec2::splat(side));
            let b = if b.distance(a) < 1e-3 {
                a + DVec2::new(0.01, 0.0)
            } else {
                b
            };
            path(&mut rng, vec![a, b], false)
        })
        .collect()
}

/// Polylines with joins, closed paths, ends on other paths' endpoints (within ε and not) and
/// ends inside other paths' strips (T-junctions), a little beyond the unit square.
pub(super) fn polylines(n: usize, seed: u64) -> Vec<PathFeature> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out: Vec<PathFeature> = Vec::new();
    for _ in 0..n {
        let start = if !out.is_empty() && rng.random_bool(0.5) {
            let o = &out[rng.random_range(0..out.len())];
            let (p, q) = (o.points[0], o.points[1]);
            if rng.random_bool(0.5) {
                // On or near an endpoint of another path.
                let jitter = if rng.random_bool(0.5) { 1e-7 } else { 1e-3 };
                p + DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * jitter
            } else {
                // Inside its first segment's strip.
                p.lerp(q, rng.random_range(0.05..0.95))
                    + DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * 0.002
            }
        } else {
            DVec2::new(rng.random_range(-0.1..1.1), rng.random_range(-0.1..1.1))
        };
        let mut points = vec![start];
        let mut p = start;
        for _ in 1..rng.random_range(2..6) {
            p += random_step(&mut rng, 0.01, 0.2);
            points.push(p);
        }
        let closed = points.len() > 2 && rng.random_bool(0.15);
        // Some paths run into one another end first: reverse them.
        if rng.random_bool(0.5) {
            points.reverse();
        }
        out.push(path(&mut rng, points, closed));
    }
    out
}

/// A running-bond brick wall over the unit square: every vertical joint ends in two
/// T-junctions on the horizontal ones.
pub(super) fn brick_wall(courses: usize, per_course: usize) -> Vec<PathFeature> {
    let mut rng = StdRng::seed_from_u64(0);
    let (w, h) = (1.0 / per_course as f64, 1.0 / courses as f64);
    let mut paths = Vec::new();
    for j in 0..=courses {
        let y = j as f64 * h;
        paths.push(path(
            &mut rng,
            vec![DVec2::new(0.0, y), DVec2::new(1.0, y)],
            false,
        ));
    }
    for j in 0..courses {
        let offset = if j % 2 == 1 { 0.5 * w } else { 0.0 };
        for i in 0..per_course {
            let x = offset + i as f64 * w;
            if x > 0.0 && x < 1.0 {
                paths.push(path(
                    &mut rng,
                    vec![
                        DVec2::new(x, j as f64 * h),
                        DVec2::new(x, (j + 1) as f64 * h),
                    ],
                    false,
                ));
            }
        }
    }
    paths
}

/// The digest of the bake of each case, in order, and how many ends of each kind (butt, round,
/// mitre, intersected) the bakes have in all.
fn digests() -> (Vec<u64>, [usize; 4]) {
    // A closure, as a Mesh is not Copy (a file mesh holds its path).
    let unit = || Mesh::Plane { size: DVec2::ONE };
    let cases: Vec<(Surface, Mesh)> = vec![
        (surface(scratches(500, 1, 1.0), GridSpec::Auto), unit()),
        (
            surface(scratches(3000, 2, 1.0), GridSpec::Fixed { nx: 37, ny: 23 }),
            unit(),
        ),
        // More segments than a rasterisation chunk holds, on a larger square.
        (
            surface(scratches(20_000, 3, 1.5), GridSpec::Auto),
            Mesh::Plane {
                size: DVec2::splat(1.5),
            },
        ),
        (surface(polylines(300, 4), GridSpec::Auto), unit()),
        (
            surface(polylines(2000, 5), GridSpec::Fixed { nx: 50, ny: 70 }),
            unit(),
        ),
        (surface(polylines(4000, 6), GridSpec::Auto), unit()),
        (
            surface(polylines(40, 7), GridSpec::Fixed { nx: 1, ny: 1 }),
            unit(),
        ),
        (surface(brick_wall(20, 30), GridSpec::Auto), unit()),
        (
            surface(brick_wall(30, 20), GridSpec::Fixed { nx: 64, ny: 64 }),
            unit(),
        ),
        (surface(Vec::new(), GridSpec::Auto), unit()),
    ];
    let mut kinds = [0; 4];
    let digests = cases
        .iter()
        .map(|(s, mesh)| {
            let baked = BakedSurface::bake(s, mesh).expect("bakes");
            for end in baked.segments.iter().flat_map(|s| [s.start, s.end]) {
                kinds[match end.kind {
                    EndKind::Free(Cap::Butt) => 0,
                    EndKind::Free(Cap::Round) => 1,
                    EndKind::Mitre => 2,
                    EndKind::Intersected { .. } => 3,
                }] += 1;
            }
            digest(&baked)
        })
        .collect();
    (digests, kinds)
}

#[test]
fn bakes_match_their_golden_digests() {
    let (got, kinds) = digests();
    assert!(
        kinds.iter().all(|&n| n > 1000),
        "the cases exercise every kind of end: {kinds:?}"
    );
    let expected: [u64; 10] = [
        0x1e10_5afc_6edb_4d58,
        0x9ad1_5f8e_6c52_8613,
        0xac7b_5ca3_1ef2_dc4d,
        0xd5b6_72fa_71e6_e7a6,
        0x8d9f_5698_2cf2_ec5d,
        0x0225_12cd_fe88_43ab,
        0x32d5_b5fa_81c8_50bd,
        0x5684_e2a8_7807_f6e9,
        0x072a_e719_7b13_ec43,
        0x3690_a011_2a31_05bc,
    ];
    assert_eq!(got, expected, "got {got:#x?}");
}

/// The bake does not depend on how many threads run it: the same digests from a pool of one
/// thread and from pools of three and eight (more threads than this machine may have, so that
/// work is split and stolen differently).
#[test]
fn bakes_do_not_depend_on_the_thread_count() {
    let unit = || Mesh::Plane { size: DVec2::ONE };
    let cases = [
        (surface(scratches(20_000, 8, 1.0), GridSpec::Auto), unit()),
        (surface(polylines(2000, 9), GridSpec::Auto), unit()),
        (surface(brick_wall(20, 30), GridSpec::Auto), unit()),
    ];
    let in_pool = |threads: usize| -> Vec<u64> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            cases
                .iter()
                .map(|(s, mesh)| digest(&BakedSurface::bake(s, mesh).expect("bakes")))
                .collect()
        })
    };
    let one = in_pool(1);
    assert_eq!(in_pool(3), one);
    assert_eq!(in_pool(8), one);
}
