//! Perturbed paths made ready for the bake (paper §4.5; docs/semantics.md "Perturbations").
//!
//! A perturbed path's profile is scaled along the path by its width and depth factors. The bake
//! turns it into what the rest of the pipeline already knows, plus one record per segment:
//! - its profile is replaced by the profile scaled by the path's largest factors over [0, 1]
//!   (W, D), so the strip of the T-junction test is the one docs/semantics.md names, and every
//!   footprint, cell list and height bound of the bake stays a true bound;
//! - each segment carries the factors at its two ends relative to (W, D), in [0, 1]; the shader
//!   interpolates them linearly along the segment's axis (the paper stores the path parameter at
//!   both ends of each segment, §4.5), clamped past its ends;
//! - where a factor is not linear in s (sine, poly), the polyline's segments are cut into
//!   collinear pieces short enough that the linear interpolation stays within
//!   [`POSITION_TOLERANCE`] of the true surface (|F''|·Δs²/8 bounds the error of a chord). A cut
//!   is a straight join: both sides have the same profile there, so it adds no wall.
//!
//! A path whose width or depth factor is 0 all along has no geometry: it is left out, and takes
//! part in no T-junction test.

use crate::geometry::segments::{Segment, SegmentScale};
use crate::scene::{Factor, PathFeature, Perturb, Profile, Surface};
use glam::DVec2;
use std::borrow::Cow;
use std::collections::HashMap;

/// Largest distance, in texture units, between the traced surface of a sine or poly factor and
/// the true one (issue 11 asks for 1e-4).
pub const POSITION_TOLERANCE: f64 = 5e-5;

/// Most pieces one path may be cut into (its factors vary too fast beyond that).
pub const MAX_PIECES_PER_PATH: usize = 1 << 20;

/// Shortest piece, in ε: well beyond the ε slack of joins and T-junction tests and the 16 ε
/// margin of the entries near an end (crate::bake::end_cells), so that a cut is a join like any
/// other.
pub const MIN_PIECE_EPSILONS: f64 = 64.0;

/// A surface as the bake sees it: perturbed paths with their scaled profiles and cut polylines,
/// and for each path the scale of each of its segments (`None`: not perturbed).
#[derive(Debug, Clone)]
pub struct Prepared<'a> {
    /// The surface to bake.
    pub surface: Cow<'a, Surface>,
    /// Per path of `surface`, per segment in order, its scale.
    pub scales: Vec<Option<Vec<SegmentScale>>>,
}

/// How finely a factor must be cut over a stretch `ds` of s so that a chord stays within
/// `tolerance` of it.
fn pieces(factor: &Factor, ds: f64, tolerance: f64) -> usize {
    let bound = factor.curvature_bound();
    if bound == 0.0 || ds == 0.0 {
        return 1;
    }
    (ds * (bound / (8.0 * tolerance)).sqrt()).ceil().max(1.0) as usize
}

/// The largest |x| and |y| of a profile: how far a factor's error moves its surface.
fn extent(profile: &Profile) -> f64 {
    profile
        .points
        .iter()
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
}

/// Checks that the perturbed `path` of `profile` can be cut finely enough: at most
/// [`MAX_PIECES_PER_PATH`] pieces, none of those a cut makes shorter than [`MIN_PIECE_EPSILONS`] ε
/// (the bake's ε tests would blur shorter ones). The message says what is wrong.
pub fn check(path: &PathFeature, profile: &Profile, epsilon: f64) -> Result<(), String> {
    let lengths = segment_lengths(path);
    let total: f64 = lengths.iter().sum();
    let tolerance = factor_tolerance(profile);
    let mut pieces_total = 0usize;
    for len in lengths {
        let ds = len / total;
        let m = path_pieces(&path.perturb, ds, tolerance);
        pieces_total = pieces_total.saturating_add(m);
        // An uncut segment is the scene's own (checked longer than ε when it was read); only
        // the pieces a cut makes must stay long.
        if pieces_total > MAX_PIECES_PER_PATH
            || (m > 1 && len / (m as f64) < MIN_PIECE_EPSILONS * epsilon)
        {
            return Err(format!(
                "varies too fast along the path to be traced within {POSITION_TOLERANCE:e} \
                 texture units (it would need pieces shorter than {MIN_PIECE_EPSILONS} ε or more \
                 than {MAX_PIECES_PER_PATH} of them): use fewer periods or a gentler polynomial"
            ));
        }
    }
    Ok(())
}

/// The error allowed in a factor of a path of `profile`: position error ≤ δw·|x| + δd·|y|, so
/// half of [`POSITION_TOLERANCE`] for each factor over the profile's largest coordinate.
fn factor_tolerance(profile: &Profile) -> f64 {
    POSITION_TOLERANCE / (2.0 * extent(profile).max(f64::MIN_POSITIVE))
}

/// The path's cut polyline and, per vertex, its s (a closed path's last vertex is its first
/// again, at s = 1). `None` when the path has no length.
fn cut(path: &PathFeature, profile: &Profile) -> Option<(Vec<DVec2>, Vec<f64>)> {
    let n = path.points.len();
    let lengths = segment_lengths(path);
    let total: f64 = lengths.iter().sum();
    if total <= 0.0 {
        return None;
    }
    let tolerance = factor_tolerance(profile);
    let mut points = Vec::new();
    let mut s = Vec::new();
    let mut run = 0.0;
    for (k, &len) in lengths.iter().enumerate() {
        let (a, b) = (path.points[k], path.points[(k + 1) % n]);
        let (s0, s1) = (run / total, (run + len) / total);
        let m = path_pieces(&path.perturb, s1 - s0, tolerance);
        for j in 0..m {
            let f = j as f64 / m as f64;
            points.push(a.lerp(b, f));
            s.push(s0 + (s1 - s0) * f);
        }
        run += len;
    }
    if !path.closed {
        points.push(path.points[n - 1]);
    }
    s.push(1.0);
    Some((points, s))
}

/// The lengths of a path's segments, in order (closed: the closing one last).
fn segment_lengths(path: &PathFeature) -> Vec<f64> {
    let n = path.points.len();
    let count = if path.closed { n } else { n - 1 };
    (0..count)
        .map(|k| path.points[k].distance(path.points[(k + 1) % n]))
        .collect()
}

/// Pieces a stretch `ds` of s needs for both factors of `perturb` to stay within `tolerance`.
fn path_pieces(perturb: &Perturb, ds: f64, tolerance: f64) -> usize {
    pieces(&perturb.width, ds, tolerance).max(pieces(&perturb.depth, ds, tolerance))
}

/// `surface` ready for the bake (the module's comment says how). Borrowed as it is when no
/// path is perturbed.
pub fn prepare(surface: &Surface) -> Prepared<'_> {
    if surface.paths.iter().all(|p| p.perturb.is_none()) {
        return Prepared {
            surface: Cow::Borrowed(surface),
            scales: vec![None; surface.paths.len()],
        };
    }
    let mut out = Surface {
        base_material: surface.base_material,
        materials: surface.materials.clone(),
        profiles: surface.profiles.clone(),
        paths: Vec::with_capacity(surface.paths.len()),
        grid: surface.grid,
    };
    let mut scales = Vec::with_capacity(surface.paths.len());
    // Scaled profiles by (profile, W, D), each made once.
    let mut scaled: HashMap<(usize, u64, u64), usize> = HashMap::new();
    for path in &surface.paths {
        if path.perturb.is_none() {
            out.paths.push(path.clone());
            scales.push(None);
            continue;
        }
        let Perturb { width, depth } = &path.perturb;
        let (w_max, d_max) = (width.range().1, depth.range().1);
        if w_max <= 0.0 || d_max <= 0.0 {
            continue;
        }
        let (name, profile) = &surface.profiles[path.profile];
        let Some((points, s)) = cut(path, profile) else {
            continue;
        };
        let key = (path.profile, w_max.to_bits(), d_max.to_bits());
        let index = *scaled.entry(key).or_insert_with(|| {
            out.profiles.push((
                format!("{name} × ({w_max}, {d_max})"),
                Profile {
                    points: profile
                        .points
                        .iter()
                        .map(|p| DVec2::new(p.x * w_max, p.y * d_max))
                        .collect(),
                    facet_materials: profile.facet_materials.clone(),
                },
            ));
            out.profiles.len() - 1
        });
        let relative = |s: f64| {
            let (w, d) = path.perturb.at(s);
            ((w / w_max).clamp(0.0, 1.0), (d / d_max).clamp(0.0, 1.0))
        };
        // d/d(along) = d/ds / the path's length.
        let length: f64 = segment_lengths(path).iter().sum();
        let slopes = |s: f64| {
            let (w, d) = path.perturb.slopes(s);
            (w / (w_max * length), d / (d_max * length))
        };
        let segments = s
            .windows(2)
            .map(|pair| {
                let ((wa, da), (wb, db)) = (relative(pair[0]), relative(pair[1]));
                let ((sa, ta), (sb, tb)) = (slopes(pair[0]), slopes(pair[1]));
                SegmentScale {
                    width: [wa, wb],
                    depth: [da, db],
                    width_slope: [sa, sb],
                    depth_slope: [ta, tb],
                }
            })
            .collect();
        out.paths.push(PathFeature {
            points,
            profile: index,
            material: path.material,
            closed: path.closed,
            cap: path.cap,
            perturb: Perturb::NONE,
        });
        scales.push(Some(segments));
    }
    Prepared {
        surface: Cow::Owned(out),
        scales,
    }
}

/// Gives each segment of `segments` (of the prepared surface, in path order) its scale.
pub fn assign_scales(segments: &mut [Segment], scales: &[Option<Vec<SegmentScale>>]) {
    if scales.iter().all(Option::is_none) {
        return;
    }
    let mut next = vec![0usize; scales.len()];
    for seg in segments {
        if let Some(list) = &scales[seg.path] {
            seg.scale = Some(list[next[seg.path]]);
            next[seg.path] += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BakedSurface;
    use crate::cpu::classify::classify;
    use crate::geometry::profile::Class;
    use crate::geometry::segments::EndKind;
    use glam::DVec3;

    fn scene_text(paths: &str) -> String {
        format!(
            r#"{{"groovers_scene": 1,
               "camera": {{"eye": [0.5, 0.5, 2], "target": [0.5, 0.5, 0], "up": [0, 1, 0],
                           "projection": "orthographic", "ortho_height": 1}},
               "mesh": {{"type": "plane", "size": [1, 1]}},
               "surface": {{"base_material": "m", "materials": {{"m": {{"diffuse": [1, 1, 1]}}}},
                 "profiles": {{"v": {{"points": [[-0.02, 0], [0, -0.02], [0.02, 0]]}}}},
                 "paths": [{paths}]}}}}"#
        )
    }

    fn scene(paths: &str) -> crate::Scene {
        crate::parse_scene_json(&scene_text(paths)).unwrap()
    }

    fn bake(paths: &str) -> BakedSurface {
        let s = scene(paths);
        BakedSurface::bake(&s.surface, &s.mesh).unwrap()
    }

    #[test]
    fn an_unperturbed_surface_is_baked_as_it_is() {
        let s = scene(r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"}"#);
        let prepared = prepare(&s.surface);
        assert!(matches!(prepared.surface, Cow::Borrowed(_)));
        assert!(prepared.scales.iter().all(Option::is_none));
    }

    #[test]
    fn a_linear_factor_is_stored_at_each_segment_end_relative_to_its_largest() {
        // s = 0 at (0.1, 0.5), 0.75 at (0.7, 0.5), 1 at (0.9, 0.5); width 2 → 1, depth 1.
        let b = bake(
            r#"{"points": [[0.1, 0.5], [0.7, 0.5], [0.9, 0.5]], "profile": "v",
                "perturb": {"width": {"linear": [2, 1]}}}"#,
        );
        assert_eq!(b.segments.len(), 2, "a linear factor needs no cuts");
        let k0 = b.segments[0].scale.unwrap();
        let k1 = b.segments[1].scale.unwrap();
        assert!((k0.width[0] - 1.0).abs() < 1e-12 && (k0.width[1] - 0.625).abs() < 1e-12);
        assert!((k1.width[0] - 0.625).abs() < 1e-12 && (k1.width[1] - 0.5).abs() < 1e-12);
        assert_eq!(k0.depth, [1.0, 1.0]);
        // The profile is scaled by the largest factors: x by 2, y by 1.
        let shape = &b.shapes[b.segments[0].profile];
        assert!((shape.x_max - 0.04).abs() < 1e-12 && (shape.y_min + 0.02).abs() < 1e-12);
        // Halfway along the first segment the groove is 2·(1 − 0.1875)·0.02 wide each side.
        let half = 0.02 * 2.0 * (1.0 - 0.375 / 2.0);
        let s = &b.segments[0];
        let p = &b.shapes[s.profile];
        assert_eq!(
            classify(s, p, DVec3::new(0.4, 0.5 + half - 1e-6, -1e-9)),
            Class::Sub
        );
        assert_eq!(
            classify(s, p, DVec3::new(0.4, 0.5 + half + 1e-6, -1e-9)),
            Class::None
        );
    }

    #[test]
    fn sine_factors_are_cut_within_the_tolerance() {
        let b = bake(
            r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v",
                "perturb": {"depth": {"sine": {"mean": 1, "amplitude": 0.5, "periods": 3}}}}"#,
        );
        assert!(b.segments.len() > 10, "{} pieces", b.segments.len());
        let f = Factor::Sine {
            mean: 1.0,
            amplitude: 0.5,
            periods: 3.0,
            phase: 0.0,
        };
        let largest = 1.5;
        let mut worst = 0.0f64;
        for s in &b.segments {
            let k = s.scale.unwrap();
            assert!(matches!(s.start.kind, EndKind::Mitre | EndKind::Free(_)));
            for j in 0..=20 {
                let t = j as f64 / 20.0;
                let u = s.a.x + (s.b.x - s.a.x) * t;
                let true_depth = f.at((u - 0.1) / 0.8);
                let traced = largest * (k.depth[0] + (k.depth[1] - k.depth[0]) * t);
                worst = worst.max((true_depth - traced).abs() * 0.02);
            }
        }
        assert!(worst <= POSITION_TOLERANCE / 2.0, "{worst}");
    }

    #[test]
    fn a_path_of_zero_width_is_left_out_and_ends_no_other() {
        let b = bake(
            r#"{"points": [[0.5, 0.1], [0.5, 0.9]], "profile": "v",
                "perturb": {"width": {"linear": [0, 0]}}},
               {"points": [[0.1, 0.5], [0.5, 0.5]], "profile": "v"}"#,
        );
        assert_eq!(b.segments.len(), 1);
        assert_eq!(
            b.segments[0].end.kind,
            EndKind::Free(crate::scene::Cap::Round)
        );
    }

    #[test]
    fn the_t_junction_strip_is_the_largest_width() {
        // The end at (0.5, 0.53) lies 0.03 from the through path's centreline: outside its
        // profile's strip (0.02), inside the strip at its largest width factor 2.
        let b = bake(
            r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v",
                "perturb": {"width": {"linear": [2, 0.5]}}},
               {"points": [[0.5, 0.9], [0.5, 0.53]], "profile": "v"}"#,
        );
        let ending = b.segments.iter().find(|s| s.scale.is_none()).unwrap();
        assert!(matches!(ending.end.kind, EndKind::Intersected { .. }));
    }

    #[test]
    fn a_closed_path_meets_s_1_and_s_0_at_its_first_point() {
        let b = bake(
            r#"{"points": [[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8]], "profile": "v",
                "closed": true, "perturb": {"depth": {"linear": [1, 0.5]}}}"#,
        );
        assert_eq!(b.segments.len(), 4);
        assert_eq!(b.segments[0].scale.unwrap().depth[0], 1.0);
        assert_eq!(b.segments[3].scale.unwrap().depth[1], 0.5);
    }

    #[test]
    fn short_segments_of_a_linear_factor_are_not_cut_and_not_refused() {
        // A segment of 5e-4 (500 ε), as curves flatten into: a linear factor cuts nothing.
        let b = bake(
            r#"{"points": [[0.1, 0.5], [0.5, 0.5], [0.5005, 0.5], [0.9, 0.6]], "profile": "v",
                "perturb": {"width": {"linear": [1, 0.2]}}}"#,
        );
        assert_eq!(b.segments.len(), 3);
    }

    #[test]
    fn factors_varying_too_fast_are_refused_naming_the_field() {
        let text = r#"{"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v",
                       "perturb": {"width": {"sine": {"mean": 1, "amplitude": 0.5, "periods": 1e9}}}}"#;
        let doc = scene_text(text);
        let e = crate::parse_scene_json(&doc).unwrap_err().to_string();
        assert!(
            e.starts_with("surface.paths[0].perturb: varies too fast"),
            "{e}"
        );
    }
}
