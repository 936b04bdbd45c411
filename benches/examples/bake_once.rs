//! Timed bakes of the bake bench's workloads, for profiling and for comparing builds in one
//! sitting: `cargo run --release -p groovers-benches --example bake_once -- [WORKLOAD] [REPEATS]`,
//! where WORKLOAD is a number of random scratches (default 1000000) or `bricks` (the bench's
//! wall of 10,000 bricks). Prints one line a bake.

use groovers_benches::{brick_wall, random_scratches_on, side_for};
use groovers_core::BakedSurface;
use groovers_core::scene::{Mesh, Surface};
use std::time::Instant;

fn main() {
    let workload = std::env::args().nth(1).unwrap_or_else(|| "1000000".into());
    let repeats: usize = std::env::args()
        .nth(2)
        .map(|a| a.parse().expect("REPEATS is a number"))
        .unwrap_or(1);
    let (surface, side): (Surface, f64) = if workload == "bricks" {
        (brick_wall(100, 100), 1.0)
    } else {
        let n: usize = workload
            .parse()
            .expect("WORKLOAD is a number of segments or `bricks`");
        let side = side_for(n);
        (random_scratches_on(n, 42, side), side)
    };
    let mesh = Mesh::Plane {
        size: glam::DVec2::splat(side),
    };
    for _ in 0..repeats {
        let started = Instant::now();
        let baked = BakedSurface::bake(&surface, &mesh).expect("bakes");
        let s = started.elapsed().as_secs_f64();
        let n = baked.stats.segments;
        println!(
            "{workload}: {n} segments in {s:.4} s ({:.0} k/s), {} non-empty cells",
            n as f64 / s / 1e3,
            baked.stats.nonempty_cells
        );
    }
}
