//! Curves → polylines, within a tolerance (docs/semantics.md: "curves are flattened within a
//! tolerance").
//!
//! A path given as SVG path data ([`super::svg`]) is a chain of lines, cubic and quadratic
//! Béziers and elliptical arcs. [`flatten_subpath`] turns it into the polyline the rest of
//! groovers works with, keeping every command's end point exactly and adding points in between
//! so that
//!
//! - (a) every point of the curve lies within `tolerance` of the polyline and every point of
//!   the polyline within `tolerance` of the curve (the Hausdorff distance is at most
//!   `tolerance`), and
//! - (b) consecutive pieces of one curve turn by at most [`MAX_TURN_DEG`], so that the mitred
//!   joins along a curve (docs/semantics.md "Join") come out smooth. The same holds across a command
//!   boundary where the curve's direction is continuous; corners the data draws (a direction
//!   that jumps, a cusp) stay corners.
//!
//! **Cubics** are subdivided recursively at t = ½ (de Casteljau) until each piece is flat and
//! straight enough. Flatness: with u = 3P1 − 2P0 − P3 and v = 3P2 − P0 − 2P3,
//! B(t) − L(t) = (1−t)t((1−t)u + tv) where L(t) = (1−t)P0 + tP3 runs along the chord, so
//! |B(t) − L(t)| ≤ ¼·√(max(uₓ², vₓ²) + max(u_y², v_y²)) for all t: every curve point is that
//! close to the chord point of the same t and vice versa. Turn: a piece's chord, its start
//! tangent (P1 − P0) and end tangent (P3 − P2) are compared; when each tangent is within
//! [`MAX_TURN_DEG`]/2 of the chord, the chords of two neighbouring pieces, which share the
//! tangent at their common point, are within [`MAX_TURN_DEG`] of each other.
//! **Quadratics** are elevated to cubics (exact). **Arcs** follow the SVG spec's appendix F.6:
//! a zero radius makes a straight line, identical end points draw nothing, radii too small to
//! reach the end point are scaled up (F.6.6), and the endpoint parametrisation is converted to
//! centre and angles (F.6.5). An arc E(t) = c + R(φ)(rx cos t, ry sin t) is cut into equal
//! steps of t: the chord of [t0, t1] is parallel to the tangent at (t0 + t1)/2 (an affine image
//! of a circle's), so consecutive chords turn by the tangent's turn between the two mid
//! parameters, at most the step times the largest turn rate rx·ry/|E'|²; and
//! |E(t) − L(t)| ≤ h²/8 · max|E''| for a step h. Steps are chosen from both bounds, on pieces
//! split where the turn rate varies by more than 2× (the ends of a thin ellipse).
//!
//! Very small detail: pieces shorter than `min_length` are not split further for the turn
//! bound (a cusp turns 180° however finely it is cut), and added points closer than
//! `min_length` to the previous point, or to the command's end point, are dropped, so that the
//! polyline never gets segments shorter than that from flattening alone. The tolerance still
//! holds: the curves are flattened within `tolerance − 2δ` (δ = min(`min_length`,
//! `tolerance`/4)), and dropping points moves the polyline by at most 2δ.

use super::svg::{Command, Subpath};
use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The largest turn between consecutive pieces of a flattened curve, degrees.
pub const MAX_TURN_DEG: f64 = 5.0;

const MAX_TURN: f64 = MAX_TURN_DEG * PI / 180.0;
const HALF_TURN: f64 = MAX_TURN / 2.0;

/// Deepest recursive subdivision (a safety net; the point budget stops runaway curves first).
const MAX_DEPTH: u32 = 48;

/// How finely to flatten.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flattening {
    /// Largest distance allowed between the curve and its polyline; positive and finite.
    pub tolerance: f64,
    /// Length below which pieces are not split for the turn bound and added points are
    /// dropped (see the module docs); ≥ 0, at most `tolerance`/4 is used.
    pub min_length: f64,
    /// Most points the polyline may have.
    pub max_points: usize,
}

/// Why a curve could not be flattened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlattenError {
    /// The polyline would need more than `limit` points (the tolerance is too small for the
    /// curve).
    TooManyPoints {
        /// The limit ([`Flattening::max_points`]).
        limit: usize,
    },
}

/// A point of a flattened path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Where it is.
    pub point: DVec2,
    /// Character index (from 0) in the path data of the command that made it.
    pub offset: usize,
    /// Whether flattening added it (false: the start, or a command's end point).
    pub generated: bool,
}

/// Flattens one subpath: its start, then for each command the points in between and its end
/// point. Consecutive duplicates are *not* removed (that, and closing, is the caller's).
pub fn flatten_subpath(sub: &Subpath, f: &Flattening) -> Result<Vec<Vertex>, FlattenError> {
    let delta = f.min_length.min(f.tolerance / 4.0).max(0.0);
    let mut out = vec![Vertex {
        point: sub.start,
        offset: sub.start_offset,
        generated: false,
    }];
    let mut sink = Sink {
        out: &mut out,
        delta,
        max_points: f.max_points,
        offset: sub.start_offset,
    };
    let tolerance = f.tolerance - 2.0 * delta;
    let mut current = sub.start;
    for located in &sub.commands {
        sink.offset = located.offset;
        match located.command {
            Command::LineTo(p) => sink.end(p)?,
            Command::CubicTo { c1, c2, to } => {
                flatten_cubic([current, c1, c2, to], tolerance, delta, &mut sink)?
            }
            Command::QuadTo { c, to } => {
                let [p0, p1, p2, p3] = elevate(current, c, to);
                flatten_cubic([p0, p1, p2, p3], tolerance, delta, &mut sink)?
            }
            Command::ArcTo {
                radii,
                x_axis_rotation_deg,
                large_arc,
                sweep,
                to,
            } => {
                match endpoint_to_center(current, to, radii, x_axis_rotation_deg, large_arc, sweep)
                {
                    ArcShape::Nothing => {}
                    ArcShape::Line => sink.end(to)?,
                    ArcShape::Ellipse(e) => flatten_ellipse(&e, to, tolerance, delta, &mut sink)?,
                }
            }
            Command::ArcAbout {
                center,
                sweep_deg,
                to,
            } => {
                let radius = current - center;
                let circle = Ellipse {
                    center,
                    radii: DVec2::splat(radius.length()),
                    rotation: 0.0,
                    start: radius.y.atan2(radius.x),
                    sweep: sweep_deg.to_radians(),
                };
                flatten_ellipse(&circle, to, tolerance, delta, &mut sink)?
            }
            Command::MoveTo(_) | Command::Close => {}
        }
        if let Some(p) = located.command.end() {
            current = p;
        }
    }
    Ok(out)
}

/// Collects the polyline, dropping added points that are too close (module docs).
struct Sink<'a> {
    out: &'a mut Vec<Vertex>,
    delta: f64,
    max_points: usize,
    offset: usize,
}

impl Sink<'_> {
    fn push(&mut self, point: DVec2, generated: bool) -> Result<(), FlattenError> {
        if self.out.len() >= self.max_points {
            return Err(FlattenError::TooManyPoints {
                limit: self.max_points,
            });
        }
        self.out.push(Vertex {
            point,
            offset: self.offset,
            generated,
        });
        Ok(())
    }

    fn remaining(&self) -> usize {
        self.max_points.saturating_sub(self.out.len())
    }

    /// A point flattening adds inside a command.
    fn generated(&mut self, p: DVec2) -> Result<(), FlattenError> {
        if self
            .out
            .last()
            .is_some_and(|last| last.point.distance(p) < self.delta)
        {
            return Ok(());
        }
        self.push(p, true)
    }

    /// A command's end point, kept exactly.
    fn end(&mut self, p: DVec2) -> Result<(), FlattenError> {
        while self
            .out
            .last()
            .is_some_and(|last| last.generated && last.point.distance(p) < self.delta)
        {
            self.out.pop();
        }
        self.push(p, false)
    }
}

/// The cubic with the same curve as the quadratic Bézier (p0, c, p2).
pub fn elevate(p0: DVec2, c: DVec2, p2: DVec2) -> [DVec2; 4] {
    [
        p0,
        p0 + (c - p0) * (2.0 / 3.0),
        p2 + (c - p2) * (2.0 / 3.0),
        p2,
    ]
}

/// The point at `t` of the cubic Bézier `p`.
pub fn cubic_point(p: &[DVec2; 4], t: f64) -> DVec2 {
    let s = 1.0 - t;
    p[0] * (s * s * s) + p[1] * (3.0 * s * s * t) + p[2] * (3.0 * s * t * t) + p[3] * (t * t * t)
}

/// An upper bound of the distance between the cubic and its chord, point for point in t.
pub fn cubic_flatness(p: &[DVec2; 4]) -> f64 {
    let u = 3.0 * p[1] - 2.0 * p[0] - p[3];
    let v = 3.0 * p[2] - p[0] - 2.0 * p[3];
    0.25 * DVec2::new(u.x.abs().max(v.x.abs()), u.y.abs().max(v.y.abs())).length()
}

fn split_half(p: &[DVec2; 4]) -> ([DVec2; 4], [DVec2; 4]) {
    let ab = (p[0] + p[1]) * 0.5;
    let bc = (p[1] + p[2]) * 0.5;
    let cd = (p[2] + p[3]) * 0.5;
    let abc = (ab + bc) * 0.5;
    let bcd = (bc + cd) * 0.5;
    let mid = (abc + bcd) * 0.5;
    ([p[0], ab, abc, mid], [mid, bcd, cd, p[3]])
}

/// The angle between two non-zero vectors, in [0, π].
fn angle(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).abs().atan2(a.dot(b))
}

fn first_nonzero(candidates: [DVec2; 3]) -> DVec2 {
    candidates
        .into_iter()
        .find(|v| *v != DVec2::ZERO)
        .unwrap_or(DVec2::ZERO)
}

fn cubic_needs_split(p: &[DVec2; 4], tolerance: f64, min_length: f64) -> bool {
    let flatness = cubic_flatness(p);
    if flatness.is_nan() || flatness > tolerance {
        return true;
    }
    let control_length = (p[1] - p[0]).length() + (p[2] - p[1]).length() + (p[3] - p[2]).length();
    if control_length <= min_length {
        return false;
    }
    let chord = p[3] - p[0];
    if chord == DVec2::ZERO {
        // A closed loop (or a point, which control_length already let through).
        return true;
    }
    let start = first_nonzero([p[1] - p[0], p[2] - p[0], chord]);
    let end = first_nonzero([p[3] - p[2], p[3] - p[1], chord]);
    angle(start, chord) > HALF_TURN || angle(chord, end) > HALF_TURN
}

fn flatten_cubic(
    p: [DVec2; 4],
    tolerance: f64,
    min_length: f64,
    sink: &mut Sink,
) -> Result<(), FlattenError> {
    fn piece(
        p: &[DVec2; 4],
        depth: u32,
        last: bool,
        tolerance: f64,
        min_length: f64,
        sink: &mut Sink,
    ) -> Result<(), FlattenError> {
        if depth < MAX_DEPTH && cubic_needs_split(p, tolerance, min_length) {
            let (a, b) = split_half(p);
            piece(&a, depth + 1, false, tolerance, min_length, sink)?;
            piece(&b, depth + 1, last, tolerance, min_length, sink)
        } else if last {
            Ok(())
        } else {
            sink.generated(p[3])
        }
    }
    piece(&p, 0, true, tolerance, min_length, sink)?;
    sink.end(p[3])
}

/// What an SVG arc command draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArcShape {
    /// Nothing: the end points are the same (SVG F.6.2: the segment is omitted).
    Nothing,
    /// A straight line to the end point: a radius is zero (SVG F.6.2).
    Line,
    /// Part of an ellipse.
    Ellipse(Ellipse),
}

/// An elliptical arc in centre parametrisation: E(t) = center + R(rotation)(rx cos t, ry sin t)
/// for t from `start` to `start + sweep`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// The centre.
    pub center: DVec2,
    /// The radii (rx, ry), positive, after the out-of-range correction.
    pub radii: DVec2,
    /// Rotation of the x axis, radians.
    pub rotation: f64,
    /// Parameter of the start point, radians.
    pub start: f64,
    /// Signed parameter span, radians, in [−2π, 2π] (positive: towards +y).
    pub sweep: f64,
}

impl Ellipse {
    /// The point of parameter `t`.
    pub fn at(&self, t: f64) -> DVec2 {
        let local = DVec2::new(self.radii.x * t.cos(), self.radii.y * t.sin());
        self.center + DVec2::from_angle(self.rotation).rotate(local)
    }

    /// Extremes over [t0, t1] of rx² sin²t + ry² cos²t (the squared speed |E'|²) and of
    /// rx² cos²t + ry² sin²t (|E''|²); both have their extremes at multiples of π/2.
    fn ranges(&self, t0: f64, t1: f64) -> ((f64, f64), f64) {
        let (a2, b2) = (self.radii.x * self.radii.x, self.radii.y * self.radii.y);
        let speed2 = |t: f64| a2 * t.sin().powi(2) + b2 * t.cos().powi(2);
        let acc2 = |t: f64| a2 * t.cos().powi(2) + b2 * t.sin().powi(2);
        let (lo, hi) = (t0.min(t1), t0.max(t1));
        let mut s = (speed2(lo).min(speed2(hi)), speed2(lo).max(speed2(hi)));
        let mut acc = acc2(lo).max(acc2(hi));
        let mut k = (lo / FRAC_PI_2).floor() + 1.0;
        while k * FRAC_PI_2 < hi {
            // At multiples of π/2 the values are exactly rx² or ry².
            let (sv, av) = if (k as i64).rem_euclid(2) == 0 {
                (b2, a2)
            } else {
                (a2, b2)
            };
            s = (s.0.min(sv), s.1.max(sv));
            acc = acc.max(av);
            k += 1.0;
        }
        (s, acc)
    }
}

/// SVG's endpoint → centre conversion (appendix F.6.5), with the radius corrections of F.6.2
/// and F.6.6: radii are taken as absolute values and scaled up uniformly when too small for
/// the ellipse to reach from `from` to `to`.
pub fn endpoint_to_center(
    from: DVec2,
    to: DVec2,
    radii: DVec2,
    x_axis_rotation_deg: f64,
    large_arc: bool,
    sweep: bool,
) -> ArcShape {
    if from == to {
        return ArcShape::Nothing;
    }
    let (mut rx, mut ry) = (radii.x.abs(), radii.y.abs());
    if rx == 0.0 || ry == 0.0 {
        return ArcShape::Line;
    }
    let phi = (x_axis_rotation_deg % 360.0).to_radians();
    let (sin, cos) = phi.sin_cos();
    let half = (from - to) * 0.5;
    let x1 = cos * half.x + sin * half.y;
    let y1 = -sin * half.x + cos * half.y;
    let lambda = (x1 / rx).powi(2) + (y1 / ry).powi(2);
    if lambda > 1.0 {
        let s = lambda.sqrt();
        rx *= s;
        ry *= s;
    }
    let (rx2, ry2) = (rx * rx, ry * ry);
    let num = rx2 * ry2 - rx2 * y1 * y1 - ry2 * x1 * x1;
    let den = rx2 * y1 * y1 + ry2 * x1 * x1;
    let mut coef = (num / den).max(0.0).sqrt();
    if large_arc == sweep {
        coef = -coef;
    }
    let cx1 = coef * rx * y1 / ry;
    let cy1 = -coef * ry * x1 / rx;
    let mid = (from + to) * 0.5;
    let center = DVec2::new(cos * cx1 - sin * cy1, sin * cx1 + cos * cy1) + mid;
    let u = DVec2::new((x1 - cx1) / rx, (y1 - cy1) / ry);
    let v = DVec2::new((-x1 - cx1) / rx, (-y1 - cy1) / ry);
    let start = u.y.atan2(u.x);
    let mut delta = u.perp_dot(v).atan2(u.dot(v));
    if !sweep && delta > 0.0 {
        delta -= TAU;
    } else if sweep && delta < 0.0 {
        delta += TAU;
    }
    ArcShape::Ellipse(Ellipse {
        center,
        radii: DVec2::new(rx, ry),
        rotation: phi,
        start,
        sweep: delta,
    })
}

/// How many equal steps make `span` ≤ `step` each (a hair of slack so that rounding in an
/// exact quotient, e.g. 180° / 5°, does not add a step).
fn steps(span: f64, step: f64) -> f64 {
    (span / step * (1.0 - 1e-12)).ceil()
}

fn flatten_ellipse(
    e: &Ellipse,
    to: DVec2,
    tolerance: f64,
    min_length: f64,
    sink: &mut Sink,
) -> Result<(), FlattenError> {
    let arc = ArcFlattening {
        e,
        tolerance,
        min_length,
    };
    arc.piece(e.start, e.start + e.sweep, 0, true, sink)?;
    sink.end(to)
}

struct ArcFlattening<'e> {
    e: &'e Ellipse,
    tolerance: f64,
    min_length: f64,
}

impl ArcFlattening<'_> {
    /// The turn rate of the tangent per unit of t where the squared speed is `speed2`.
    fn rate(&self, speed2: f64) -> f64 {
        self.e.radii.x * self.e.radii.y / speed2
    }

    /// Emits the points of t ∈ (t0, t1] (without t1 when `last`: the caller adds the exact
    /// end point).
    fn piece(
        &self,
        t0: f64,
        t1: f64,
        depth: u32,
        last: bool,
        sink: &mut Sink,
    ) -> Result<(), FlattenError> {
        let h = (t1 - t0).abs();
        let ((speed2_min, speed2_max), acc2_max) = self.e.ranges(t0, t1);
        // The arc length of the piece is at most h·max|E'|.
        let turn_applies = h * speed2_max.sqrt() > self.min_length;
        let n_turn = if turn_applies {
            steps(h * self.rate(speed2_min), MAX_TURN)
        } else {
            1.0
        };
        if turn_applies
            && n_turn > 1.0
            && self.rate(speed2_min) > 2.0 * self.rate(speed2_max)
            && depth < MAX_DEPTH
        {
            // The turn rate varies a lot (near the ends of a thin ellipse): refine where needed.
            let mid = 0.5 * (t0 + t1);
            self.piece(t0, mid, depth + 1, false, sink)?;
            return self.piece(mid, t1, depth + 1, last, sink);
        }
        // |E − chord| ≤ h²/8 · max|E''| for a step h.
        let n_tolerance = steps(h, (8.0 * self.tolerance / acc2_max.sqrt()).sqrt());
        let n = n_turn.max(n_tolerance).max(1.0);
        if n.is_nan() || n > sink.remaining() as f64 {
            return Err(FlattenError::TooManyPoints {
                limit: sink.max_points,
            });
        }
        let n = n as usize;
        for k in 1..=n {
            if k == n && last {
                break;
            }
            let t = if k == n {
                t1
            } else {
                t0 + (t1 - t0) * (k as f64 / n as f64)
            };
            sink.generated(self.e.at(t))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::svg::parse_subpath;
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn flatten(d: &str, tolerance: f64, min_length: f64) -> Vec<DVec2> {
        let sub = parse_subpath(d).unwrap();
        flatten_subpath(
            &sub,
            &Flattening {
                tolerance,
                min_length,
                max_points: 1_000_000,
            },
        )
        .unwrap()
        .into_iter()
        .map(|v| v.point)
        .collect()
    }

    fn distance_to_segment(q: DVec2, a: DVec2, b: DVec2) -> f64 {
        let ab = b - a;
        let t = if ab == DVec2::ZERO {
            0.0
        } else {
            ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        };
        q.distance(a + ab * t)
    }

    fn distance_to_polyline(q: DVec2, poly: &[DVec2]) -> f64 {
        poly.windows(2)
            .map(|w| distance_to_segment(q, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    /// The Hausdorff distance between the curve `c` (on parameters [0, 1]) and `poly`, up to
    /// sampling: the curve's points are sampled densely, and each point of the polyline is
    /// compared with the nearest sample, refined by a golden-section search on the true curve.
    /// Both directions can only overestimate the true distance.
    fn hausdorff(c: impl Fn(f64) -> DVec2, poly: &[DVec2]) -> f64 {
        let forward = (0..=2000)
            .map(|k| distance_to_polyline(c(k as f64 / 2000.0), poly))
            .fold(0.0, f64::max);
        const N: usize = 1000;
        let coarse: Vec<DVec2> = (0..=N).map(|k| c(k as f64 / N as f64)).collect();
        let spacing = coarse
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .fold(0.0, f64::max);
        let to_curve = |q: DVec2| {
            let d: Vec<f64> = coarse.iter().map(|s| s.distance(q)).collect();
            let best = d.iter().copied().fold(f64::INFINITY, f64::min);
            let mut found = best;
            // Refine every local minimum that may hide a nearer point (the curve may pass by
            // more than once).
            for i in 0..=N {
                let local = (i == 0 || d[i] <= d[i - 1]) && (i == N || d[i] <= d[i + 1]);
                if !local || d[i] > best + spacing {
                    continue;
                }
                let (mut lo, mut hi) = (
                    i.saturating_sub(1) as f64 / N as f64,
                    (i + 1).min(N) as f64 / N as f64,
                );
                let g = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..45 {
                    let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
                    if c(a).distance(q) < c(b).distance(q) {
                        hi = b;
                    } else {
                        lo = a;
                    }
                }
                found = found.min(c(0.5 * (lo + hi)).distance(q));
            }
            found
        };
        let backward = poly
            .windows(2)
            .flat_map(|w| (1..=4).map(move |k| w[0].lerp(w[1], k as f64 / 5.0)))
            .map(to_curve)
            .fold(0.0, f64::max);
        forward.max(backward)
    }

    /// Turns (degrees) between consecutive segments of `poly`.
    fn turns(poly: &[DVec2]) -> Vec<f64> {
        poly.windows(3)
            .map(|w| angle(w[1] - w[0], w[2] - w[1]).to_degrees())
            .collect()
    }

    fn random_point(rng: &mut StdRng) -> DVec2 {
        p(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
    }

    fn cubic_curve(c: [DVec2; 4]) -> impl Fn(f64) -> DVec2 {
        move |t| cubic_point(&c, t)
    }

    fn arc_curve(e: Ellipse) -> impl Fn(f64) -> DVec2 {
        move |t| e.at(e.start + e.sweep * t)
    }

    #[test]
    fn the_flatness_bound_holds() {
        let mut rng = StdRng::seed_from_u64(1);
        for _ in 0..2000 {
            let c = [(); 4].map(|_| random_point(&mut rng));
            let bound = cubic_flatness(&c);
            for k in 0..=64 {
                let t = k as f64 / 64.0;
                let chord = c[0].lerp(c[3], t);
                assert!(cubic_point(&c, t).distance(chord) <= bound * (1.0 + 1e-12) + 1e-15);
            }
        }
    }

    #[test]
    fn random_cubics_stay_within_the_tolerance_and_turn_at_most_5_degrees() {
        let mut rng = StdRng::seed_from_u64(2);
        for i in 0..120 {
            let c = [(); 4].map(|_| random_point(&mut rng));
            let tolerance = [1e-1, 1e-2, 1e-3, 1e-4][i % 4];
            let d = format!(
                "M {} {} C {} {} {} {} {} {}",
                c[0].x, c[0].y, c[1].x, c[1].y, c[2].x, c[2].y, c[3].x, c[3].y
            );
            let poly = flatten(&d, tolerance, 0.0);
            assert_eq!((poly[0], *poly.last().unwrap()), (c[0], c[3]));
            let error = hausdorff(cubic_curve(c), &poly);
            assert!(
                error <= tolerance * (1.0 + 1e-9),
                "{d}: error {error} > {tolerance}"
            );
            let worst = turns(&poly).into_iter().fold(0.0, f64::max);
            assert!(worst <= MAX_TURN_DEG + 1e-9, "{d}: turns by {worst}°");
        }
    }

    #[test]
    fn dropping_close_points_keeps_the_tolerance() {
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..100 {
            let c = [(); 4].map(|_| random_point(&mut rng));
            let tolerance = 1e-2;
            let d = format!(
                "M {} {} C {} {} {} {} {} {}",
                c[0].x, c[0].y, c[1].x, c[1].y, c[2].x, c[2].y, c[3].x, c[3].y
            );
            let min_length = 2e-3;
            let poly = flatten(&d, tolerance, min_length);
            let error = hausdorff(cubic_curve(c), &poly);
            assert!(error <= tolerance * (1.0 + 1e-9), "{d}: error {error}");
            for w in poly.windows(2) {
                assert!(w[0].distance(w[1]) >= min_length, "{d}: {w:?}");
            }
        }
    }

    #[test]
    fn finer_tolerances_give_more_points() {
        let d = "M 0 0 C 0 1 1 1 1 0";
        let counts: Vec<usize> = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5]
            .iter()
            .map(|&t| flatten(d, t, 0.0).len())
            .collect();
        assert!(counts.windows(2).all(|w| w[0] <= w[1]), "{counts:?}");
        assert!(counts[4] > counts[0]);
    }

    #[test]
    fn quadratics_are_flattened_as_their_cubics() {
        let mut rng = StdRng::seed_from_u64(4);
        for _ in 0..100 {
            let [a, c, b] = [(); 3].map(|_| random_point(&mut rng));
            let d = format!("M {} {} Q {} {} {} {}", a.x, a.y, c.x, c.y, b.x, b.y);
            let poly = flatten(&d, 1e-3, 0.0);
            let quadratic =
                |t: f64| a * (1.0 - t).powi(2) + c * (2.0 * t * (1.0 - t)) + b * (t * t);
            assert!(hausdorff(quadratic, &poly) <= 1e-3 * (1.0 + 1e-9), "{d}");
            assert!(
                turns(&poly).into_iter().all(|t| t <= MAX_TURN_DEG + 1e-9),
                "{d}"
            );
        }
    }

    #[test]
    fn lines_are_kept_as_they_are() {
        assert_eq!(
            flatten("M 0 0 L 1 0 H 2 V 1 Z", 1e-3, 0.0),
            vec![p(0., 0.), p(1., 0.), p(2., 0.), p(2., 1.)]
        );
        // A straight cubic adds nothing.
        assert_eq!(
            flatten("M 0 0 C 1 0 2 0 3 0", 1e-3, 0.0),
            vec![p(0., 0.), p(3., 0.)]
        );
    }

    #[test]
    fn random_arcs_stay_within_the_tolerance_and_turn_at_most_5_degrees() {
        let mut rng = StdRng::seed_from_u64(5);
        for i in 0..120 {
            let (a, b) = (random_point(&mut rng), random_point(&mut rng));
            let radii = p(rng.random_range(0.05..1.5), rng.random_range(0.05..1.5));
            let rotation: f64 = rng.random_range(-180.0..180.0);
            let (large, sweep) = (rng.random_bool(0.5), rng.random_bool(0.5));
            let tolerance = [1e-1, 1e-2, 1e-3, 1e-4][i % 4];
            let d = format!(
                "M {} {} A {} {} {} {} {} {} {}",
                a.x, a.y, radii.x, radii.y, rotation, large as u8, sweep as u8, b.x, b.y
            );
            let ArcShape::Ellipse(e) = endpoint_to_center(a, b, radii, rotation, large, sweep)
            else {
                panic!("{d}: not an ellipse");
            };
            // The centre parametrisation reaches both end points.
            assert!(e.at(e.start).distance(a) < 1e-9 && e.at(e.start + e.sweep).distance(b) < 1e-9);
            assert_eq!(e.sweep > 0.0, sweep, "{d}");
            assert!(e.sweep.abs() <= TAU);
            let poly = flatten(&d, tolerance, 0.0);
            assert_eq!((poly[0], *poly.last().unwrap()), (a, b));
            let error = hausdorff(arc_curve(e), &poly);
            assert!(
                error <= tolerance * (1.0 + 1e-9),
                "{d}: error {error} > {tolerance}"
            );
            let worst = turns(&poly).into_iter().fold(0.0, f64::max);
            assert!(worst <= MAX_TURN_DEG + 1e-9, "{d}: turns by {worst}°");
        }
    }

    #[test]
    fn thin_ellipses_are_refined_where_they_turn() {
        let d = "M 0 0 A 1 0.01 0 0 1 2 0";
        let poly = flatten(d, 1e-3, 0.0);
        let ArcShape::Ellipse(e) =
            endpoint_to_center(p(0., 0.), p(2., 0.), p(1., 0.01), 0.0, false, true)
        else {
            panic!()
        };
        assert!(hausdorff(arc_curve(e), &poly) <= 1e-3 * (1.0 + 1e-9));
        assert!(turns(&poly).into_iter().all(|t| t <= MAX_TURN_DEG + 1e-9));
        // Equal steps fine enough for the tips would need 100× more points.
        assert!(poly.len() < 400, "{} points", poly.len());
    }

    #[test]
    fn a_circle_in_two_arcs() {
        let d = "M 0.2 0.5 A 0.3 0.3 0 0 1 0.8 0.5 A 0.3 0.3 0 0 1 0.2 0.5 Z";
        let poly = flatten(d, 0.01, 0.0);
        assert_eq!(poly.len(), 73);
        assert_eq!(poly[72], poly[0]);
        for q in &poly {
            assert!((q.distance(p(0.5, 0.5)) - 0.3).abs() < 1e-12);
        }
        let mut all = turns(&poly);
        all.push(angle(poly[72] - poly[71], poly[1] - poly[0]).to_degrees());
        assert!(all.iter().all(|t| (t - 5.0).abs() < 1e-9), "{all:?}");
        // sweep-flag 1 goes towards +y first (the positive-angle direction): from (0.2, 0.5)
        // at angle π, the angle grows, through 3π/2 (y < 0.5).
        assert!(poly[18].y < 0.5 - 0.29);
        // With a coarse tolerance the 5° rule decides; with a fine one the tolerance does.
        assert!(flatten(d, 1e-6, 0.0).len() > 73);
    }

    #[test]
    fn zero_radii_draw_a_line_and_equal_end_points_nothing() {
        assert_eq!(
            flatten("M 0 0 A 0 1 0 0 1 2 0", 1e-3, 0.0),
            vec![p(0., 0.), p(2., 0.)]
        );
        assert_eq!(
            flatten("M 0 0 a 1 0 0 1 1 2 0", 1e-3, 0.0),
            vec![p(0., 0.), p(2., 0.)]
        );
        assert_eq!(
            flatten("M 0 0 A 1 1 0 0 1 0 0 L 1 0", 1e-3, 0.0),
            vec![p(0., 0.), p(1., 0.)]
        );
        assert_eq!(
            endpoint_to_center(p(0., 0.), p(0., 0.), p(1., 1.), 0.0, false, false),
            ArcShape::Nothing
        );
    }

    #[test]
    fn radii_too_small_are_scaled_up() {
        // Radius 0.1 cannot span 2 units: scaled to 1, a half circle about (1, 0).
        let ArcShape::Ellipse(e) =
            endpoint_to_center(p(0., 0.), p(2., 0.), p(0.1, 0.1), 0.0, false, true)
        else {
            panic!()
        };
        assert!((e.radii - p(1., 1.)).length() < 1e-12);
        assert!(e.center.distance(p(1., 0.)) < 1e-12);
        assert!((e.sweep - PI).abs() < 1e-12);
        let poly = flatten("M 0 0 A 0.1 0.1 0 0 1 2 0", 1e-3, 0.0);
        for q in &poly {
            assert!((q.distance(p(1., 0.)) - 1.0).abs() < 1e-12);
            assert!(q.y <= 1e-12, "sweep 1 runs through y < 0: {q}");
        }
        // Negative radii count as positive; the ratio is kept when scaling.
        let ArcShape::Ellipse(e) =
            endpoint_to_center(p(0., 0.), p(4., 0.), p(-0.2, 0.1), 0.0, true, false)
        else {
            panic!()
        };
        assert!((e.radii - p(2., 1.)).length() < 1e-12);
        assert!(e.center.distance(p(2., 0.)) < 1e-12);
    }

    #[test]
    fn large_arc_and_sweep_pick_one_of_four_arcs() {
        // Unit circles through (0, 0) and (1, 1): centres (1, 0) and (0, 1).
        let (a, b, r) = (p(0., 0.), p(1., 1.), p(1., 1.));
        let centre = |large, sweep| match endpoint_to_center(a, b, r, 0.0, large, sweep) {
            ArcShape::Ellipse(e) => (e.center, e.sweep),
            other => panic!("{other:?}"),
        };
        let close = |(c, s): (DVec2, f64), want: DVec2, span: f64| {
            assert!(
                c.distance(want) < 1e-12 && (s - span).abs() < 1e-12,
                "{c} {s}"
            );
        };
        close(centre(false, true), p(0., 1.), -(-FRAC_PI_2));
        close(centre(false, false), p(1., 0.), -FRAC_PI_2);
        close(centre(true, true), p(1., 0.), 3.0 * FRAC_PI_2);
        close(centre(true, false), p(0., 1.), -3.0 * FRAC_PI_2);
    }

    #[test]
    fn the_point_budget_is_enforced() {
        let sub = parse_subpath("M 0 0 A 1 1 0 0 1 2 0").unwrap();
        let f = Flattening {
            tolerance: 1e-12,
            min_length: 0.0,
            max_points: 1000,
        };
        assert_eq!(
            flatten_subpath(&sub, &f),
            Err(FlattenError::TooManyPoints { limit: 1000 })
        );
        let sub = parse_subpath("M 0 0 C 0 1 1 1 1 0").unwrap();
        assert_eq!(
            flatten_subpath(&sub, &f),
            Err(FlattenError::TooManyPoints { limit: 1000 })
        );
    }

    #[test]
    fn a_cusp_stays_a_corner_without_tiny_segments() {
        // This cubic has a cusp at t = ½.
        let d = "M 0 0 C 1 1 0 1 1 0";
        let poly = flatten(d, 1e-3, 1e-5);
        for w in poly.windows(2) {
            assert!(w[0].distance(w[1]) >= 1e-5);
        }
        let c = [p(0., 0.), p(1., 1.), p(0., 1.), p(1., 0.)];
        assert!(hausdorff(cubic_curve(c), &poly) <= 1e-3 * (1.0 + 1e-9));
    }

    #[test]
    fn vertices_know_their_command() {
        let sub = parse_subpath("M 0 0 L 1 0 Q 2 0 2 1").unwrap();
        let v = flatten_subpath(
            &sub,
            &Flattening {
                tolerance: 1e-3,
                min_length: 0.0,
                max_points: 100,
            },
        )
        .unwrap();
        assert_eq!((v[0].offset, v[0].generated), (0, false));
        assert_eq!((v[1].offset, v[1].generated), (6, false));
        assert!(
            v[2..v.len() - 1]
                .iter()
                .all(|x| x.offset == 12 && x.generated)
        );
        assert_eq!(v.last().unwrap().offset, 12);
        assert!(!v.last().unwrap().generated);
    }
}
