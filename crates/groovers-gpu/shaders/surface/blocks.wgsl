// blocks.wgsl — "auto"'s blocks of SUPERSAMPLE_GROUP_SIDE × SUPERSAMPLE_GROUP_SIDE pixels
// (auto_classify.wgsl `cs_auto_blocks` lists those whose footprint is not bare), numbered row by
// row: block row · blocks a row + block column.

// Blocks a row of the image.
fn blocks_per_row() -> u32 {
    return (u32(frame.view.x) + SUPERSAMPLE_GROUP_SIDE - 1u) / SUPERSAMPLE_GROUP_SIDE;
}

// The pixel at `local` in block `block` (it may lie past the image's right or bottom edge).
fn block_pixel(block: u32, local: vec2<u32>) -> vec2<u32> {
    let per_row = blocks_per_row();
    return vec2<u32>(block % per_row, block / per_row) * SUPERSAMPLE_GROUP_SIDE + local;
}
