//! One bake of n random scratches (the bake bench's workload), timed, for profiling:
//! `cargo run --release -p groovers-benches --example bake_once -- 1000000`.

use groovers_benches::{random_scratches_on, side_for};
use groovers_core::BakedSurface;
use groovers_core::scene::Mesh;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("a number of segments"))
        .unwrap_or(1_000_000);
    let repeats: usize = std::env::args()
        .nth(2)
        .map(|a| a.parse().expect("a number of repeats"))
        .unwrap_or(1);
    let side = side_for(n);
    let mesh = Mesh::Plane {
        size: glam::DVec2::splat(side),
    };
    let surface = random_scratches_on(n, 42, side);
    for _ in 0..repeats {
        let started = Instant::now();
        let baked = BakedSurface::bake(&surface, &mesh).expect("bakes");
        let s = started.elapsed().as_secs_f64();
        println!(
            "{n} segments: {s:.3} s ({:.0} k/s), {} non-empty cells",
            n as f64 / s / 1e3,
            baked.stats.nonempty_cells
        );
    }
}
