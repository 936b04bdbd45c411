// auto_tiles.wgsl — `render.antialias` = "auto" (paper §4.6), after auto_classify.wgsl: the
// tiles of AUTO_TILE × AUTO_TILE pixels it queued, whose pixels' footprints meet a feature.
// The lines that bound what the rays see, or their lights, are found once for the tile's whole
// square (`tile_cuts`): they are all the lines its pixels' own tests can find, so a pixel that
// none of them crosses keeps its point sample, and only the others are left to
// auto_isolated.wgsl one by one. Over the bench scenes most of the pixels whose footprints meet
// a feature lie inside one facet, in tiles no line cuts or away from the lines that cut theirs:
// their test is made once a tile rather than once a pixel. One invocation a queued
// tile (its dispatch sized by prepare.wgsl `cs_prepare`).

// The tiles (auto_classify.wgsl has their layout) and [0] their count; [1]: invocations per
// row of the dispatch grid (prepare.wgsl).
@group(1) @binding(0) var<storage, read> tiles: array<u32>;
@group(1) @binding(1) var<storage, read> tiles_info: array<u32>;
// The pixels for auto_isolated.wgsl, and [0] their count (atomic).
@group(1) @binding(2) var<storage, read_write> candidates: array<u32>;
@group(1) @binding(3) var<storage, read_write> candidates_info: array<atomic<u32>>;

// The lines that bound what the rays through square q (a tile's) see, or their lights, and that
// cross it (`crosses_square`, in the tile's coordinates): the test auto_isolated.wgsl makes of
// each pixel, made of the tile, with every line kept rather than stopping at the first.
// `overflow` where the tile's test cannot tell (too many members, cells or lines, an end in the
// way: its pixels are then asked one by one). Every step of the test is monotone in the square:
// a pixel's rays are some of the tile's, so its members (lines.wgsl `line_members`), the facets
// its rays may see and the region they cross are some of the tile's, and so are its lines; a
// line that crosses its square crosses the tile's (each side of a line is linear over the
// image). So where no line crosses the tile none crosses any of its pixels, and a pixel that
// none of the tile's lines comes near keeps its point sample as its own test would find.
fn tile_cuts(q: Square) -> Cuts {
    let h = load_header();
    var cuts = no_cuts();
    let m = line_members(h, q);
    if (!m.ok) {
        cuts.overflow = true;
        return cuts;
    }
    cut_by_members(&cuts, h, m, q);
    if (!cuts.overflow && (m.n > 1u || m.n_clips > 0u) && !cut_where_meeting(&cuts, h, m, q)) {
        cuts.overflow = true;
    }
    return cuts;
}

// How near a line of the tile's, in its square's units along the line's steeper axis, must come
// to a pixel's square to count as crossing it: the pixel's own test finds the same line worked
// out in the pixel's coordinates, rounded apart, and takes one line of two that lie within
// 1e-5 of each other (lines.wgsl `add_cut`). Erring towards "cut" only sends a pixel to its own
// test.
const TILE_CUT_MARGIN: f32 = 1e-3;

// Whether some line of `cuts` (the tile's, each divided by its steeper gradient: `steeper`)
// crosses, or comes within TILE_CUT_MARGIN of, the square of the pixel at `p` in the tile.
fn near_pixel(cuts: Cuts, p: vec2<u32>) -> bool {
    let side = 1.0 / f32(AUTO_TILE);
    let lo = vec2<f32>(p) * side;
    for (var i = 0u; i < cuts.n; i++) {
        let l = cuts.line[i];
        let at = l.x + dot(l.yz, lo);
        let f = vec4<f32>(at, at + l.y * side, at + l.z * side, at + (l.y + l.z) * side);
        if (min(min(f.x, f.y), min(f.z, f.w)) < TILE_CUT_MARGIN
            && max(max(f.x, f.y), max(f.z, f.w)) > -TILE_CUT_MARGIN) {
            return true;
        }
    }
    return false;
}

@compute @workgroup_size(TRACE_GROUP_SIZE)
fn cs_auto_tiles(@builtin(global_invocation_id) id: vec3<u32>) {
    let slot = id.y * tiles_info[1] + id.x;
    if (slot >= tiles_info[0]) {
        return;
    }
    let first = tiles[2u * slot];
    let more = tiles[2u * slot + 1u];
    let width = u32(frame.view.x);
    let origin = vec2<u32>(first % width, first / width);
    let cuts = tile_cuts(Square(vec2<f32>(origin), f32(AUTO_TILE)));
    // The tile's pixels that some line of its comes near (all of them where it cannot tell).
    var cut = more;
    if (!cuts.overflow) {
        // Each line in units of its steeper axis, once for the tile's pixels.
        var steeper = cuts;
        for (var i = 0u; i < cuts.n; i++) {
            steeper.line[i] = cuts.line[i] / max(abs(cuts.line[i].y), abs(cuts.line[i].z));
        }
        cut = 0u;
        for (var k = 0u; k < AUTO_TILE * AUTO_TILE; k++) {
            let p = vec2<u32>(k % AUTO_TILE, k / AUTO_TILE);
            if (((more >> k) & 1u) != 0u && near_pixel(steeper, p)) {
                cut |= 1u << k;
            }
        }
    }
    // The tile's pixels side by side in the queue, so that the next pass's neighbouring
    // invocations take neighbouring pixels (one slot each taken in turn interleaves the
    // pixels of many tiles, and costs the 1000 scratches a fifth of their frame on lavapipe).
    var at = atomicAdd(&candidates_info[0], countOneBits(cut));
    for (var k = 0u; k < AUTO_TILE * AUTO_TILE; k++) {
        if (((cut >> k) & 1u) != 0u) {
            let pixel = origin + vec2<u32>(k % AUTO_TILE, k / AUTO_TILE);
            candidates[at] = pixel.y * width + pixel.x;
            at++;
        }
    }
}
