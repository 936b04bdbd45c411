// auto_classify.wgsl — `render.antialias` = "auto" (paper §4.6), its first passes: which pixels
// need more than their point sample, and how they get it. `cs_auto_blocks` asks the test below
// of each block of SUPERSAMPLE_GROUP_SIDE × SUPERSAMPLE_GROUP_SIDE pixels, one invocation a
// block, and lists the blocks whose footprint is not bare; `cs_auto_classify` asks it of each
// pixel of the listed blocks, one workgroup a block. A pixel that needs more than its point
// sample goes to auto_isolated.wgsl, which
// line-samples it (lines.wgsl, traced by lines_pass.wgsl a ray a strip) or queues it for
// auto_pass.wgsl's samples; with line sampling off it is queued for those here. A pixel whose
// footprint meets a feature goes there only through auto_tiles.wgsl: its tile of AUTO_TILE ×
// AUTO_TILE pixels is queued, and where no line cuts the tile's whole square, none of its
// pixels goes further.
//
// §4.6 starts from "the footprint of the pixel in texture space, just as in anisotropic texture
// filtering". Here the footprint is taken exactly rather than from linearised ray differentials:
// the pixel's square is a convex bundle of rays, so the texture-space region its rays cross
// between the proxy (h_top) and the base (h = 0) lies in the bounding box of its four corner
// rays' points at those two heights (a parallelogram's box under an orthographic camera, a
// quadrilateral's under a perspective one). If every sub-cell that box touches is empty
// (crates/groovers-core/src/bake/occupancy.rs: a clear bit promises no feature within a few ε),
// every ray of the pixel hits bare base at h = 0 with the base's normal and material, so the
// pixel's colour varies only as smooth Blinn-Phong shading does and its point sample stands for
// the box filter's mean. Shadows count (§4.6.1): a protrusion can shade bare base, so the box
// also grows along each light's direction by as far as a shadow ray from the base travels
// before it leaves the slab (h_max), and the grown box must be empty too.
//
// Every test errs on the side of "needs samples": a pixel at the plane's outline, across the
// horizon, with its eye inside the slab, or whose footprint spans more than
// MAX_FOOTPRINT_CELLS cells, is queued.

// The queue of pixel indices for auto_pass.wgsl, and [0] its length (atomic).
@group(1) @binding(0) var<storage, read_write> queue: array<u32>;
@group(1) @binding(1) var<storage, read_write> queue_info: array<atomic<u32>>;
// Per cell, 8 × 8 sub-cell bits (bit 8·j + i, low word first), as first_pass.wgsl reads them.
@group(1) @binding(2) var occupancy_tex: texture_2d<u32>;
// auto_pass.wgsl's accumulator: `cs_auto_classify` clears it for the pixels of the listed
// blocks, the only ones the later passes touch.
@group(1) @binding(3) var<storage, read_write> accumulator: array<u32>;
// The pixels that need more than their point sample, for auto_isolated.wgsl, and [0] their
// count.
@group(1) @binding(4) var<storage, read_write> candidates: array<u32>;
@group(1) @binding(5) var<storage, read_write> candidates_info: array<atomic<u32>>;

// The tiles whose pixels' footprints meet a feature, for auto_tiles.wgsl: per tile the image
// index of its first pixel and the mask of those pixels (bit AUTO_TILE · j + i for the pixel
// i, j from it), and [0] their count (atomic).
@group(1) @binding(6) var<storage, read_write> tiles: array<u32>;
@group(1) @binding(7) var<storage, read_write> tiles_info: array<atomic<u32>>;
// The blocks of pixels whose footprint is not bare, one index each (blocks.wgsl), and [0] their
// count (atomic), [1] the workgroups a row of `cs_auto_classify`'s dispatch (prepare.wgsl
// `cs_prepare_blocks`).
@group(1) @binding(8) var<storage, read_write> blocks: array<u32>;
@group(1) @binding(9) var<storage, read_write> blocks_info: array<atomic<u32>>;

// Per tile of this workgroup's pixels (row by row), the mask of its pixels that need more than
// their point sample and whose footprint meets a feature.
const GROUP_TILES: u32 = SUPERSAMPLE_GROUP_SIDE / AUTO_TILE;
var<workgroup> tile_more: array<atomic<u32>, GROUP_TILES * GROUP_TILES>;

// Most cells a footprint box may touch and still be tested (bounds the loop); a pixel whose box
// is larger (a distant or grazing view) is queued instead.
const MAX_FOOTPRINT_CELLS: u32 = 16u;
// How far the box grows, as a fraction of a cell: the corner rays are rounded in f32, and the
// first pass keeps the same margin from cell lines (open_base.wgsl `CELL_MARGIN`).
const FOOTPRINT_MARGIN: f32 = 1e-3;
// A block's test stands for its pixels' only if each pixel's box lies in the block's, but the
// pixels' corner rays are rounded apart from the block's: the block's box grows by this share
// of how far a rounding of its corner rays' directions can move their points (a point's
// distance along the ray over the ray's slope; about a hundred f32 ulps), and a corner ray
// counts as looking down, or up, only this far from the horizon, and as starting above the
// slab's top only by more than this share of its height, so that its pixels' do too.
const BLOCK_ROUNDING: f32 = 1e-5;

// A texture-space box, lo ≤ hi.
struct Box {
    lo: vec2<f32>,
    hi: vec2<f32>,
};

// Whether no sub-cell of the grid that box b (inside the grid) touches is occupied: BOX_EMPTY,
// BOX_OCCUPIED, or BOX_LARGE where it touches more than MAX_FOOTPRINT_CELLS cells.
const BOX_EMPTY: u32 = 0u;
const BOX_OCCUPIED: u32 = 1u;
const BOX_LARGE: u32 = 2u;

fn box_occupancy(h: Header, b: Box) -> u32 {
    let last = vec2<f32>(f32(h.nx) - 1.0, f32(h.ny) - 1.0);
    let g_lo = b.lo / h.cell;
    let g_hi = b.hi / h.cell;
    let c_lo = vec2<u32>(clamp(floor(g_lo), vec2<f32>(0.0), last));
    let c_hi = vec2<u32>(clamp(floor(g_hi), vec2<f32>(0.0), last));
    let span = c_hi - c_lo + vec2<u32>(1u);
    if (span.x * span.y > MAX_FOOTPRINT_CELLS) {
        return BOX_LARGE;
    }
    let top = f32(SUB_CELLS) - 1.0;
    for (var cy = c_lo.y; cy <= c_hi.y; cy++) {
        for (var cx = c_lo.x; cx <= c_hi.x; cx++) {
            let words = textureLoad(occupancy_tex, vec2<u32>(cx, cy), 0);
            if (words.x == 0u && words.y == 0u) {
                continue;
            }
            // The box's sub-cells in this cell.
            let cell = vec2<f32>(f32(cx), f32(cy));
            let s_lo = vec2<u32>(clamp(floor((g_lo - cell) * f32(SUB_CELLS)), vec2<f32>(0.0), vec2<f32>(top)));
            let s_hi = vec2<u32>(clamp(floor((g_hi - cell) * f32(SUB_CELLS)), vec2<f32>(0.0), vec2<f32>(top)));
            // Sub-cells s_lo.x ..= s_hi.x of one row of 8 bits.
            let row = (0xFFu >> (SUB_CELLS - 1u - s_hi.x)) & (0xFFu << s_lo.x);
            for (var j = s_lo.y; j <= s_hi.y; j++) {
                let word = select(words.x, words.y, j >= 4u);
                if (((word >> (8u * (j % 4u))) & row) != 0u) {
                    return BOX_OCCUPIED;
                }
            }
        }
    }
    return BOX_EMPTY;
}

// What a pixel's footprint asks for (see the header): its point sample alone, only the share of
// its square on the plane (its rays that meet the plane all see bare base that nothing shades),
// more where it meets a feature, or samples: where its eye is inside the slab, its rays cross
// the horizon, a point light lies below the slab's top or the footprint spans too many cells,
// none of which line sampling takes (lines.wgsl `line_members`: its region holds this one).
const FOOTPRINT_BARE: u32 = 0u;
const FOOTPRINT_BARE_OUTLINE: u32 = 1u;
const FOOTPRINT_MORE: u32 = 2u;
const FOOTPRINT_SAMPLED: u32 = 3u;

// What the footprint of the square of `side` pixels from image point `origin` asks for: a
// pixel's (side 1, `rounding` 0), or a block's, grown for its pixels' rounding (`rounding` =
// BLOCK_ROUNDING). Each step is monotone in the square (its rays are a convex bundle, so the
// points where its pixels' rays cross a plane lie in the hull of its corners'), so a block
// whose footprint is bare has only bare pixels.
fn footprint_kind(origin: vec2<f32>, side: f32, rounding: f32) -> u32 {
    let h = load_header();
    var b = Box(vec2<f32>(INF), vec2<f32>(-INF));
    var down = 0u;
    var up = 0u;
    var reach = 0.0;
    for (var c = 0u; c < 4u; c++) {
        let r = camera_ray(origin + side * vec2<f32>(f32(c & 1u), f32(c >> 1u)));
        // (An orthographic camera's origins vary across the square, linearly.)
        if (r.o.z <= frame.proxy.z + rounding * abs(r.o.z)) {
            return FOOTPRINT_SAMPLED;
        }
        if (r.d.z >= -rounding) {
            up += u32(r.d.z > rounding);
            continue;
        }
        down++;
        // From where the ray enters the slab to where it meets the base: a ray of a bare
        // footprint hits the base there, and one that reached a feature first is in it.
        let top = ray_at(r, (frame.proxy.z - r.o.z) / r.d.z).xy;
        let bottom = ray_at(r, -r.o.z / r.d.z).xy;
        b.lo = min(b.lo, min(top, bottom));
        b.hi = max(b.hi, max(top, bottom));
        if (rounding > 0.0) {
            reach = max(reach, (-r.o.z / r.d.z) / -r.d.z + length(bottom));
        }
    }
    // No corner looks down: d.z is linear across the square (camera_ray), so no ray of it does.
    if (up == 4u || (down == 0u && rounding == 0.0)) {
        return FOOTPRINT_BARE;
    }
    // Across the horizon: some of the square's rays run off to infinity.
    if (down < 4u) {
        return FOOTPRINT_SAMPLED;
    }
    let grow = FOOTPRINT_MARGIN * h.cell + rounding * reach;
    b.lo -= grow;
    b.hi += grow;
    // Wholly off the plane: every ray misses the proxy, the pixel is background.
    if (any(b.hi < vec2<f32>(0.0)) || any(b.lo > frame.proxy.xy)) {
        return FOOTPRINT_BARE;
    }
    // Across the plane's outline: coverage varies within the pixel. What the rays that meet
    // the plane see is asked below as for any pixel: past the plane's rectangle texture space is
    // bare base (docs/semantics.md), and the box is clipped to the rectangle.
    let outline = any(b.lo <= vec2<f32>(0.0)) || any(b.hi >= frame.proxy.xy);
    // Shadows (§4.6.1): where the base's shadow rays run before they leave the slab. On a
    // surface with nothing above the base (h_max ≤ 0) they leave at once (pixel.wgsl).
    var lit = b;
    let n_lights = min(frame.flags.x, MAX_LIGHTS);
    if (frame.flags.y != 0u && h.h_max > 0.0) {
        for (var i = 0u; i < n_lights; i++) {
            let light = frame.lights[i];
            if (light.kind.x == 1.0) {
                // A point light: the base's points seen from it, on the plane h = h_max, are
                // the box scaled about the light's foot by k (a central projection); a light
                // below the slab's top is not bounded so.
                let p = light.vector.xyz;
                if (p.z <= h.h_max) {
                    return FOOTPRINT_SAMPLED;
                }
                let k = (p.z - h.h_max) / p.z;
                lit.lo = min(lit.lo, p.xy + (b.lo - p.xy) * k);
                lit.hi = max(lit.hi, p.xy + (b.hi - p.xy) * k);
            } else {
                let l = light.vector.xyz;
                // A light at or below the horizon lights no base point: no shadow to find.
                if (l.z <= 0.0) {
                    continue;
                }
                let shift = l.xy * (h.h_max / l.z);
                lit.lo = min(lit.lo, b.lo + shift);
                lit.hi = max(lit.hi, b.hi + shift);
            }
        }
        // Past the plane's rectangle texture space is bare base (docs/semantics.md).
        lit.lo = max(lit.lo - grow, vec2<f32>(0.0));
        lit.hi = min(lit.hi + grow, h.extent);
    }
    lit.lo = max(lit.lo, vec2<f32>(0.0));
    lit.hi = min(lit.hi, h.extent);
    let occupancy = box_occupancy(h, lit);
    if (occupancy == BOX_LARGE) {
        return FOOTPRINT_SAMPLED;
    }
    if (occupancy == BOX_OCCUPIED) {
        return FOOTPRINT_MORE;
    }
    return select(FOOTPRINT_BARE, FOOTPRINT_BARE_OUTLINE, outline);
}

// One invocation a block of pixels (the whole image's, in workgroups of 8 × 8 blocks): a block
// whose footprint is bare has only bare pixels, which keep their point samples; the others are
// listed for `cs_auto_classify` (all of them with `AUTO_BLOCKS_OFF`, for the test that the
// blocks change no pixel). On a CPU rasteriser (lavapipe) the per-pixel pass over the whole
// image cost about three times a bare view's point-sampled frame.
@compute @workgroup_size(8, 8, 1)
fn cs_auto_blocks(@builtin(global_invocation_id) id: vec3<u32>) {
    let per_row = blocks_per_row();
    let rows = (u32(frame.view.y) + SUPERSAMPLE_GROUP_SIDE - 1u) / SUPERSAMPLE_GROUP_SIDE;
    if (id.x >= per_row || id.y >= rows) {
        return;
    }
    let side = f32(SUPERSAMPLE_GROUP_SIDE);
    if ((frame.flags.w & AUTO_BLOCKS_OFF) == 0u
        && footprint_kind(vec2<f32>(id.xy) * side, side, BLOCK_ROUNDING) == FOOTPRINT_BARE) {
        return;
    }
    let slot = atomicAdd(&blocks_info[0], 1u);
    blocks[slot] = id.y * per_row + id.x;
}

// One workgroup a block `cs_auto_blocks` listed (prepare.wgsl `cs_prepare_blocks` sizes the
// dispatch), one invocation a pixel of it.
@compute @workgroup_size(SUPERSAMPLE_GROUP_SIDE, SUPERSAMPLE_GROUP_SIDE, 1)
fn cs_auto_classify(@builtin(workgroup_id) group: vec3<u32>,
                    @builtin(local_invocation_id) local: vec3<u32>) {
    let id = block_pixel(blocks[group.y * atomicLoad(&blocks_info[1]) + group.x], local.xy);
    let width = u32(frame.view.x);
    var kind = FOOTPRINT_BARE;
    if (id.x < width && id.y < u32(frame.view.y)) {
        kind = footprint_kind(vec2<f32>(id.xy), 1.0, 0.0);
    }
    let index = id.y * width + id.x;
    if (id.x < width && id.y < u32(frame.view.y)) {
        for (var k = 0u; k < 4u; k++) {
            accumulator[4u * index + k] = 0u;
        }
    }
    let lines = (frame.flags.w & AUTO_LINES_OFF) == 0u;
    let tile = (local.y / AUTO_TILE) * GROUP_TILES + local.x / AUTO_TILE;
    if ((!lines && kind != FOOTPRINT_BARE) || kind == FOOTPRINT_SAMPLED) {
        let slot = atomicAdd(&queue_info[0], 1u);
        queue[slot] = index;
        accumulator[4u * index + 3u] = AUTO_QUEUED;
    } else if (kind == FOOTPRINT_MORE && (frame.flags.w & AUTO_TILES_OFF) == 0u) {
        atomicOr(&tile_more[tile], 1u << ((local.y % AUTO_TILE) * AUTO_TILE + local.x % AUTO_TILE));
    } else if (kind != FOOTPRINT_BARE) {
        // A pixel across the outline whose footprint on the plane is bare base is marked for
        // auto_isolated.wgsl (AUTO_LINE alone, which it replaces); with the tiles off, one
        // whose footprint meets a feature goes there on its own.
        if (kind == FOOTPRINT_BARE_OUTLINE) {
            accumulator[4u * index + 3u] = AUTO_LINE;
        }
        let slot = atomicAdd(&candidates_info[0], 1u);
        candidates[slot] = index;
    }
    // The rest is asked by auto_tiles.wgsl and auto_isolated.wgsl, over these tiles and pixels
    // only: their code is large, and on a CPU rasteriser (lavapipe) every invocation of a pass
    // pays for its pass's code whether it runs it or not. Each tile is queued by its first
    // pixel's invocation.
    workgroupBarrier();
    if (local.x % AUTO_TILE == 0u && local.y % AUTO_TILE == 0u) {
        let more = atomicLoad(&tile_more[tile]);
        if (more != 0u) {
            let slot = atomicAdd(&tiles_info[0], 1u);
            tiles[2u * slot] = index;
            tiles[2u * slot + 1u] = more;
        }
    }
}
