//! Profile perturbations (paper §4.5; docs/scene-format.md "perturb"): a path's profile scaled
//! along the path, its width and its depth each by a factor F(s) of the path's arc-length
//! parameter s ∈ [0, 1].
//!
//! Here: the factors' values, and what the bake needs to know of them over [0, 1] — their
//! extremes (validation wants F ≥ 0 everywhere; the strip and slab use the largest values) and a
//! bound on |F''| (how finely a piecewise-linear F must be cut to stay within a tolerance).

use std::f64::consts::TAU;

/// Most coefficients of a `poly` factor.
pub const MAX_POLY_COEFFICIENTS: usize = 16;

/// One factor F(s) of a path's profile, s ∈ [0, 1] the path's arc-length parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Factor {
    /// 1 everywhere (the key absent).
    One,
    /// `from + (to − from)·s`.
    Linear {
        /// F(0).
        from: f64,
        /// F(1).
        to: f64,
    },
    /// `mean + amplitude·sin(2π·periods·s + phase)`.
    Sine {
        /// The mean value.
        mean: f64,
        /// The amplitude.
        amplitude: f64,
        /// Periods over the whole path.
        periods: f64,
        /// Phase at s = 0, in radians.
        phase: f64,
    },
    /// `Σ cᵢ·sⁱ`.
    Poly(Vec<f64>),
}

impl Factor {
    /// F(s).
    pub fn at(&self, s: f64) -> f64 {
        match self {
            Factor::One => 1.0,
            Factor::Linear { from, to } => from + (to - from) * s,
            Factor::Sine {
                mean,
                amplitude,
                periods,
                phase,
            } => mean + amplitude * (TAU * periods * s + phase).sin(),
            Factor::Poly(c) => c.iter().rev().fold(0.0, |acc, &ci| acc * s + ci),
        }
    }

    /// F'(s), the derivative.
    pub fn slope(&self, s: f64) -> f64 {
        match self {
            Factor::One => 0.0,
            Factor::Linear { from, to } => to - from,
            Factor::Sine {
                amplitude,
                periods,
                phase,
                ..
            } => amplitude * TAU * periods * (TAU * periods * s + phase).cos(),
            Factor::Poly(c) => c
                .iter()
                .enumerate()
                .skip(1)
                .rev()
                .fold(0.0, |acc, (i, &ci)| acc * s + i as f64 * ci),
        }
    }

    /// Whether F is 1 everywhere (no scaling).
    pub fn is_one(&self) -> bool {
        matches!(self, Factor::One)
    }

    /// (min, max) of F over [0, 1].
    pub fn range(&self) -> (f64, f64) {
        match self {
            Factor::One => (1.0, 1.0),
            Factor::Linear { from, to } => (from.min(*to), from.max(*to)),
            Factor::Sine {
                mean,
                amplitude,
                periods,
                phase,
            } => {
                let ends = [self.at(0.0), self.at(1.0)];
                let (mut lo, mut hi) = (ends[0].min(ends[1]), ends[0].max(ends[1]));
                if periods.abs() >= 1.0 {
                    // A whole period lies in [0, 1]: both extremes are reached.
                    return (mean - amplitude.abs(), mean + amplitude.abs());
                }
                // Fewer than one period: at most two stationary points, where the argument
                // 2π·k·s + φ is π/2 + jπ.
                if *periods != 0.0 {
                    let (a0, a1) = (*phase, TAU * periods + phase);
                    let (first, last) = (a0.min(a1), a0.max(a1));
                    let half = std::f64::consts::PI;
                    let mut j = ((first - half / 2.0) / half).ceil();
                    while half / 2.0 + j * half <= last {
                        let s = (half / 2.0 + j * half - phase) / (TAU * periods);
                        let v = self.at(s.clamp(0.0, 1.0));
                        lo = lo.min(v);
                        hi = hi.max(v);
                        j += 1.0;
                    }
                }
                (lo, hi)
            }
            Factor::Poly(c) => poly_range(c),
        }
    }

    /// A bound on |F''(s)| over [0, 1].
    pub fn curvature_bound(&self) -> f64 {
        match self {
            Factor::One | Factor::Linear { .. } => 0.0,
            Factor::Sine {
                amplitude, periods, ..
            } => amplitude.abs() * (TAU * periods).powi(2),
            // |s| ≤ 1, so |Σ i(i−1)·cᵢ·s^(i−2)| ≤ Σ i(i−1)·|cᵢ|.
            Factor::Poly(c) => c
                .iter()
                .enumerate()
                .map(|(i, ci)| (i * i.saturating_sub(1)) as f64 * ci.abs())
                .sum(),
        }
    }
}

/// (min, max) of a polynomial over [0, 1]: at the ends and at the roots of its derivative, each
/// bracketed on a fine grid and bisected.
fn poly_range(c: &[f64]) -> (f64, f64) {
    let value = |s: f64| c.iter().rev().fold(0.0, |acc, &ci| acc * s + ci);
    let derivative = |s: f64| {
        c.iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (i, &ci)| acc * s + i as f64 * ci)
    };
    let mut lo = value(0.0).min(value(1.0));
    let mut hi = value(0.0).max(value(1.0));
    // The derivative has at most degree − 1 roots; a grid much finer than that brackets each
    // one that changes sign (a double root is an inflection, not an extreme).
    let steps = 64 * c.len().max(1);
    let mut s0 = 0.0;
    let mut d0 = derivative(0.0);
    for k in 1..=steps {
        let s1 = k as f64 / steps as f64;
        let d1 = derivative(s1);
        let v = value(s1);
        lo = lo.min(v);
        hi = hi.max(v);
        if d0 == 0.0 || d0.signum() != d1.signum() {
            let (mut a, mut b) = (s0, s1);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if derivative(a).signum() == derivative(m).signum() {
                    a = m;
                } else {
                    b = m;
                }
            }
            let v = value(0.5 * (a + b));
            lo = lo.min(v);
            hi = hi.max(v);
        }
        s0 = s1;
        d0 = d1;
    }
    (lo, hi)
}

/// A path's perturbation: its profile's width and depth factors.
#[derive(Debug, Clone, PartialEq)]
pub struct Perturb {
    /// Scales the profile's x.
    pub width: Factor,
    /// Scales the profile's y.
    pub depth: Factor,
}

impl Perturb {
    /// No perturbation.
    pub const NONE: Perturb = Perturb {
        width: Factor::One,
        depth: Factor::One,
    };

    /// Whether the profile is the same all along the path.
    pub fn is_none(&self) -> bool {
        self.width.is_one() && self.depth.is_one()
    }

    /// (width, depth) at s.
    pub fn at(&self, s: f64) -> (f64, f64) {
        (self.width.at(s), self.depth.at(s))
    }

    /// (width', depth') at s: the derivatives by s.
    pub fn slopes(&self, s: f64) -> (f64, f64) {
        (self.width.slope(s), self.depth.slope(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense_range(f: &Factor) -> (f64, f64) {
        (0..=100_000)
            .map(|k| f.at(k as f64 / 100_000.0))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    }

    #[test]
    fn ranges_match_dense_sampling() {
        let cases = [
            Factor::Linear { from: 1.0, to: 0.0 },
            Factor::Sine {
                mean: 1.0,
                amplitude: 0.3,
                periods: 0.3,
                phase: 0.4,
            },
            Factor::Sine {
                mean: 1.0,
                amplitude: -0.5,
                periods: -0.7,
                phase: 2.0,
            },
            Factor::Sine {
                mean: 0.7,
                amplitude: 0.2,
                periods: 3.5,
                phase: 0.0,
            },
            Factor::Poly(vec![0.2, 3.0, -4.0]),
            Factor::Poly(vec![1.0, -3.0, 0.0, 4.0]),
            Factor::Poly(vec![0.5]),
        ];
        for f in cases {
            let (lo, hi) = f.range();
            let (dlo, dhi) = dense_range(&f);
            assert!(
                (lo - dlo).abs() < 1e-8 && (hi - dhi).abs() < 1e-8,
                "{f:?}: {lo} {hi} vs {dlo} {dhi}"
            );
        }
    }

    #[test]
    fn slopes_are_the_derivatives() {
        let cases = [
            Factor::Linear { from: 1.0, to: 0.2 },
            Factor::Sine {
                mean: 1.0,
                amplitude: 0.3,
                periods: 2.0,
                phase: 0.4,
            },
            Factor::Poly(vec![0.2, 3.0, -4.0, 1.5]),
        ];
        for f in cases {
            for k in 1..100 {
                let s = k as f64 / 100.0;
                let h = 1e-6;
                let numeric = (f.at(s + h) - f.at(s - h)) / (2.0 * h);
                assert!((f.slope(s) - numeric).abs() < 1e-6, "{f:?} at {s}");
            }
        }
    }

    #[test]
    fn the_curvature_bound_holds() {
        let cases = [
            Factor::Sine {
                mean: 1.0,
                amplitude: 0.3,
                periods: 2.0,
                phase: 0.4,
            },
            Factor::Poly(vec![0.2, 3.0, -4.0, 1.5]),
        ];
        for f in cases {
            let bound = f.curvature_bound();
            let h = 1e-4;
            for k in 1..10_000 {
                let s = k as f64 / 10_000.0;
                let second = (f.at(s + h) - 2.0 * f.at(s) + f.at(s - h)) / (h * h);
                assert!(second.abs() <= bound * (1.0 + 1e-3) + 1e-6, "{f:?} at {s}");
            }
        }
    }
}
