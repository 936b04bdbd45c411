//! The WGSL of the surface renderer, assembled from the stage files in `shaders/surface/`.
//!
//! Each module is a prelude of the constants the shaders share with Rust (written from the Rust
//! values by [`wgsl::limits`], so the two cannot drift) followed by the stage files it needs, in
//! order. Every module holding `common.wgsl` declares the specialisation's pipeline-overridable
//! constants (`ROUND_ENDS`, `PERTURBED`, `AOVS`, `ANY_LIGHTS`; [`crate::specialization`]), which its
//! pipelines set:
//!
//! | file | what it holds |
//! |---|---|
//! | [`wgsl::FRAME`], [`wgsl::LIGHTING`] | shared with every renderer: the frame's type, the camera ray, the proxy's vertex stage, AOV writes, Blinn-Phong lighting |
//! | `common.wgsl` | bindings, packed-record loaders (paper §3.1) |
//! | `data_buffer.wgsl`, `data_texture.wgsl` | the data texture's texels read from a storage buffer (the renderer) or from the texture (the exported shader) |
//! | `feature.wgsl` | one feature in its cross-section: classes and events (§4.2) |
//! | `ends.wgsl` | round caps and the other ends (§4.4) |
//! | `csg.wgsl` | several features in a cell, exactly (§4.3) |
//! | `grid_walk.wgsl` | the cells under the ray (§4.1) |
//! | `pixel.wgsl` | one pixel whole: primary ray, shadow rays, shading, AOVs |
//! | `open_base.wgsl` | the shortcut for a ray that certainly sees bare base |
//! | `first_pass.wgsl` | two passes, 1: bare-base pixels finished, the rest queued |
//! | `prepare.wgsl` | two passes: the trace pass's dispatch size from the queue |
//! | `trace_pass.wgsl` | two passes, 2: the whole tracer over the queued pixels |
//! | `full_pass.wgsl` | one pass: every pixel traced whole in the fragment stage |
//! | `supersample_pass.wgsl` | antialiasing, 1: each of a pixel's n × n sample rays, summed |
//! | `supersample_resolve.wgsl` | antialiasing, 2: each pixel's mean, encoded |
//! | `samples.wgsl` | what the antialiasing passes share: sample rays on the plane, the mean |
//! | `accumulate.wgsl` | what the sampling passes share: a sample added into its pixel's sums |
//! | `queued.wgsl` | what the passes over a queue share: the queue, and an invocation's pixel |
//! | `auto_classify.wgsl` | "auto" antialiasing, 1: the pixels whose footprint needs more, queued, those that meet a feature by tiles |
//! | `auto_tiles.wgsl` | "auto" antialiasing, 1a: the pixels of the tiles that some line cuts, queued |
//! | `auto_isolated.wgsl` | "auto" antialiasing, 1b: which of those pixels see one isolated feature or bare base across the outline, queued as strips or for samples |
//! | `lines.wgsl` | "auto" antialiasing: which pixels see one feature's prism, and their strips (§4.2, §4.6) |
//! | `meeting.wgsl` | "auto" antialiasing: which pixels where grooves meet are cut by one groove's lines alone (§4.3, §4.6) |
//! | `auto_pass.wgsl` | "auto" antialiasing, 2: each sample ray of the sampled pixels, summed |
//! | `lines_pass.wgsl` | "auto" antialiasing, 2: the ray of each queued strip of the line-sampled pixels, summed |
//! | `auto_resolve.wgsl` | "auto" antialiasing, 3: each queued pixel's mean, encoded |

use crate::auto_pattern::{self, AUTO_SAMPLES, REFERENCE_SIDE};
use crate::wgsl;
use groovers_core::bake::occupancy::SUB_CELLS;
use groovers_core::bake::pack::{DATA_TEXTURE_WIDTH, cell_flags, end_kind};

/// Invocations per workgroup of the trace pass.
pub const TRACE_GROUP_SIZE: u32 = 64;
/// Workgroups per row of the trace pass's dispatch (within WebGPU's default limit of 65535).
pub const MAX_GROUPS_X: u32 = 32768;
/// Pixels a side of the supersampling passes' square workgroups.
pub const SUPERSAMPLE_GROUP_SIDE: u32 = 8;
/// The bit of a pixel's hit count in the accumulator that marks it queued for "auto"
/// antialiasing's samples (auto_classify.wgsl); the count itself stays below it.
pub const AUTO_QUEUED: u32 = 1 << 31;
/// With [`AUTO_QUEUED`]: the pixel is line-sampled (lines.wgsl), its sums weighted by its strips'
/// areas, with no hit count.
pub const AUTO_LINE: u32 = 1 << 30;
/// A bit of the frame's `flags.w` (otherwise the samples a side, 1 for "auto") that turns "auto"'s
/// line sampling off, so that every queued pixel is sampled (`GROOVERS_AUTO_LINES=off`, for the
/// tests and benches).
pub const AUTO_LINES_OFF: u32 = 1 << 16;
/// A bit of the frame's `flags.w` that turns "auto"'s tiles off (auto_tiles.wgsl), so that every
/// pixel whose footprint meets a feature is asked on its own (`GROOVERS_AUTO_TILES=off`, for the
/// test that the tiles change no pixel).
pub const AUTO_TILES_OFF: u32 = 1 << 17;
/// A bit of the frame's `flags.w` that makes "auto" list every block of pixels for its
/// per-pixel classifying pass, bare or not (auto_classify.wgsl `cs_auto_blocks`;
/// `GROOVERS_AUTO_BLOCKS=off`, for the test that the blocks change no pixel).
pub const AUTO_BLOCKS_OFF: u32 = 1 << 18;
/// Pixels a side of the square tiles of "auto"'s tile pass: one invocation a tile whose pixels'
/// footprints meet a feature, which asks whether any line cuts the tile's square
/// (auto_tiles.wgsl), so that the pixels of a tile none cuts skip the line-sampling passes.
pub const AUTO_TILE: u32 = 4;
const _: () = assert!(
    SUPERSAMPLE_GROUP_SIDE.is_multiple_of(AUTO_TILE) && AUTO_TILE * AUTO_TILE <= 32,
    "a classifying workgroup holds whole tiles, each pixel of a tile a bit of a u32"
);
/// Most strips a line-sampled pixel's square may be cut into (lines.wgsl), bounding the loops
/// that find them. A pixel cut into more is sampled instead.
pub const MAX_LINE_REGIONS: u32 = 8;
const _: () = assert!(
    (groovers_core::scene::MAX_SUPERSAMPLING as u32) < AUTO_LINES_OFF && MAX_SAMPLES < AUTO_LINE
);
const _: () = assert!(AUTO_SAMPLES <= MAX_SAMPLES && MAX_SAMPLES < AUTO_QUEUED);
/// Fixed-point one of the supersampling accumulator (a sample's clamped linear colour × this,
/// rounded): [`MAX_SAMPLES`] samples of 1 stay within a u32, and the rounding (2⁻¹⁷ a sample)
/// stays far below an 8-bit level.
pub const ACCUMULATOR_ONE: u32 = 1 << 16;
/// Most samples a pixel ([`groovers_core::scene::MAX_SUPERSAMPLING`]²).
pub const MAX_SAMPLES: u32 =
    (groovers_core::scene::MAX_SUPERSAMPLING * groovers_core::scene::MAX_SUPERSAMPLING) as u32;
const _: () = assert!((MAX_SAMPLES as u64) * (ACCUMULATOR_ONE as u64) < u32::MAX as u64);

const COMMON: &str = include_str!("../shaders/surface/common.wgsl");
const DATA_BUFFER: &str = include_str!("../shaders/surface/data_buffer.wgsl");
const DATA_TEXTURE: &str = include_str!("../shaders/surface/data_texture.wgsl");
const FEATURE: &str = include_str!("../shaders/surface/feature.wgsl");
const ENDS: &str = include_str!("../shaders/surface/ends.wgsl");
const CSG: &str = include_str!("../shaders/surface/csg.wgsl");
const GRID_WALK: &str = include_str!("../shaders/surface/grid_walk.wgsl");
const PIXEL: &str = include_str!("../shaders/surface/pixel.wgsl");
const FULL_PASS: &str = include_str!("../shaders/surface/full_pass.wgsl");
const OPEN_BASE: &str = include_str!("../shaders/surface/open_base.wgsl");
const FIRST_PASS: &str = include_str!("../shaders/surface/first_pass.wgsl");
const PREPARE: &str = include_str!("../shaders/surface/prepare.wgsl");
const TRACE_PASS: &str = include_str!("../shaders/surface/trace_pass.wgsl");
const SUPERSAMPLE_PASS: &str = include_str!("../shaders/surface/supersample_pass.wgsl");
const SUPERSAMPLE_RESOLVE: &str = include_str!("../shaders/surface/supersample_resolve.wgsl");
const SAMPLES: &str = include_str!("../shaders/surface/samples.wgsl");
const ACCUMULATE: &str = include_str!("../shaders/surface/accumulate.wgsl");
const QUEUED: &str = include_str!("../shaders/surface/queued.wgsl");
const AUTO_CLASSIFY: &str = include_str!("../shaders/surface/auto_classify.wgsl");
const BLOCKS: &str = include_str!("../shaders/surface/blocks.wgsl");
const AUTO_TILES: &str = include_str!("../shaders/surface/auto_tiles.wgsl");
const AUTO_PASS: &str = include_str!("../shaders/surface/auto_pass.wgsl");
const LINES: &str = include_str!("../shaders/surface/lines.wgsl");
const MEETING: &str = include_str!("../shaders/surface/meeting.wgsl");
const AUTO_ISOLATED: &str = include_str!("../shaders/surface/auto_isolated.wgsl");
const LINES_PASS: &str = include_str!("../shaders/surface/lines_pass.wgsl");
const AUTO_RESOLVE: &str = include_str!("../shaders/surface/auto_resolve.wgsl");
const MESH_PASS: &str = include_str!("../shaders/surface/mesh_pass.wgsl");

/// An end kind (bake/pack.rs `end_kind`, a small whole number stored as f32) as the integer the
/// prelude injects.
const fn end_kind_index(kind: f32) -> u32 {
    kind as u32
}

/// The constants every module starts with: the shared limits ([`wgsl::limits`]) and the
/// surface renderer's own.
fn prelude() -> String {
    assert!(DATA_TEXTURE_WIDTH.is_power_of_two());
    wgsl::limits(&[
        ("DATA_WIDTH_LOG2", DATA_TEXTURE_WIDTH.trailing_zeros()),
        ("TRACE_GROUP_SIZE", TRACE_GROUP_SIZE),
        ("MAX_GROUPS_X", MAX_GROUPS_X),
        ("SUPERSAMPLE_GROUP_SIDE", SUPERSAMPLE_GROUP_SIDE),
        ("AUTO_TILE", AUTO_TILE),
        ("AUTO_SAMPLES", AUTO_SAMPLES),
        ("REFERENCE_SIDE", REFERENCE_SIDE),
        ("AUTO_QUEUED", AUTO_QUEUED),
        ("AUTO_LINE", AUTO_LINE),
        ("AUTO_LINES_OFF", AUTO_LINES_OFF),
        ("AUTO_TILES_OFF", AUTO_TILES_OFF),
        ("AUTO_BLOCKS_OFF", AUTO_BLOCKS_OFF),
        ("MAX_LINE_REGIONS", MAX_LINE_REGIONS),
        ("ACCUMULATOR_ONE", ACCUMULATOR_ONE),
        ("SUB_CELLS", SUB_CELLS),
        ("COUNT_MASK", cell_flags::COUNT_MASK),
        ("END_KIND_BUTT", end_kind_index(end_kind::BUTT)),
        ("END_KIND_ROUND", end_kind_index(end_kind::ROUND)),
        ("END_KIND_MITRE", end_kind_index(end_kind::MITRE)),
        (
            "END_KIND_INTERSECTED",
            end_kind_index(end_kind::INTERSECTED),
        ),
    ]) + "\n"
}

/// How a module reads the data texture's texels (binding 2 and `fn texel`, which `common.wgsl`
/// leaves to one of two files).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DataTexels {
    /// From a storage buffer (`data_buffer.wgsl`): the renderer's modules.
    Buffer,
    /// From the rgba32float texture (`data_texture.wgsl`): the exported shader.
    Texture,
}

/// The prelude, then `files` in order; where they hold `common.wgsl`, the data access `data`
/// right after it.
fn assemble_reading(files: &[&str], data: DataTexels) -> String {
    let mut source = prelude();
    for &file in files {
        source += file;
        source.push('\n');
        if file == COMMON {
            source += match data {
                DataTexels::Buffer => DATA_BUFFER,
                DataTexels::Texture => DATA_TEXTURE,
            };
            source.push('\n');
        }
    }
    source
}

/// A module of the renderer: `files`, the data read from a storage buffer.
fn assemble(files: &[&str]) -> String {
    assemble_reading(files, DataTexels::Buffer)
}

/// Pass 1: `vs_proxy` (wgsl::FRAME) and `fs_first`.
pub fn first_pass() -> String {
    assemble(&[wgsl::FRAME, wgsl::LIGHTING, COMMON, OPEN_BASE, FIRST_PASS])
}

/// Between the passes: `cs_prepare` (and `cs_prepare_auto`, the "auto" sample pass's).
pub fn prepare() -> String {
    assemble(&[PREPARE])
}

/// The tracer's stages, in order.
const TRACER: [&str; 8] = [
    wgsl::FRAME,
    wgsl::LIGHTING,
    COMMON,
    FEATURE,
    ENDS,
    CSG,
    GRID_WALK,
    PIXEL,
];

/// Pass 2: `cs_trace`, the whole tracer over the queued pixels.
pub fn trace_pass() -> String {
    let mut files = TRACER.to_vec();
    files.extend([QUEUED, TRACE_PASS]);
    assemble(&files)
}

/// The one-pass renderer: `vs_proxy` (wgsl::FRAME) and `fs_full`.
pub fn full_pass() -> String {
    full_pass_reading(DataTexels::Buffer)
}

/// The one-pass renderer reading the data texture itself, as an engine binds it: the exported
/// shader's code ([`crate::export::module_source`]).
pub fn full_pass_on_textures() -> String {
    full_pass_reading(DataTexels::Texture)
}

/// The one-pass renderer, its data read as `data` says.
fn full_pass_reading(data: DataTexels) -> String {
    let mut files = TRACER.to_vec();
    files.push(FULL_PASS);
    assemble_reading(&files, data)
}

/// Antialiasing by supersampling, 1: `cs_supersample`, the whole tracer for each sample ray.
pub fn supersample_pass() -> String {
    let mut files = TRACER.to_vec();
    files.extend([SAMPLES, ACCUMULATE, SUPERSAMPLE_PASS]);
    assemble(&files)
}

/// Antialiasing by supersampling, 2: `cs_resolve`, each pixel's mean encoded.
pub fn supersample_resolve() -> String {
    assemble(&[
        wgsl::FRAME,
        wgsl::LIGHTING,
        COMMON,
        SAMPLES,
        SUPERSAMPLE_RESOLVE,
    ])
}

/// "auto" antialiasing, 1: `cs_auto_blocks`, the blocks of pixels whose footprint is not bare
/// listed, then `cs_auto_classify` over their pixels: those whose footprint needs more than
/// their point sample queued for `cs_auto_isolated` (or, with line sampling off, for samples),
/// those whose footprint meets a feature by their tiles, for `cs_auto_tiles`.
pub fn auto_classify() -> String {
    assemble(&[wgsl::FRAME, wgsl::LIGHTING, COMMON, BLOCKS, AUTO_CLASSIFY])
}

/// The line-sampling test of a square (lines.wgsl `line_members`, its cuts, meeting.wgsl), as
/// the tile pass and the isolated-feature pass both ask it.
const LINE_TEST: [&str; 5] = [wgsl::FRAME, wgsl::LIGHTING, COMMON, LINES, MEETING];

/// "auto" antialiasing, 1a: `cs_auto_tiles`, the pixels of each queued tile that some line cuts
/// (lines.wgsl, meeting.wgsl) queued for `cs_auto_isolated`.
pub fn auto_tiles() -> String {
    let mut files = LINE_TEST.to_vec();
    files.push(AUTO_TILES);
    assemble(&files)
}

/// "auto" antialiasing, 2: `cs_auto`, each sample of the queued pixels ([`auto_pattern`]) shaded,
/// by the open-base shortcut where it applies and the whole tracer elsewhere.
pub fn auto_pass() -> String {
    let pattern = auto_pattern::wgsl();
    let mut files = TRACER.to_vec();
    files.extend([SAMPLES, ACCUMULATE, OPEN_BASE, &pattern, QUEUED, AUTO_PASS]);
    assemble(&files)
}

/// "auto" antialiasing, 1b: `cs_auto_isolated`, the queued pixels that see one isolated feature's
/// prism, or bare base across the outline, cut into strips (lines.wgsl), the others queued for
/// samples.
pub fn auto_isolated() -> String {
    let mut files = LINE_TEST.to_vec();
    files.extend([QUEUED, AUTO_ISOLATED]);
    assemble(&files)
}

/// "auto" antialiasing, 2: `cs_lines`, the ray through each queued strip of the line-sampled
/// pixels, traced by the whole tracer.
pub fn lines_pass() -> String {
    let mut files = TRACER.to_vec();
    files.extend([ACCUMULATE, LINES_PASS]);
    assemble(&files)
}

/// "auto" antialiasing, 3: `cs_auto_resolve`, each queued pixel's mean encoded.
pub fn auto_resolve() -> String {
    assemble(&[
        wgsl::FRAME,
        wgsl::LIGHTING,
        COMMON,
        SAMPLES,
        BLOCKS,
        AUTO_RESOLVE,
    ])
}

/// A mesh's passes: `vs_shell`, `fs_shell_exit` and `fs_mesh`, the whole tracer in each
/// fragment's tangent frame.
pub fn mesh_pass() -> String {
    let mut files = TRACER.to_vec();
    files.push(MESH_PASS);
    assemble(&files)
}

/// Every module of the surface renderer, named (for validation in the tests).
pub fn all() -> Vec<(&'static str, String)> {
    vec![
        ("first_pass", first_pass()),
        ("prepare", prepare()),
        ("trace_pass", trace_pass()),
        ("full_pass", full_pass()),
        ("supersample_pass", supersample_pass()),
        ("supersample_resolve", supersample_resolve()),
        ("auto_classify", auto_classify()),
        ("auto_tiles", auto_tiles()),
        ("auto_isolated", auto_isolated()),
        ("auto_pass", auto_pass()),
        ("lines_pass", lines_pass()),
        ("auto_resolve", auto_resolve()),
        ("mesh_pass", mesh_pass()),
    ]
}
