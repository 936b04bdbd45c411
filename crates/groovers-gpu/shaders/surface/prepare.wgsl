// prepare.wgsl — between the two passes: the trace pass's dispatch size from the queue's length
// (one invocation a queued pixel, in rows of at most MAX_GROUPS_X groups); and the same for the
// "auto" sample pass, with one z slice a sample (auto_pass.wgsl). `cs_prepare` also sizes the
// "auto" line pass, one invocation a queued strip (lines_pass.wgsl), and `cs_prepare_blocks`
// the "auto" passes of one workgroup a listed block of pixels (auto_classify.wgsl).

@group(0) @binding(0) var<storage, read_write> queue_info: array<u32>;
// The indirect dispatch arguments: groups in x, y, z.
@group(0) @binding(1) var<storage, read_write> dispatch: array<u32>;

// The dispatch of one invocation a queued pixel in x and y, and `slices` in z.
fn size_dispatch(slices: u32) {
    let count = queue_info[0];
    let groups = (count + TRACE_GROUP_SIZE - 1u) / TRACE_GROUP_SIZE;
    let x = min(groups, MAX_GROUPS_X);
    let y = select(0u, (groups + x - 1u) / max(x, 1u), groups > 0u);
    dispatch[0] = x;
    dispatch[1] = y;
    dispatch[2] = slices;
    queue_info[1] = x * TRACE_GROUP_SIZE;
}

@compute @workgroup_size(1)
fn cs_prepare() {
    size_dispatch(1u);
}

@compute @workgroup_size(1)
fn cs_prepare_auto() {
    size_dispatch(AUTO_SAMPLES);
}

// One workgroup a listed block, in rows of at most MAX_GROUPS_X; [1] the workgroups a row.
@compute @workgroup_size(1)
fn cs_prepare_blocks() {
    let count = queue_info[0];
    let x = min(count, MAX_GROUPS_X);
    dispatch[0] = x;
    dispatch[1] = select(0u, (count + x - 1u) / max(x, 1u), count > 0u);
    dispatch[2] = 1u;
    queue_info[1] = x;
}
