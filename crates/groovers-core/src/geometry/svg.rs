//! SVG path data (the `d` attribute of SVG's `<path>`, as Inkscape writes it) → absolute
//! commands.
//!
//! The grammar is SVG 1.1's (§8.3.9, kept in SVG 2): commands `M L H V C S Q T A Z` in upper
//! case (absolute) and lower case (relative), a command letter followed by one or more argument
//! sets (`L 1 2 3 4` draws two lines; the sets after an `M` are line-tos), numbers in every SVG
//! syntax (`1e-3`, `.5.5` = `.5 .5`, `-1-2` = `-1 -2`, `+4.`) and arc flags written as single
//! digits, with or without separators (`a1 1 0 0110 10`). Separators are whitespace, and a
//! comma between two numbers.
//!
//! [`parse`] resolves every command into absolute coordinates: `H`/`V` become line-tos, `S`
//! and `T` get their reflected control point and become cubic and quadratic Béziers. Errors
//! say what is wrong and where, counting characters (not bytes) from 1:
//! `unknown command 'X' at character 14`.

use glam::DVec2;
use std::fmt;

/// One drawing command, in absolute coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Start a (sub)path at this point.
    MoveTo(DVec2),
    /// A straight line to this point (`L`, `H`, `V`, and the implicit line-tos after `M`).
    LineTo(DVec2),
    /// A cubic Bézier from the current point (`C`, and `S` with its reflected first control).
    CubicTo {
        /// First control point.
        c1: DVec2,
        /// Second control point.
        c2: DVec2,
        /// End point.
        to: DVec2,
    },
    /// A quadratic Bézier from the current point (`Q`, and `T` with its reflected control).
    QuadTo {
        /// Control point.
        c: DVec2,
        /// End point.
        to: DVec2,
    },
    /// An elliptical arc from the current point (`A`), as written: SVG's endpoint
    /// parametrisation (radii not yet corrected).
    ArcTo {
        /// Radii (rx, ry) as written (signs are ignored, zero means a straight line).
        radii: DVec2,
        /// Rotation of the ellipse's x axis, degrees.
        x_axis_rotation_deg: f64,
        /// Whether the arc spans more than 180°.
        large_arc: bool,
        /// Whether the arc runs in the positive-angle direction (from +x towards +y).
        sweep: bool,
        /// End point.
        to: DVec2,
    },
    /// A circular arc about `center` from the current point, turning by `sweep_deg` degrees
    /// (positive: from +x towards +y). Not an SVG command: scene files' `curve` form
    /// (docs/scene-format.md) writes arcs this way, so that they reach the flattener exactly as
    /// given instead of through SVG's endpoint parametrisation.
    ArcAbout {
        /// The centre.
        center: DVec2,
        /// Signed turn, degrees, in [−360, 360], as written (so that it is written back the
        /// same).
        sweep_deg: f64,
        /// End point: the current point turned by `sweep_deg` about `center` (for ±360°,
        /// the current point itself, exactly).
        to: DVec2,
    },
    /// Close the subpath: a line back to its start.
    Close,
}

impl Command {
    /// The point the command ends at (`None` for [`Command::Close`]).
    pub fn end(&self) -> Option<DVec2> {
        match *self {
            Command::MoveTo(p) | Command::LineTo(p) => Some(p),
            Command::CubicTo { to, .. }
            | Command::QuadTo { to, .. }
            | Command::ArcTo { to, .. }
            | Command::ArcAbout { to, .. } => Some(to),
            Command::Close => None,
        }
    }
}

/// A command and where it was written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    /// The command, absolute.
    pub command: Command,
    /// Index (in characters, from 0) of its command letter, or for an implicit repeat of the
    /// first number of its argument set.
    pub offset: usize,
}

/// Path data that cannot be used, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SvgError {
    /// Index (in characters, from 0) of the offending character; `None` for problems of the
    /// whole string (empty data).
    pub offset: Option<usize>,
    /// What is wrong.
    pub problem: String,
    /// What would be right, written after the position (may be empty).
    pub hint: &'static str,
}

impl SvgError {
    fn at(offset: usize, problem: impl Into<String>) -> Self {
        Self {
            offset: Some(offset),
            problem: problem.into(),
            hint: "",
        }
    }
}

impl fmt::Display for SvgError {
    /// `problem at character N` (N counted from 1), then the hint if any.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.offset {
            Some(o) => write!(f, "{} at character {}", self.problem, o + 1)?,
            None => write!(f, "{}", self.problem)?,
        }
        if !self.hint.is_empty() {
            write!(f, " ({})", self.hint)?;
        }
        Ok(())
    }
}

impl std::error::Error for SvgError {}

/// One subpath: a start point, what is drawn from it, and whether it is closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Subpath {
    /// Where the subpath starts (the last of any leading move-tos).
    pub start: DVec2,
    /// Character index of the move-to that set `start`.
    pub start_offset: usize,
    /// The drawing commands after the start, in order (no `MoveTo` and no `Close` among them).
    pub commands: Vec<Located>,
    /// Whether the data ends with `Z`/`z`.
    pub closed: bool,
}

/// Parses path data that must hold exactly one subpath (what a groovers path is).
///
/// Move-tos before anything is drawn only move the start; a move-to after drawing has begun
/// is "several subpaths", and so is any drawing after a `Z` (which would start a new subpath
/// at the old start). `Z` may only end the data (repeating it changes nothing).
pub fn parse_subpath(d: &str) -> Result<Subpath, SvgError> {
    let commands = parse(d)?;
    let Some(&Located {
        command: Command::MoveTo(mut start),
        mut offset,
    }) = commands.first()
    else {
        unreachable!("parse() checks that data starts with a move-to");
    };
    let mut start_offset = offset;
    let mut drawn: Vec<Located> = Vec::new();
    let mut closed = false;
    for located in &commands[1..] {
        offset = located.offset;
        match located.command {
            Command::MoveTo(p) => {
                if !drawn.is_empty() || closed {
                    return Err(SvgError::at(
                        offset,
                        "several subpaths; give each its own path (a second move-to)",
                    ));
                }
                start = p;
                start_offset = offset;
            }
            Command::Close => closed = true,
            _ if closed => {
                return Err(SvgError::at(
                    offset,
                    "several subpaths; give each its own path (drawing after Z/z starts \
                     a new one)",
                ));
            }
            _ => drawn.push(*located),
        }
    }
    Ok(Subpath {
        start,
        start_offset,
        commands: drawn,
        closed,
    })
}

/// Parses path data into absolute commands (any number of subpaths).
///
/// The data must start with a move-to. Every coordinate of the result is finite.
pub fn parse(d: &str) -> Result<Vec<Located>, SvgError> {
    let mut lexer = Lexer {
        chars: d.chars().collect(),
        pos: 0,
    };
    lexer.skip_whitespace();
    if lexer.at_end() {
        return Err(SvgError {
            offset: None,
            problem: "empty path data".into(),
            hint: "give at least \"M x y\" and one more point",
        });
    }
    let mut out: Vec<Located> = Vec::new();
    let mut state = State::default();
    // The command whose argument sets may repeat implicitly, once one set has been read.
    let mut current: Option<char> = None;
    loop {
        lexer.skip_whitespace();
        let Some(c) = lexer.peek() else { break };
        let offset = lexer.pos;
        let letter = if is_command(c) {
            lexer.pos += 1;
            c
        } else if starts_number(c) {
            match current {
                Some('Z' | 'z') => {
                    return Err(SvgError::at(
                        offset,
                        "a number after Z/z (closepath takes none; numbers need a command)",
                    ));
                }
                Some('M') => 'L',
                Some('m') => 'l',
                Some(previous) => previous,
                None => {
                    return Err(SvgError::at(
                        offset,
                        "path data must start with a move-to (M or m), got a number",
                    ));
                }
            }
        } else {
            return Err(lexer.unexpected(offset, "a command"));
        };
        if out.is_empty() && !matches!(letter, 'M' | 'm') {
            return Err(SvgError::at(
                offset,
                format!("path data must start with a move-to (M or m), got '{letter}'"),
            ));
        }
        let command = read_arguments(&mut lexer, letter, offset, &mut state)?;
        out.push(Located { command, offset });
        current = Some(letter);
        // Between argument sets: whitespace, and optionally one comma, which must be followed
        // by another set.
        lexer.skip_whitespace();
        if lexer.peek() == Some(',') {
            let comma = lexer.pos;
            lexer.pos += 1;
            lexer.skip_whitespace();
            if !lexer.peek().is_some_and(starts_number) || matches!(letter, 'Z' | 'z') {
                return Err(SvgError::at(
                    comma,
                    "a comma must stand between two numbers",
                ));
            }
        }
    }
    Ok(out)
}

/// What relative and shorthand commands depend on.
#[derive(Default)]
struct State {
    current: DVec2,
    subpath_start: DVec2,
    /// Second control point of the previous command when it was C/c/S/s.
    last_cubic_control: Option<DVec2>,
    /// Control point of the previous command when it was Q/q/T/t.
    last_quad_control: Option<DVec2>,
}

fn is_command(c: char) -> bool {
    "MmLlHhVvCcSsQqTtAaZz".contains(c)
}

fn starts_number(c: char) -> bool {
    c.is_ascii_digit() || matches!(c, '+' | '-' | '.')
}

fn is_whitespace(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\r' | '\x0C')
}

/// The names of a command's arguments, for "needs 6 numbers (x1 y1 x2 y2 x y)".
fn argument_names(upper: char) -> &'static str {
    match upper {
        'M' | 'L' | 'T' => "x y",
        'H' => "x",
        'V' => "y",
        'C' => "x1 y1 x2 y2 x y",
        'S' => "x2 y2 x y",
        'Q' => "x1 y1 x y",
        'A' => "rx ry x-axis-rotation large-arc-flag sweep-flag x y",
        _ => "",
    }
}

/// Reads one argument set of `letter` and resolves it into an absolute command.
fn read_arguments(
    lexer: &mut Lexer,
    letter: char,
    offset: usize,
    state: &mut State,
) -> Result<Command, SvgError> {
    let upper = letter.to_ascii_uppercase();
    let relative = letter.is_ascii_lowercase();
    let names = argument_names(upper);
    let count = names.split(' ').filter(|s| !s.is_empty()).count();
    let mut args = [0.0f64; 7];
    for (k, arg) in args.iter_mut().enumerate().take(count) {
        if k > 0 {
            lexer.skip_separator();
        } else {
            lexer.skip_whitespace();
        }
        let flag = upper == 'A' && (k == 3 || k == 4);
        let found = if flag {
            lexer.flag(
                letter,
                if k == 3 {
                    "large-arc-flag"
                } else {
                    "sweep-flag"
                },
            )?
        } else {
            lexer.number()?
        };
        match found {
            Some(x) => *arg = x,
            None => {
                return Err(match lexer.peek() {
                    Some(c) if !is_command(c) => lexer
                        .unexpected(lexer.pos, if flag { "a flag (0 or 1)" } else { "a number" }),
                    _ => SvgError::at(
                        lexer.pos,
                        format!("missing numbers: '{letter}' needs {count} ({names}), got {k}"),
                    ),
                });
            }
        }
    }
    let base = if relative { state.current } else { DVec2::ZERO };
    let point = |x: f64, y: f64| base + DVec2::new(x, y);
    let command = match upper {
        'M' => {
            let p = point(args[0], args[1]);
            state.subpath_start = p;
            Command::MoveTo(p)
        }
        'L' => Command::LineTo(point(args[0], args[1])),
        'H' => Command::LineTo(DVec2::new(
            if relative {
                state.current.x + args[0]
            } else {
                args[0]
            },
            state.current.y,
        )),
        'V' => Command::LineTo(DVec2::new(
            state.current.x,
            if relative {
                state.current.y + args[0]
            } else {
                args[0]
            },
        )),
        'C' => Command::CubicTo {
            c1: point(args[0], args[1]),
            c2: point(args[2], args[3]),
            to: point(args[4], args[5]),
        },
        'S' => Command::CubicTo {
            c1: state
                .last_cubic_control
                .map_or(state.current, |c| 2.0 * state.current - c),
            c2: point(args[0], args[1]),
            to: point(args[2], args[3]),
        },
        'Q' => Command::QuadTo {
            c: point(args[0], args[1]),
            to: point(args[2], args[3]),
        },
        'T' => Command::QuadTo {
            c: state
                .last_quad_control
                .map_or(state.current, |c| 2.0 * state.current - c),
            to: point(args[0], args[1]),
        },
        'A' => Command::ArcTo {
            radii: DVec2::new(args[0], args[1]),
            x_axis_rotation_deg: args[2],
            large_arc: args[3] != 0.0,
            sweep: args[4] != 0.0,
            to: point(args[5], args[6]),
        },
        'Z' => Command::Close,
        _ => unreachable!("is_command() admits only these letters"),
    };
    // Relative coordinates may add up past f64's range.
    let finite = match command {
        Command::MoveTo(p) | Command::LineTo(p) => p.is_finite(),
        Command::CubicTo { c1, c2, to } => c1.is_finite() && c2.is_finite() && to.is_finite(),
        Command::QuadTo { c, to } => c.is_finite() && to.is_finite(),
        Command::ArcTo { to, .. } | Command::ArcAbout { to, .. } => to.is_finite(),
        Command::Close => true,
    };
    if !finite {
        return Err(SvgError::at(
            offset,
            "coordinates out of range (relative moves add up past ±1.8e308)",
        ));
    }
    state.last_cubic_control = match command {
        Command::CubicTo { c2, .. } => Some(c2),
        _ => None,
    };
    state.last_quad_control = match command {
        Command::QuadTo { c, .. } => Some(c),
        _ => None,
    };
    state.current = match command {
        Command::Close => state.subpath_start,
        other => other.end().expect("every other command has an end point"),
    };
    Ok(command)
}

struct Lexer {
    chars: Vec<char>,
    pos: usize,
}

impl Lexer {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn at_end(&self) -> bool {
        self.pos >= self.chars.len()
    }

    fn skip_whitespace(&mut self) {
        while self.peek().is_some_and(is_whitespace) {
            self.pos += 1;
        }
    }

    /// SVG's comma-wsp between two arguments: whitespace, at most one comma, whitespace.
    fn skip_separator(&mut self) {
        self.skip_whitespace();
        if self.peek() == Some(',') {
            self.pos += 1;
            self.skip_whitespace();
        }
    }

    /// The run of letters at `offset` when it spells NaN or infinity (after an optional sign).
    fn non_finite_word(&self, offset: usize) -> Option<String> {
        let mut i = offset;
        if matches!(self.chars.get(i), Some('+' | '-')) {
            i += 1;
        }
        let mut end = i;
        while self.chars.get(end).is_some_and(|c| c.is_ascii_alphabetic()) {
            end += 1;
        }
        let word: String = self.chars[i..end].iter().collect::<String>().to_lowercase();
        (word.starts_with("nan") || word.starts_with("inf"))
            .then(|| self.chars[offset..end].iter().collect())
    }

    /// The error for a character that cannot start what is expected.
    fn unexpected(&self, offset: usize, expected: &str) -> SvgError {
        if let Some(word) = self.non_finite_word(offset) {
            return SvgError::at(offset, format!("not a finite number: '{word}'"));
        }
        match self.chars.get(offset) {
            Some(&c) if c.is_alphabetic() && expected == "a command" => SvgError {
                hint: "the commands are M L H V C S Q T A Z, in lower case for relative \
                       coordinates",
                ..SvgError::at(offset, format!("unknown command '{c}'"))
            },
            Some(&c) => SvgError::at(offset, format!("expected {expected}, got '{c}'")),
            None => SvgError::at(
                offset,
                format!("expected {expected}, got the end of the data"),
            ),
        }
    }

    /// Reads a number here; `Ok(None)` when none starts here (the caller says what is
    /// missing), an error when one starts but is malformed, or is NaN- or infinity-like.
    fn number(&mut self) -> Result<Option<f64>, SvgError> {
        let start = self.pos;
        if self.non_finite_word(start).is_some() {
            return Err(self.unexpected(start, "a number"));
        }
        let mut i = start;
        if matches!(self.chars.get(i), Some('+' | '-')) {
            i += 1;
        }
        let digits = |chars: &[char], mut i: usize| {
            while chars.get(i).is_some_and(char::is_ascii_digit) {
                i += 1;
            }
            i
        };
        let int_end = digits(&self.chars, i);
        let mut end = int_end;
        let mut frac_digits = 0;
        if self.chars.get(end) == Some(&'.') {
            let frac_end = digits(&self.chars, end + 1);
            frac_digits = frac_end - (end + 1);
            end = frac_end;
        }
        if int_end == i && frac_digits == 0 {
            if end > start {
                // A sign or a dot with no digits.
                return Err(SvgError::at(
                    start,
                    format!(
                        "malformed number '{}'",
                        self.chars[start..end].iter().collect::<String>()
                    ),
                ));
            }
            return Ok(None);
        }
        if matches!(self.chars.get(end), Some('e' | 'E')) {
            let mut j = end + 1;
            if matches!(self.chars.get(j), Some('+' | '-')) {
                j += 1;
            }
            let exp_end = digits(&self.chars, j);
            if exp_end == j {
                return Err(SvgError::at(
                    end,
                    format!(
                        "malformed number '{}': the exponent needs digits",
                        self.chars[start..exp_end].iter().collect::<String>()
                    ),
                ));
            }
            end = exp_end;
        }
        let text: String = self.chars[start..end].iter().collect();
        let value: f64 = text
            .parse()
            .map_err(|_| SvgError::at(start, format!("malformed number '{text}'")))?;
        if !value.is_finite() {
            return Err(SvgError::at(
                start,
                format!("number out of range: '{text}'"),
            ));
        }
        self.pos = end;
        Ok(Some(value))
    }

    /// Reads an arc flag: exactly one character, `0` or `1`.
    fn flag(&mut self, letter: char, name: &str) -> Result<Option<f64>, SvgError> {
        match self.peek() {
            Some('0') => {
                self.pos += 1;
                Ok(Some(0.0))
            }
            Some('1') => {
                self.pos += 1;
                Ok(Some(1.0))
            }
            Some(c) if starts_number(c) => {
                let start = self.pos;
                let mut end = start + 1;
                while self
                    .chars
                    .get(end)
                    .is_some_and(|c| c.is_ascii_digit() || *c == '.')
                {
                    end += 1;
                }
                let got: String = self.chars[start..end].iter().collect();
                Err(SvgError::at(
                    start,
                    format!("'{letter}' expects a flag (0 or 1) for its {name}, got '{got}'"),
                ))
            }
            Some(_) if self.non_finite_word(self.pos).is_some() => {
                Err(self.unexpected(self.pos, "a flag"))
            }
            _ => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn commands(d: &str) -> Vec<Command> {
        parse(d)
            .unwrap_or_else(|e| panic!("{d:?}: {e}"))
            .into_iter()
            .map(|l| l.command)
            .collect()
    }

    fn error(d: &str) -> String {
        match parse_subpath(d) {
            Ok(s) => panic!("{d:?} parsed: {s:?}"),
            Err(e) => e.to_string(),
        }
    }

    use Command::*;

    #[test]
    fn move_and_line_absolute_and_relative() {
        assert_eq!(
            commands("M 1 2 L 3 4 l 1 1 m 1 0 l 0 2 M 0 0"),
            vec![
                MoveTo(p(1., 2.)),
                LineTo(p(3., 4.)),
                LineTo(p(4., 5.)),
                MoveTo(p(5., 5.)),
                LineTo(p(5., 7.)),
                MoveTo(p(0., 0.)),
            ]
        );
        // A leading relative move-to is absolute (there is no current point yet).
        assert_eq!(
            commands("m 1 2 l 1 0"),
            vec![MoveTo(p(1., 2.)), LineTo(p(2., 2.))]
        );
    }

    #[test]
    fn horizontal_and_vertical() {
        assert_eq!(
            commands("M 1 2 H 5 h -1 V 7 v 1"),
            vec![
                MoveTo(p(1., 2.)),
                LineTo(p(5., 2.)),
                LineTo(p(4., 2.)),
                LineTo(p(4., 7.)),
                LineTo(p(4., 8.)),
            ]
        );
    }

    #[test]
    fn cubic_and_smooth_cubic() {
        let got = commands("M 0 0 C 1 0 2 1 2 2 S 3 4 4 4 c 1 0 1 1 1 1 s 0 1 1 1 S 9 9 9 9");
        assert_eq!(
            got,
            vec![
                MoveTo(p(0., 0.)),
                CubicTo {
                    c1: p(1., 0.),
                    c2: p(2., 1.),
                    to: p(2., 2.)
                },
                // Reflects (2, 1) about (2, 2).
                CubicTo {
                    c1: p(2., 3.),
                    c2: p(3., 4.),
                    to: p(4., 4.)
                },
                CubicTo {
                    c1: p(5., 4.),
                    c2: p(5., 5.),
                    to: p(5., 5.)
                },
                // Reflects (5, 5) about (5, 5); relative to (5, 5).
                CubicTo {
                    c1: p(5., 5.),
                    c2: p(5., 6.),
                    to: p(6., 6.)
                },
                CubicTo {
                    c1: p(7., 6.),
                    c2: p(9., 9.),
                    to: p(9., 9.)
                },
            ]
        );
        // S after something else than C/S: the first control point is the current point.
        assert_eq!(
            commands("M 0 0 L 1 1 S 2 3 4 4")[2],
            CubicTo {
                c1: p(1., 1.),
                c2: p(2., 3.),
                to: p(4., 4.)
            }
        );
    }

    #[test]
    fn quadratic_and_smooth_quadratic() {
        let got = commands("M 0 0 Q 1 1 2 0 T 4 0 q 1 1 2 0 t 2 0 t 2 0");
        assert_eq!(
            got,
            vec![
                MoveTo(p(0., 0.)),
                QuadTo {
                    c: p(1., 1.),
                    to: p(2., 0.)
                },
                QuadTo {
                    c: p(3., -1.),
                    to: p(4., 0.)
                },
                QuadTo {
                    c: p(5., 1.),
                    to: p(6., 0.)
                },
                QuadTo {
                    c: p(7., -1.),
                    to: p(8., 0.)
                },
                QuadTo {
                    c: p(9., 1.),
                    to: p(10., 0.)
                },
            ]
        );
        // T after a cubic: the control point is the current point (a straight line).
        assert_eq!(
            commands("M 0 0 C 1 1 2 1 3 0 T 5 0")[2],
            QuadTo {
                c: p(3., 0.),
                to: p(5., 0.)
            }
        );
    }

    #[test]
    fn arcs_absolute_and_relative() {
        assert_eq!(
            commands("M 1 1 A 2 3 30 1 0 5 5 a 1 1 0 0 1 1 -1"),
            vec![
                MoveTo(p(1., 1.)),
                ArcTo {
                    radii: p(2., 3.),
                    x_axis_rotation_deg: 30.,
                    large_arc: true,
                    sweep: false,
                    to: p(5., 5.)
                },
                ArcTo {
                    radii: p(1., 1.),
                    x_axis_rotation_deg: 0.,
                    large_arc: false,
                    sweep: true,
                    to: p(6., 4.)
                },
            ]
        );
    }

    #[test]
    fn arc_flags_without_separators() {
        assert_eq!(
            commands("M0 0a1 1 0 0110 10")[1],
            ArcTo {
                radii: p(1., 1.),
                x_axis_rotation_deg: 0.,
                large_arc: false,
                sweep: true,
                to: p(10., 10.)
            }
        );
        assert_eq!(
            commands("M0 0A1,1,0,1,0,2,2")[1],
            ArcTo {
                radii: p(1., 1.),
                x_axis_rotation_deg: 0.,
                large_arc: true,
                sweep: false,
                to: p(2., 2.)
            }
        );
        assert_eq!(commands("M0 0a1 1 0 11.5.5").len(), 2);
    }

    #[test]
    fn close_returns_to_the_start_and_implicit_repeats() {
        assert_eq!(
            commands("M 1 1 2 2 3 1 z"),
            vec![
                MoveTo(p(1., 1.)),
                LineTo(p(2., 2.)),
                LineTo(p(3., 1.)),
                Close
            ]
        );
        assert_eq!(
            commands("m 1 1 1 1 1 -1 Z"),
            vec![
                MoveTo(p(1., 1.)),
                LineTo(p(2., 2.)),
                LineTo(p(3., 1.)),
                Close
            ]
        );
        // After z the current point is the subpath's start.
        assert_eq!(commands("M 1 1 L 3 3 z l 1 0")[3], LineTo(p(2., 1.)));
        assert_eq!(
            commands("M0,0 C1,0,2,1,2,2,3,3,4,3,4,4"),
            vec![
                MoveTo(p(0., 0.)),
                CubicTo {
                    c1: p(1., 0.),
                    c2: p(2., 1.),
                    to: p(2., 2.)
                },
                CubicTo {
                    c1: p(3., 3.),
                    c2: p(4., 3.),
                    to: p(4., 4.)
                },
            ]
        );
        assert_eq!(
            commands("M0 0 h1 2 3 v1 2"),
            vec![
                MoveTo(p(0., 0.)),
                LineTo(p(1., 0.)),
                LineTo(p(3., 0.)),
                LineTo(p(6., 0.)),
                LineTo(p(6., 1.)),
                LineTo(p(6., 3.)),
            ]
        );
        assert_eq!(commands("M0 0 a1 1 0 0 1 1 1 1 1 0 0 0 2 2").len(), 3);
        assert_eq!(commands("M0 0 Q1 1 2 0 3 1 4 0 T5 5 6 6").len(), 5);
        assert_eq!(commands("M0 0 S1 1 2 0 3 1 4 0").len(), 3);
    }

    #[test]
    fn number_syntaxes() {
        assert_eq!(
            commands("M.5.5L-1-2l1e-3,2E2 L+4. -.25e+1"),
            vec![
                MoveTo(p(0.5, 0.5)),
                LineTo(p(-1., -2.)),
                LineTo(p(-1. + 1e-3, -2. + 200.)),
                LineTo(p(4., -2.5)),
            ]
        );
        assert_eq!(
            commands("\n\tM 1\r\n2\x0cL3 4 "),
            vec![MoveTo(p(1., 2.)), LineTo(p(3., 4.))]
        );
        assert_eq!(commands("M1.5e1.5"), vec![MoveTo(p(15., 0.5))]);
        assert_eq!(commands("M1.e1-.1E+1"), vec![MoveTo(p(10., -1.))]);
    }

    #[test]
    fn one_subpath() {
        let s = parse_subpath("M 9 9 m 1 1 l 1 0 0 1 z").unwrap();
        assert_eq!(s.start, p(10., 10.));
        assert_eq!(s.start_offset, 6);
        assert!(s.closed);
        assert_eq!(s.commands.len(), 2);
        assert_eq!(s.commands[1].offset, 18);
        assert!(!parse_subpath("M 0 0 L 1 1").unwrap().closed);
        assert!(parse_subpath("M 0 0 L 1 1 z Z").unwrap().closed);
    }

    #[test]
    fn errors_name_the_problem_and_where() {
        assert_eq!(
            error("M 0 0 L 1 1 X 3"),
            "unknown command 'X' at character 13 (the commands are M L H V C S Q T A Z, in \
             lower case for relative coordinates)"
        );
        assert!(error("").starts_with("empty path data"));
        assert!(error(" \n ").starts_with("empty path data"));
        assert_eq!(
            error("M 0 0 C 1 1 2 2"),
            "missing numbers: 'C' needs 6 (x1 y1 x2 y2 x y), got 4 at character 16"
        );
        assert_eq!(
            error("M 0 0 L 1 L 2 2"),
            "missing numbers: 'L' needs 2 (x y), got 1 at character 11"
        );
        assert_eq!(
            error("M 0 0 a 1 1 0 2 0 5 5"),
            "'a' expects a flag (0 or 1) for its large-arc-flag, got '2' at character 15"
        );
        assert_eq!(
            error("M 0 0 a 1 1 0 1 .5 5 5"),
            "'a' expects a flag (0 or 1) for its sweep-flag, got '.5' at character 17"
        );
        assert_eq!(
            error("M 0 0 L NaN 1"),
            "not a finite number: 'NaN' at character 9"
        );
        assert_eq!(
            error("M 0 0 L 1 -Infinity"),
            "not a finite number: '-Infinity' at character 11"
        );
        assert!(error("M 0 0 nan 1").starts_with("not a finite number: 'nan'"));
        assert!(error("M 0 0 L 1 inf").starts_with("not a finite number: 'inf'"));
        assert_eq!(
            error("M 0 0 L 1e999 0"),
            "number out of range: '1e999' at character 9"
        );
        assert_eq!(
            error("M 0 0 L 1e 0"),
            "malformed number '1e': the exponent needs digits at character 10"
        );
        assert_eq!(error("M 0 0 L - 0"), "malformed number '-' at character 9");
        assert_eq!(
            error("L 0 0 1 1"),
            "path data must start with a move-to (M or m), got 'L' at character 1"
        );
        assert!(error("1 1").starts_with("path data must start with a move-to"));
        assert_eq!(
            error("M 0 0 L 1 1 M 2 2 L 3 3"),
            "several subpaths; give each its own path (a second move-to) at character 13"
        );
        assert!(error("M 0 0 L 1 1 z m 2 2").starts_with("several subpaths"));
        assert!(error("M 0 0 L 1 1 Z L 3 3").starts_with("several subpaths"));
        assert!(error("M 0 0 L 1 1 Z 3 3").starts_with("a number after Z/z"));
        assert_eq!(
            error("M 0 0 L 1 1,"),
            "a comma must stand between two numbers at character 12"
        );
        assert!(error("M 0 0 L 1 1 , L 2 2").starts_with("a comma must stand"));
        assert_eq!(
            error("M 0 0 L 1 @"),
            "expected a number, got '@' at character 11"
        );
        assert!(error("M 0 0 L 1 1 é").starts_with("unknown command 'é'"));
        assert!(error("M 1e308 0 l 1e308 0 l 1e308 0").starts_with("coordinates out of range"));
    }
}
