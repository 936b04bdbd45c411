// prepare.wgsl — between the two passes: the trace pass's dispatch size from the queue's length
// (one invocation a queued pixel, in rows of at most MAX_GROUPS_X groups).

@group(0) @binding(0) var<storage, read_write> queue_info: array<u32>;
// The indirect dispatch arguments: groups in x, y, z.
@group(0) @binding(1) var<storage, read_write> dispatch: array<u32>;

@compute @workgroup_size(1)
fn cs_prepare() {
    let count = queue_info[0];
    let groups = (count + TRACE_GROUP_SIZE - 1u) / TRACE_GROUP_SIZE;
    let x = min(groups, MAX_GROUPS_X);
    let y = select(0u, (groups + x - 1u) / max(x, 1u), groups > 0u);
    dispatch[0] = x;
    dispatch[1] = y;
    dispatch[2] = 1u;
    queue_info[1] = x * TRACE_GROUP_SIZE;
}
