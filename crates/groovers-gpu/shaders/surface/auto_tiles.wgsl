// auto_tiles.wgsl — `render.antialias` = "auto" (paper §4.6), after auto_classify.wgsl: the
// tiles of AUTO_TILE × AUTO_TILE pixels it queued, whose pixels' footprints meet a feature.
// Where no line that bounds what the rays see, or their lights, crosses the tile's whole square
// (`tile_uncut`), none crosses any of its pixels', and each keeps its point sample; otherwise
// those pixels are left to auto_isolated.wgsl one by one. Over the bench scenes most of the
// pixels whose footprints meet a feature lie inside one facet, and most of those in tiles no
// line cuts: their test is made once a tile rather than once a pixel. One invocation a queued
// tile (its dispatch sized by prepare.wgsl `cs_prepare`).

// The tiles (auto_classify.wgsl has their layout) and [0] their count; [1]: invocations per
// row of the dispatch grid (prepare.wgsl).
@group(1) @binding(0) var<storage, read> tiles: array<u32>;
@group(1) @binding(1) var<storage, read> tiles_info: array<u32>;
// The pixels for auto_isolated.wgsl, and [0] their count (atomic).
@group(1) @binding(2) var<storage, read_write> candidates: array<u32>;
@group(1) @binding(3) var<storage, read_write> candidates_info: array<atomic<u32>>;

// Whether no line that bounds what the rays see, or their lights, crosses square q (a tile's):
// the test auto_isolated.wgsl makes of each pixel, made of the tile. It holds for each pixel of
// the tile then, as every step of the test is monotone in the square: a pixel's rays are some
// of the tile's, so its members (lines.wgsl `line_members`), the facets its rays may see and
// the region they cross are some of the tile's, and a line that crosses its square crosses the
// tile's (each side of a line is linear over the image). False where the tile's test cannot
// tell (too many members, cells or lines, an end in the way: its pixels are then asked one by
// one).
fn tile_uncut(q: Square) -> bool {
    let h = load_header();
    let m = line_members(h, q);
    if (!m.ok) {
        return false;
    }
    var cuts = no_cuts();
    cut_by_members(&cuts, h, m, q);
    if (cuts.n != 0u || cuts.overflow) {
        return false;
    }
    if ((m.n > 1u || m.n_clips > 0u) && !cut_where_meeting(&cuts, h, m, q)) {
        return false;
    }
    return cuts.n == 0u && !cuts.overflow;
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
    if (tile_uncut(Square(vec2<f32>(origin), f32(AUTO_TILE)))) {
        return;
    }
    // The tile's pixels side by side in the queue, so that the next pass's neighbouring
    // invocations take neighbouring pixels (one slot each taken in turn interleaves the
    // pixels of many tiles, and costs the 1000 scratches a fifth of their frame on lavapipe).
    var at = atomicAdd(&candidates_info[0], countOneBits(more));
    for (var k = 0u; k < AUTO_TILE * AUTO_TILE; k++) {
        if (((more >> k) & 1u) != 0u) {
            let pixel = origin + vec2<u32>(k % AUTO_TILE, k / AUTO_TILE);
            candidates[at] = pixel.y * width + pixel.x;
            at++;
        }
    }
}
