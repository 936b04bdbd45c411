//! Specialised pipelines: the tracer compiled without the code a surface, or a frame, does not
//! use.
//!
//! The surface shaders declare pipeline-overridable constants (`override ROUND_ENDS`,
//! `override PERTURBED`, `override AOVS`, `override ANY_LIGHTS` in `shaders/surface/common.wgsl`)
//! that guard the round caps' code (paper §4.4), the perturbations' (§4.5), the AOV writes and
//! the loop over lights of either kind. A surface none of whose segments has a round end, or is
//! perturbed, gets pipelines made with that constant false; a frame that reads back colour only
//! gets pipelines without the AOV writes, and a frame lit by one directional light alone
//! pipelines that shade with that light only; the shader compiler drops the code they guard. What it buys: on a CPU rasteriser (lavapipe) every
//! invocation runs an inlined branch's instructions with its lanes masked off whether any lane
//! takes it or not, so code that no segment needs costs a frame as much as code that every
//! segment needs (docs/performance.md, "Specialised pipelines"). The images are the same bit for
//! bit: the code dropped is code whose condition is false for every segment of the surface, or
//! whose output the frame does not read back.

use crate::frame::Aovs;
use groovers_core::BakedSurface;
use groovers_core::geometry::segments::EndKind;
use groovers_core::scene::{Cap, Light};
use std::sync::OnceLock;

/// Which of the tracer's optional parts the pipelines of a surface, and of a frame, keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Specialization {
    /// Some segment has a round cap (`cap: "round"`): the cap code (ends.wgsl).
    pub round_ends: bool,
    /// Some segment is perturbed (its profile scaled along it): the perturbation code.
    pub perturbed: bool,
    /// The frame reads back some AOV besides colour: the AOV writes.
    pub aovs: bool,
    /// The frame has lights other than exactly one directional light: the loop over the
    /// frame's lights, of either kind.
    pub any_lights: bool,
}

impl Specialization {
    /// Every part kept: the pipeline that is right for every surface.
    pub const GENERAL: Self = Self {
        round_ends: true,
        perturbed: true,
        aovs: true,
        any_lights: true,
    };

    /// How many specialisations there are (the length of [`Specialized`]'s table).
    pub const COUNT: usize = 16;

    /// The parts `baked` needs; [`Self::GENERAL`] where `GROOVERS_SPECIALIZE=off` is set in the
    /// environment (for the tests and benches, which compare the two).
    pub fn of(baked: &BakedSurface) -> Self {
        if std::env::var("GROOVERS_SPECIALIZE").as_deref() == Ok("off") {
            return Self::GENERAL;
        }
        Self::needed_by(baked)
    }

    /// The parts some segment of `baked` needs, the AOV writes and the general lights kept.
    pub fn needed_by(baked: &BakedSurface) -> Self {
        let round = |kind: &EndKind| matches!(kind, EndKind::Free(Cap::Round));
        Self {
            round_ends: baked
                .segments
                .iter()
                .any(|s| round(&s.start.kind) || round(&s.end.kind)),
            perturbed: baked.segments.iter().any(|s| s.scale.is_some()),
            aovs: true,
            any_lights: true,
        }
    }

    /// These parts for a frame that reads back `aovs` and is lit by `lights`: without the AOV
    /// writes where it asks for colour only, and with one directional light's shading only
    /// where that is its one light (both kept where `GROOVERS_SPECIALIZE=off` is set, as
    /// [`Self::of`]).
    pub fn for_frame(self, aovs: Aovs, lights: &[Light]) -> Self {
        let wanted = aovs.position || aovs.normal || aovs.depth || aovs.material;
        let one_sun = matches!(lights, [Light::Directional { .. }]);
        let off = std::env::var("GROOVERS_SPECIALIZE").as_deref() == Ok("off");
        Self {
            aovs: self.aovs && (wanted || off),
            any_lights: self.any_lights && (!one_sun || off),
            ..self
        }
    }

    /// The values of the shaders' overridable constants, for a pipeline's compilation options.
    pub fn constants(self) -> [(&'static str, f64); 4] {
        let flag = |on: bool| if on { 1.0 } else { 0.0 };
        [
            ("ROUND_ENDS", flag(self.round_ends)),
            ("PERTURBED", flag(self.perturbed)),
            ("AOVS", flag(self.aovs)),
            ("ANY_LIGHTS", flag(self.any_lights)),
        ]
    }

    /// Its place in [`Specialized`]'s table.
    fn index(self) -> usize {
        usize::from(self.round_ends)
            | usize::from(self.perturbed) << 1
            | usize::from(self.aovs) << 2
            | usize::from(self.any_lights) << 3
    }
}

/// One `T` (a pipeline, or a set of them) per [`Specialization`], each made on first use: a
/// renderer compiles only the variants its surfaces need.
pub struct Specialized<T>([OnceLock<T>; Specialization::COUNT]);

impl<T> Default for Specialized<T> {
    fn default() -> Self {
        Self(std::array::from_fn(|_| OnceLock::new()))
    }
}

impl<T> Specialized<T> {
    /// The variant of `s`, made by `make` if it is not there yet.
    pub fn get<E>(
        &self,
        s: Specialization,
        make: impl FnOnce(Specialization) -> Result<T, E>,
    ) -> Result<&T, E> {
        made_once(&self.0[s.index()], || make(s))
    }
}

/// What `slot` holds, made by `make` if it holds nothing yet (`OnceLock::get_or_try_init`,
/// which is not stable Rust).
pub(crate) fn made_once<T, E>(
    slot: &OnceLock<T>,
    make: impl FnOnce() -> Result<T, E>,
) -> Result<&T, E> {
    if let Some(made) = slot.get() {
        return Ok(made);
    }
    let made = make()?;
    // A thread that made it at the same time may have won: either is the same.
    Ok(slot.get_or_init(|| made))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_specialization_has_its_own_slot() {
        let mut seen = [false; Specialization::COUNT];
        for round_ends in [false, true] {
            for perturbed in [false, true] {
                for aovs in [false, true] {
                    for any_lights in [false, true] {
                        let i = Specialization {
                            round_ends,
                            perturbed,
                            aovs,
                            any_lights,
                        }
                        .index();
                        assert!(!seen[i], "slot {i} taken twice");
                        seen[i] = true;
                    }
                }
            }
        }
    }

    #[test]
    fn a_frame_lit_by_one_directional_light_alone_drops_the_general_lights() {
        use glam::DVec3;
        let sun = Light::Directional {
            to_light: DVec3::Z,
            color: DVec3::ONE,
            intensity: 1.0,
        };
        let lamp = Light::Point {
            position: DVec3::Z,
            color: DVec3::ONE,
            intensity: 1.0,
        };
        let colour = Aovs {
            color: true,
            ..Default::default()
        };
        // (GROOVERS_SPECIALIZE=off is not set by the tests, which run in parallel.)
        let lit = |lights: &[Light]| Specialization::GENERAL.for_frame(colour, lights).any_lights;
        assert!(!lit(std::slice::from_ref(&sun)));
        for lights in [
            vec![],
            vec![lamp.clone()],
            vec![sun.clone(), sun.clone()],
            vec![sun, lamp],
        ] {
            assert!(lit(&lights), "{lights:?}");
        }
    }

    #[test]
    fn a_variant_is_made_once() {
        let table = Specialized::<u32>::default();
        let mut calls = 0;
        for _ in 0..3 {
            let v = table.get(Specialization::GENERAL, |_| {
                calls += 1;
                Ok::<_, ()>(7)
            });
            assert_eq!(v, Ok(&7));
        }
        assert_eq!(calls, 1);
    }
}
