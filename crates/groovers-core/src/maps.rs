//! Height, normal and material maps of a baked surface, for engines without groovers' shader
//! (issue 4): what a vertical ray from above sees at each texel centre, evaluated exactly from
//! docs/semantics.md (docs/maps.md).
//!
//! Method, per texel: along a vertical line the cross-section coordinate of every segment is a
//! constant (its lateral offset, or ±√(x² + t²) past a round cap), so its classification
//! (ADD / SUB / NONE) can only change at the heights where that line meets one of its profile
//! edges (or the edge revolved, past a cap), and at y = 0 (the closing edge, the wedge's foot,
//! the base). Those candidate heights, from the segments the texel's grid cell lists, are
//! sorted from the top down; the interval below each is classified at its midpoint with the
//! CSG rule ([`crate::cpu::classify`]), and the first solid interval's top is the surface.
//! Above every candidate all is air; below the lowest (≤ 0) all is solid; so every texel has a
//! surface. Vertical edges add no candidate: their ends are those of their neighbours, so walls
//! are never the top surface (a texel centre exactly on a wall gets the floor or top beside it).
//!
//! Which surface a height belongs to follows the renderer's tie rule (docs/semantics.md):
//! candidates within ε of each other are one surface; profile edges win over the base, then the
//! lowest segment index, then the lowest edge index.

use crate::bake::BakedSurface;
use crate::cpu::classify::{
    classify_section, csg, factor_slopes, factors_along, profile_point, section_point,
    section_x_axis,
};
use crate::geometry::profile::Class;
use crate::scene::Surface;
use glam::{DVec2, DVec3};
use rayon::prelude::*;

/// Baked maps, row-major, `width × height` texels. Row 0 is the top of the image: texel (i, j)
/// (column i, row j) is sampled at its centre u = (i + ½)·sx/width, v = sy − (j + ½)·sy/height.
#[derive(Debug, Clone, PartialEq)]
pub struct Maps {
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Height h of the top surface (texture units; 0 is the base, h < 0 inside grooves).
    pub heights: Vec<f32>,
    /// Tangent-space unit normal of the top surface, OpenGL convention: +x = +u, +y = +v
    /// (green up), +z out of the surface.
    pub normals: Vec<[f32; 3]>,
    /// Index of the top surface's material, in the order the scene lists materials.
    pub materials: Vec<i32>,
}

/// The map size for a surface of `extent`: the longer side gets `longest_side` texels, the other
/// in proportion (rounded, at least 1).
pub fn resolution_for(extent: DVec2, longest_side: u32) -> (u32, u32) {
    let n = longest_side.max(1);
    let other = |short: f64, long: f64| ((n as f64 * short / long).round() as u32).clamp(1, n);
    if extent.x >= extent.y {
        (n, other(extent.y, extent.x))
    } else {
        (other(extent.x, extent.y), n)
    }
}

/// What a vertical ray from above first meets at one point of texture space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopSurface {
    /// Height of the surface.
    pub height: f64,
    /// Unit normal (u, v, h components), facing up.
    pub normal: DVec3,
    /// Material index.
    pub material: usize,
    /// Which surface: a profile edge of a segment, or the base.
    pub surface: SurfaceId,
}

/// Which surface a [`TopSurface`] lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceId {
    /// Profile edge `edge` of segment `segment` (straight or revolved in a round cap).
    Edge {
        /// Global segment index.
        segment: usize,
        /// Edge index in the profile.
        edge: usize,
    },
    /// The base plane h = 0.
    Base,
}

/// A candidate height: where the vertical line meets an edge of the `entry`-th listed segment,
/// or the base (`entry` = usize::MAX).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    y: f64,
    entry: usize,
    edge: usize,
}

const BASE: usize = usize::MAX;

impl Candidate {
    /// Tie order among coincident candidates: profile edges before the base, then the lowest
    /// segment index (the lists are ascending), then the lowest edge index.
    fn rank(&self) -> (bool, usize, usize) {
        (self.entry == BASE, self.entry, self.edge)
    }
}

/// Per-thread working memory of [`top_surface_in`].
#[derive(Debug, Default)]
struct Scratch {
    /// Per listed segment, the x of its (unscaled) profile along the line and the depth factor
    /// there (1 unless perturbed; `None`: it has no say).
    sections: Vec<Option<(f64, f64)>>,
    candidates: Vec<Candidate>,
}

/// The top surface at texture-space point `xy` (inside the surface's rectangle).
pub fn top_surface(baked: &BakedSurface, surface: &Surface, xy: DVec2) -> TopSurface {
    top_surface_in(baked, surface, xy, &mut Scratch::default())
}

fn cell_list(baked: &BakedSurface, xy: DVec2) -> &[u32] {
    let g = &baked.grid;
    let i = ((xy.x / g.cell.x).floor().max(0.0) as u32).min(g.nx - 1);
    let j = ((xy.y / g.cell.y).floor().max(0.0) as u32).min(g.ny - 1);
    baked.lists.cell(g.index(i, j))
}

fn top_surface_in(
    baked: &BakedSurface,
    surface: &Surface,
    xy: DVec2,
    scratch: &mut Scratch,
) -> TopSurface {
    let list = cell_list(baked, xy);
    let Scratch {
        sections,
        candidates,
    } = scratch;
    sections.clear();
    candidates.clear();

    // Candidate heights: each listed segment's profile edges met by the line x = q.x.
    for (entry, &k) in list.iter().enumerate() {
        let s = &baked.segments[k as usize];
        let p = &baked.shapes[s.profile];
        // A perturbed segment's profile is scaled by constant factors along a vertical line.
        let section = section_point(s, xy.extend(0.0)).and_then(|q| {
            let f = factors_along(s, s.along(xy));
            profile_point(s, xy, q).map(|q| (q.x, f.y))
        });
        let section = section.filter(|&(x, _)| x >= p.x_min && x <= p.x_max);
        sections.push(section);
        let Some((qx, depth)) = section else { continue };
        for (edge, w) in p.points.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            if a.x == b.x || qx < a.x.min(b.x) || qx > a.x.max(b.x) {
                continue;
            }
            let y = depth * (a.y + (qx - a.x) * (b.y - a.y) / (b.x - a.x));
            candidates.push(Candidate { y, entry, edge });
        }
    }
    candidates.push(Candidate {
        y: 0.0,
        entry: BASE,
        edge: 0,
    });
    candidates.sort_by(|a, b| b.y.total_cmp(&a.y));

    let solid = |h: f64, sections: &[Option<(f64, f64)>]| {
        csg(
            list.iter()
                .zip(sections)
                .map(|(&k, section)| match section {
                    None => Class::None,
                    Some((x, depth)) => classify_section(
                        &baked.shapes[baked.segments[k as usize].profile],
                        DVec2::new(*x, h / depth),
                    ),
                }),
            h,
        )
    };

    // Walk down: clusters of candidates within ε are one surface; the interval below each
    // cluster is classified at its midpoint. Everything above the first is air.
    let eps = baked.epsilon;
    let mut hit = candidates.len() - 1..candidates.len();
    let mut m = 0;
    while m < candidates.len() {
        let mut n = m + 1;
        while n < candidates.len() && candidates[n - 1].y - candidates[n].y <= eps {
            n += 1;
        }
        let bottom = candidates[n - 1].y;
        let below = candidates.get(n).map_or(bottom - 1.0, |c| c.y);
        if solid(0.5 * (bottom + below), sections) {
            hit = m..n;
            break;
        }
        m = n;
    }
    let c = *candidates[hit]
        .iter()
        .min_by_key(|c| c.rank())
        .expect("a cluster is never empty");

    if c.entry == BASE {
        return TopSurface {
            height: 0.0,
            normal: DVec3::Z,
            material: surface.base_material,
            surface: SurfaceId::Base,
        };
    }
    let k = list[c.entry] as usize;
    let s = &baked.segments[k];
    let p = &baked.shapes[s.profile];
    let e = p.points[c.edge + 1] - p.points[c.edge];
    // The cross-section normal (−e.y, e.x) with the section's x axis mapped to texture space
    // (as the shader's `surface_hit`), turned to face the ray coming down.
    let x_axis = section_x_axis(s, xy);
    let mut normal = if s.scale.is_none() {
        (x_axis * -e.y).extend(e.x).normalize()
    } else {
        // The gradient of the scaled edge's implicit function, the change of the factors
        // along the axis included (as the shader's `surface_hit`).
        let along = s.along(xy);
        let f = factors_along(s, along).max(DVec2::splat(1e-300));
        let df = factor_slopes(s, along);
        let q = section_point(s, xy.extend(c.y)).expect("the segment had a say here");
        let g_along = e.y * q.x * df.x / (f.x * f.x) - e.x * q.y * df.y / (f.y * f.y);
        (x_axis * (-e.y / f.x) + s.dir * g_along)
            .extend(e.x / f.y)
            .normalize()
    };
    if normal.z < 0.0 {
        normal = -normal;
    }
    let facet = baked.facet_materials[s.profile][c.edge];
    TopSurface {
        height: c.y,
        normal,
        material: facet.unwrap_or(s.material),
        surface: SurfaceId::Edge {
            segment: k,
            edge: c.edge,
        },
    }
}

/// Bakes `width × height` maps of `baked` (which must be the bake of `surface`): each texel's
/// centre sampled exactly as described in the module docs, rows in parallel.
///
/// # Panics
/// If `width` or `height` is 0.
pub fn bake_maps(baked: &BakedSurface, surface: &Surface, width: u32, height: u32) -> Maps {
    assert!(width > 0 && height > 0, "maps need at least one texel");
    let (w, h) = (width as usize, height as usize);
    let extent = baked.grid.extent;
    let texel = extent / DVec2::new(width as f64, height as f64);
    let mut heights = vec![0.0f32; w * h];
    let mut normals = vec![[0.0f32; 3]; w * h];
    let mut materials = vec![0i32; w * h];
    heights
        .par_chunks_mut(w)
        .zip(normals.par_chunks_mut(w))
        .zip(materials.par_chunks_mut(w))
        .enumerate()
        .for_each_init(Scratch::default, |scratch, (j, ((hs, ns), ms))| {
            let v = extent.y - (j as f64 + 0.5) * texel.y;
            for i in 0..w {
                let u = (i as f64 + 0.5) * texel.x;
                let top = top_surface_in(baked, surface, DVec2::new(u, v), scratch);
                hs[i] = top.height as f32;
                ns[i] = top.normal.as_vec3().to_array();
                ms[i] = top.material as i32;
            }
        });
    Maps {
        width,
        height,
        heights,
        normals,
        materials,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::classify::solid_at;
    use crate::scene::Scene;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    const PROFILES: &str = r#"{
        "v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]},
        "deep_v": {"points": [[-0.05, 0], [0, -0.08], [0.05, 0]]},
        "square": {"points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]],
                   "facet_materials": [null, "floor", null]},
        "ridge": {"points": [[-0.06, 0], [-0.02, 0.04], [0.02, 0.04], [0.06, 0]]},
        "dovetail": {"points": [[-0.03, 0], [-0.06, -0.05], [0.06, -0.05], [0.03, 0]]}
    }"#;

    /// A unit-plane scene with `profiles` (JSON object text) and `paths` (JSON array items).
    fn scene_with(profiles: &str, paths: &str, grid: &str) -> Scene {
        let text = format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                          "projection": "orthographic", "ortho_height": 1}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "stone",
                 "materials": {{"stone": {{"diffuse": [1, 1, 1]}}, "groove": {{"diffuse": [1, 0, 0]}},
                                "ridge": {{"diffuse": [0, 1, 0]}}, "floor": {{"diffuse": [0, 0, 1]}}}},
                 "profiles": {profiles}, "paths": [{paths}], "grid": {grid}}}}}"#
        );
        crate::parse_scene_json(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
    }

    fn baked(paths: &str) -> (BakedSurface, Scene) {
        let scene = scene_with(PROFILES, paths, "\"auto\"");
        (
            BakedSurface::bake(&scene.surface, &scene.mesh).unwrap(),
            scene,
        )
    }

    fn close(a: f64, b: f64, what: &str) {
        assert!((a - b).abs() < 1e-12, "{what}: {a} vs {b}");
    }

    const STONE: usize = 0;
    const GROOVE: usize = 1;
    const RIDGE: usize = 2;
    const FLOOR: usize = 3;

    #[test]
    fn resolution_keeps_the_aspect() {
        assert_eq!(resolution_for(DVec2::new(1.0, 1.0), 2048), (2048, 2048));
        assert_eq!(resolution_for(DVec2::new(2.0, 1.0), 100), (100, 50));
        assert_eq!(resolution_for(DVec2::new(1.0, 3.0), 100), (33, 100));
        assert_eq!(resolution_for(DVec2::new(1000.0, 1.0), 10), (10, 1));
    }

    #[test]
    fn a_v_groove_from_above_is_its_profile() {
        let (b, scene) =
            baked(r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v", "material": "groove"}"#);
        // Left of +u is +v: lateral offset x = v − 0.5.
        for k in -60..=60 {
            let x = k as f64 * 0.001;
            let top = top_surface(&b, &scene.surface, DVec2::new(0.43, 0.5 + x));
            let expected = if x.abs() < 0.05 {
                -0.04 + 0.8 * x.abs()
            } else {
                0.0
            };
            close(top.height, expected, &format!("height at x = {x}"));
            if x.abs() < 0.05 && x != 0.0 {
                let n = DVec3::new(0.0, -0.04 * x.signum(), 0.05).normalize();
                assert!((top.normal - n).length() < 1e-12, "{x}: {}", top.normal);
                assert_eq!(top.material, GROOVE);
            } else if x.abs() > 0.05 {
                assert_eq!((top.normal, top.material), (DVec3::Z, STONE));
            }
        }
        // The same through the whole map: texel centres, v from the top row down.
        let maps = bake_maps(&b, &scene.surface, 64, 50);
        assert_eq!((maps.heights.len(), maps.normals.len()), (64 * 50, 64 * 50));
        for j in 0..50 {
            let v = 1.0 - (j as f64 + 0.5) / 50.0;
            let x = v - 0.5;
            let expected = if x.abs() < 0.05 {
                -0.04 + 0.8 * x.abs()
            } else {
                0.0
            };
            for i in 8..56 {
                let t = j * 64 + i;
                assert!((maps.heights[t] as f64 - expected).abs() < 1e-7, "row {j}");
                if x.abs() < 0.049 {
                    // Green up: below the centreline (x < 0) the facet faces +v.
                    assert_eq!(maps.normals[t][1] > 0.0, x < 0.0, "row {j}");
                }
            }
        }
    }

    #[test]
    fn a_dovetail_shows_its_floor_under_the_mouth_only() {
        let (b, scene) = baked(r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "dovetail"}"#);
        for k in -80..=80 {
            let x = k as f64 * 0.001 + 0.0005;
            let top = top_surface(&b, &scene.surface, DVec2::new(0.5, 0.5 + x));
            if x.abs() < 0.03 {
                close(top.height, -0.05, "under the mouth");
                assert_eq!(
                    top.surface,
                    SurfaceId::Edge {
                        segment: 0,
                        edge: 1
                    }
                );
            } else {
                close(top.height, 0.0, "over the overhang and beyond");
                assert_eq!(top.surface, SurfaceId::Base);
            }
            assert_eq!(top.normal, DVec3::Z);
        }
    }

    #[test]
    fn a_ridge_crossed_by_a_groove() {
        let (b, scene) = baked(
            r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "ridge", "material": "ridge"},
               {"points": [[0.5, 0.05], [0.5, 0.95]], "profile": "v", "material": "groove"}"#,
        );
        let at = |u: f64, v: f64| top_surface(&b, &scene.surface, DVec2::new(u, v));
        let top = at(0.2, 0.5);
        close(top.height, 0.04, "ridge top");
        assert_eq!((top.material, top.normal), (RIDGE, DVec3::Z));
        let top = at(0.2, 0.54);
        close(top.height, 0.02, "ridge slope");
        let n = DVec3::new(0.0, 0.04, 0.04).normalize();
        assert!((top.normal - n).length() < 1e-12);
        // In the groove, through the ridge: the groove's V (its left is −u).
        let top = at(0.53, 0.5);
        close(top.height, -0.016, "groove through the ridge");
        assert_eq!(top.material, GROOVE);
        // Rising towards +u (its rim at u = 0.55): the normal leans to −u.
        assert!((top.normal - DVec3::new(-0.04, 0.0, 0.05).normalize()).length() < 1e-12);
        let top = at(0.555, 0.5);
        close(top.height, 0.04, "ridge beside the groove");
        let top = at(0.53, 0.7);
        close(top.height, -0.016, "groove alone");
    }

    #[test]
    fn a_round_cap_is_a_cone_and_a_butt_end_a_plane() {
        let (b, scene) = baked(
            r#"{"points": [[0.3, 0.3], [0.7, 0.3]], "profile": "v", "cap": "round"},
               {"points": [[0.3, 0.7], [0.7, 0.7]], "profile": "v", "cap": "butt"}"#,
        );
        let mut rng = StdRng::seed_from_u64(7);
        for _ in 0..500 {
            let w = DVec2::new(rng.random_range(0.0..0.06), rng.random_range(-0.06..0.06));
            let rho = w.length();
            let top = top_surface(&b, &scene.surface, DVec2::new(0.7, 0.3) + w);
            let expected = if rho < 0.05 { -0.04 + 0.8 * rho } else { 0.0 };
            close(top.height, expected, &format!("cone at {w}"));
            if rho < 0.05 && rho > 1e-9 {
                // Facing the axis: the revolved facet.
                let n = (-0.04 * w / rho).extend(0.05).normalize();
                assert!((top.normal - n).length() < 1e-12, "{w}: {}", top.normal);
            }
            let past_butt = top_surface(&b, &scene.surface, DVec2::new(0.7, 0.7) + w);
            let expected = if w.x > 0.0 || w.y.abs() >= 0.05 {
                0.0
            } else {
                -0.04 + 0.8 * w.y.abs()
            };
            close(past_butt.height, expected, &format!("butt end at {w}"));
        }
    }

    #[test]
    fn a_t_junction_stops_at_the_through_centreline() {
        // A deep V runs up into a square groove's strip and ends at its centreline v = 0.5.
        let (b, scene) = baked(
            r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "square"},
               {"points": [[0.5, 0.1], [0.5, 0.52]], "profile": "deep_v"}"#,
        );
        assert!(matches!(
            b.segments[1].end.kind,
            crate::geometry::segments::EndKind::Intersected { by: 0 }
        ));
        let at = |u: f64, v: f64| top_surface(&b, &scene.surface, DVec2::new(u, v));
        close(
            at(0.5, 0.49).height,
            -0.08,
            "the V's bottom before the centreline",
        );
        let floor = at(0.5, 0.51);
        close(floor.height, -0.05, "the square's floor past it");
        assert_eq!(floor.material, FLOOR, "a facet material");
        close(
            at(0.51, 0.45).height,
            -0.064,
            "the V outside the square's strip",
        );
        close(at(0.51, 0.6).height, 0.0, "nothing past the junction");
    }

    /// A random scene: a few paths with assorted profiles (grooves, ridges, undercuts, rims).
    fn random_scene(rng: &mut StdRng) -> Scene {
        let s = rng.random_range(0.5..1.5);
        let profiles = format!(
            r#"{{"v": {{"points": [[{a}, 0], [0, {b}], [{c}, 0]]}},
                "square": {{"points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]]}},
                "ridge": {{"points": [[-0.06, 0], [-0.02, {r}], [0.02, {r}], [0.06, 0]]}},
                "dovetail": {{"points": [[-0.03, 0], [-0.06, -0.05], [0.06, -0.05], [0.03, 0]]}},
                "rim": {{"points": [[-0.07, 0], [-0.05, 0.02], [-0.03, 0], [0, -0.04], [0.03, 0],
                                    [0.05, 0.02], [0.07, 0]]}},
                "overhang": {{"points": [[-0.04, 0], [-0.05, 0.03], [0.02, 0.045], [0.05, 0]]}}}}"#,
            a = -0.05 * s,
            b = -0.04 / s,
            c = 0.03 * s,
            r = 0.04 * s,
        );
        let names = ["v", "square", "ridge", "dovetail", "rim", "overhang"];
        let mut paths = Vec::new();
        for _ in 0..rng.random_range(2..6) {
            let n = rng.random_range(2..5);
            let pts: Vec<String> = (0..n)
                .map(|_| {
                    format!(
                        "[{}, {}]",
                        rng.random_range(0.1..0.9),
                        rng.random_range(0.1..0.9)
                    )
                })
                .collect();
            paths.push(format!(
                r#"{{"points": [{}], "profile": "{}", "material": "{}", "cap": "{}", "closed": {}}}"#,
                pts.join(", "),
                names[rng.random_range(0..names.len())],
                ["groove", "ridge"][rng.random_range(0..2)],
                ["round", "butt"][rng.random_range(0..2)],
                n >= 3 && rng.random_bool(0.2),
            ));
        }
        let grid = if rng.random_bool(0.5) {
            "\"auto\"".to_string()
        } else {
            format!("[{}, {}]", rng.random_range(1..12), rng.random_range(1..12))
        };
        scene_with(&profiles, &paths.join(", "), &grid)
    }

    /// Each texel against dense sampling of the same classification along its vertical line,
    /// over *all* segments (so the grid lists are checked too): just below the height found is
    /// solid, just above it is air, and no sample above it is solid.
    #[test]
    fn agrees_with_dense_sampling_on_random_scenes() {
        let mut rng = StdRng::seed_from_u64(20240611);
        let mut t_junctions = 0;
        for round in 0..8 {
            let scene = random_scene(&mut rng);
            let b = BakedSurface::bake(&scene.surface, &scene.mesh).unwrap();
            t_junctions += b
                .segments
                .iter()
                .filter(|s| {
                    [s.start.kind, s.end.kind].iter().any(|k| {
                        matches!(k, crate::geometry::segments::EndKind::Intersected { .. })
                    })
                })
                .count();
            let all: Vec<u32> = (0..b.segments.len() as u32).collect();
            let (w, h) = (40u32, 32u32);
            let maps = bake_maps(&b, &scene.surface, w, h);
            let (lo, hi) = (b.slab.0 - 0.01, b.slab.1 + 0.01);
            let samples = 1000;
            let mut edges = 0;
            for j in 0..h {
                for i in 0..w {
                    let t = (j * w + i) as usize;
                    let xy = DVec2::new(
                        (i as f64 + 0.5) / w as f64,
                        1.0 - (j as f64 + 0.5) / h as f64,
                    );
                    let height = maps.heights[t] as f64;
                    let exact = top_surface(&b, &scene.surface, xy);
                    assert_eq!(height, exact.height as f32 as f64);
                    let solid = |z: f64| solid_at(&b.segments, &b.shapes, &all, xy.extend(z));
                    let what = format!(
                        "round {round}, texel ({i}, {j}) at {xy}: h = {}",
                        exact.height
                    );
                    assert!(solid(exact.height - 1e-7), "{what}: not solid just below");
                    assert!(!solid(exact.height + 1e-7), "{what}: solid just above");
                    for k in 0..=samples {
                        let z = hi - (hi - lo) * k as f64 / samples as f64;
                        if z <= exact.height + 1e-7 {
                            break;
                        }
                        assert!(!solid(z), "{what}: solid above it at {z}");
                    }
                    let n = DVec3::from_array(maps.normals[t].map(f64::from));
                    assert!((n.length() - 1.0).abs() < 1e-6, "{what}: normal {n}");
                    assert!(n.z > 0.0, "{what}: normal {n} faces down");
                    edges += usize::from(exact.surface != SurfaceId::Base);
                }
            }
            assert!(edges > 0, "round {round}: the features are seen");
        }
        assert!(t_junctions > 0, "some random scene has a T-junction");
    }
}
