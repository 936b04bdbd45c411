// queued.wgsl — what the passes over a queue of pixels share (trace_pass.wgsl, auto_pass.wgsl):
// the queue an earlier pass filled (first_pass.wgsl, auto_classify.wgsl) and which queued pixel
// an invocation takes. The dispatch grid is rows of queue_info[1] invocations, sized from the
// queue's length by prepare.wgsl and rounded up, so the last row's tail takes no pixel.

@group(1) @binding(0) var<storage, read> queue: array<u32>;
// [0]: queued pixels; [1]: invocations per row of the dispatch grid (prepare.wgsl).
@group(1) @binding(1) var<storage, read> queue_info: array<u32>;

// A queued pixel: its index in the image (row-major) and its coordinates; `taken` is false for
// an invocation past the queue's end.
struct Queued {
    taken: bool,
    index: u32,
    pixel: vec2<u32>,
};

// The pixel of invocation `id`'s slot in the queue.
fn queued_pixel(id: vec3<u32>) -> Queued {
    let slot = id.y * queue_info[1] + id.x;
    if (slot >= queue_info[0]) {
        return Queued(false, 0u, vec2<u32>(0u));
    }
    let index = queue[slot];
    let width = u32(frame.view.x);
    return Queued(true, index, vec2<u32>(index % width, index / width));
}
