//! The CPU cost of re-rendering a baked surface when only the camera changes (issue 4): what
//! `Renderer.render` does before the GPU starts — parse and validate the view JSON (the scene
//! without its surface: camera, lights, settings) and build the frame uniform. Nothing is baked
//! or uploaded again; the surface size does not matter. The GPU part is measured by
//! `benches/frame.py` (`python_overhead_ms` there is the whole Python call minus GPU time).

use criterion::{Criterion, criterion_group, criterion_main};
use groovers_core::scene::parse_view_json;
use groovers_gpu::uniforms::FrameUniform;

fn view_json(angle: f64) -> String {
    let (s, c) = angle.sin_cos();
    format!(
        r#"{{"groovers_scene": 1,
            "camera": {{"eye": [{}, {}, 0.8], "target": [0.5, 0.5, 0.0], "up": [0, 0, 1],
                        "projection": "perspective", "fov_y_deg": 40}},
            "lights": [{{"type": "directional", "to_light": [0.3, -0.4, 0.85]}},
                       {{"type": "point", "position": [0.2, 0.2, 1.0], "intensity": 0.5}}],
            "ambient": [0.1, 0.1, 0.1], "background": [0, 0, 0, 1],
            "render": {{"width": 1024, "height": 1024, "shadows": true, "antialias": "none"}}}}"#,
        0.5 + 0.8 * c,
        0.5 + 0.8 * s
    )
}

fn rerender_cpu(c: &mut Criterion) {
    let views: Vec<String> = (0..64).map(|i| view_json(i as f64 * 0.1)).collect();
    let mut i = 0;
    c.bench_function("rerender/view_parse_and_uniform", |b| {
        b.iter(|| {
            i = (i + 1) % views.len();
            let view = parse_view_json(&views[i]).expect("valid view");
            FrameUniform::new(&view, glam::DVec2::ONE, 1024, 1024, 0.05, 0)
        })
    });
}

criterion_group!(benches, rerender_cpu);
criterion_main!(benches);
