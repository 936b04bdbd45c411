//! A path's `curve`: a start point and a list of segments (docs/scene-format.md, "curve"),
//! the structured form of a curved path. `Path.cubic` and `Path.arc` write it, so that a curve
//! made in Python reaches the flattener as the numbers it was made of, with no SVG text to
//! write and parse again, and an arc keeps its centre instead of going through SVG's endpoint
//! parametrisation.

use super::{Node, SceneResult};
use crate::geometry::svg::{Command, Located, Subpath};
use glam::DVec2;

/// The segment kinds, in the order the error messages list them.
const KINDS: [&str; 4] = ["line", "cubic", "quadratic", "arc"];

/// Parses `curve` into a subpath whose commands' offsets are their indices in `segments`,
/// and returns the segments' nodes (for errors that name one).
pub(super) fn parse_curve<'a>(node: &Node<'a>) -> SceneResult<(Subpath, Vec<Node<'a>>)> {
    let obj = node.object(&["start", "segments"])?;
    let start = obj.required("start")?.vec2()?;
    let segments_node = obj.required("segments")?;
    let segments = segments_node.array()?;
    if segments.is_empty() {
        return Err(segments_node.error("needs at least one segment"));
    }
    let mut current = start;
    let mut commands = Vec::with_capacity(segments.len());
    for (k, segment) in segments.iter().enumerate() {
        let command = parse_segment(segment, current)?;
        current = command.end().expect("a segment has an end point");
        commands.push(Located { command, offset: k });
    }
    let subpath = Subpath {
        start,
        start_offset: 0,
        commands,
        closed: false,
    };
    Ok((subpath, segments))
}

/// One segment, `{"line": P}`, `{"cubic": [C1, C2, P]}`, `{"quadratic": [C, P]}` or
/// `{"arc": {"center": C, "sweep_deg": S}}`, drawn from `current`.
fn parse_segment(node: &Node, current: DVec2) -> SceneResult<Command> {
    let obj = node.object(&KINDS)?;
    if obj.map.len() != 1 {
        let given = obj.map.keys().map(|k| format!("{k:?}")).collect::<Vec<_>>();
        return Err(node.error(format!(
            "expected exactly one of \"line\", \"cubic\", \"quadratic\" or \"arc\", got {}",
            if given.is_empty() {
                "none".to_string()
            } else {
                given.join(", ")
            }
        )));
    }
    let (kind, n) = obj.entries().next().expect("one key");
    Ok(match kind {
        "line" => Command::LineTo(n.vec2()?),
        "cubic" => {
            let [c1, c2, to] = points::<3>(&n, "[c1, c2, end]")?;
            Command::CubicTo { c1, c2, to }
        }
        "quadratic" => {
            let [c, to] = points::<2>(&n, "[c, end]")?;
            Command::QuadTo { c, to }
        }
        _ => parse_arc(&n, current)?,
    })
}

/// `N` points given as an array of `N` [u, v] pairs.
fn points<const N: usize>(node: &Node, what: &str) -> SceneResult<[DVec2; N]> {
    let items = node.array()?;
    if items.len() != N {
        return Err(node.error(format!(
            "expected {what}, got an array of {} items",
            items.len()
        )));
    }
    let mut out = [DVec2::ZERO; N];
    for (slot, item) in out.iter_mut().zip(&items) {
        *slot = item.vec2()?;
    }
    Ok(out)
}

/// A circular arc about `center` from the current point, turning by `sweep_deg`.
fn parse_arc(node: &Node, current: DVec2) -> SceneResult<Command> {
    let obj = node.object(&["center", "sweep_deg"])?;
    let center_node = obj.required("center")?;
    let center = center_node.vec2()?;
    let sweep_node = obj.required("sweep_deg")?;
    let sweep_deg = sweep_node.number()?;
    if sweep_deg.abs() > 360.0 {
        return Err(sweep_node.error(format!(
            "an arc turns by at most 360 degrees either way, got {sweep_deg}"
        )));
    }
    let radius = current - center;
    if radius == DVec2::ZERO {
        return Err(center_node.error(
            "is the arc's start point (the end of the segment before, or \"start\"), \
             so the arc has no radius",
        ));
    }
    // A full turn ends exactly where it began, whatever the rounding of the rotation.
    let to = if sweep_deg.abs() == 360.0 {
        current
    } else {
        center + DVec2::from_angle(sweep_deg.to_radians()).rotate(radius)
    };
    if !to.is_finite() {
        return Err(node.error("the arc's end point is out of range"));
    }
    Ok(Command::ArcAbout {
        center,
        sweep_deg,
        to,
    })
}
