//! Bake throughput (issues 2 and 4): segments per second for 1k, 10k, 100k and 1M random
//! segments (1k and 10k on the unit square, 100k and 1M on squares of side √10 and 10, so that
//! all but the first are equally dense); and
//! the bake time of a brick wall of 10,000 bricks (issue 3: every vertical joint ends in two
//! T-junctions).
//!
//! `cargo bench -p groovers-benches --bench bake`; Criterion reports elements/s.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use groovers_benches::{brick_wall, random_scratches_on, side_for};
use groovers_core::BakedSurface;
use groovers_core::scene::Mesh;

fn bake_throughput(c: &mut Criterion) {
    let mut group = c.benchmark_group("bake");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        // Past 10k the square grows so the density (and so the cell lists) stays the 10k case's.
        let side = side_for(n);
        let mesh = Mesh::Plane {
            size: glam::DVec2::splat(side),
        };
        let surface = random_scratches_on(n, 42, side);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &surface, |b, s| {
            b.iter(|| BakedSurface::bake(s, &mesh).expect("bakes"))
        });
    }
    group.finish();
}

fn bake_brick_wall(c: &mut Criterion) {
    let mesh = Mesh::Plane {
        size: glam::DVec2::ONE,
    };
    let wall = brick_wall(100, 100);
    let mut group = c.benchmark_group("bake_brick_wall");
    group.sample_size(10);
    group.throughput(Throughput::Elements(10_000));
    group.bench_function("10000_bricks", |b| {
        b.iter(|| BakedSurface::bake(&wall, &mesh).expect("bakes"))
    });
    group.finish();
}

criterion_group!(benches, bake_throughput, bake_brick_wall);
criterion_main!(benches);
