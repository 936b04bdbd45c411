// accumulate.wgsl — how the sampling passes (supersample_pass.wgsl, auto_pass.wgsl,
// lines_pass.wgsl) add one sample that hit into its pixel's accumulator: its clamped linear
// colour in fixed point (ACCUMULATOR_ONE) and one more hit. The pass that includes this declares `accumulator`, an
// array<atomic<u32>> of four words a pixel (three colour sums, the hit count), which the
// resolve passes read back (`resolve_samples`, samples.wgsl).

fn accumulate(index: u32, color: vec3<f32>) {
    let c = clamp(color, vec3<f32>(0.0), vec3<f32>(1.0));
    let fixed = vec3<u32>(round(c * f32(ACCUMULATOR_ONE)));
    atomicAdd(&accumulator[4u * index], fixed.x);
    atomicAdd(&accumulator[4u * index + 1u], fixed.y);
    atomicAdd(&accumulator[4u * index + 2u], fixed.z);
    atomicAdd(&accumulator[4u * index + 3u], 1u);
}

// A line-sampled pixel's strip (lines_pass.wgsl): its ray's clamped linear colour times the
// strip's share of the pixel, in fixed point. The strips' shares sum to one, so the sums are
// the pixel's mean; auto_classify.wgsl marked the pixel (AUTO_LINE) and counts no hits.
fn accumulate_weighted(index: u32, color: vec3<f32>, weight: f32) {
    let c = clamp(color, vec3<f32>(0.0), vec3<f32>(1.0)) * weight;
    let fixed = vec3<u32>(round(c * f32(ACCUMULATOR_ONE)));
    atomicAdd(&accumulator[4u * index], fixed.x);
    atomicAdd(&accumulator[4u * index + 1u], fixed.y);
    atomicAdd(&accumulator[4u * index + 2u], fixed.z);
}
