//! Planning time of kinodynamic RRT* (criterion): 5 000 iterations of the bicycle among the 20
//! obstacles of `examples/mobile/forest.toml`, and 3 000 around the circle and the wall.
//!
//! cargo bench --bench plan

use criterion::{criterion_group, criterion_main, Criterion};
use denavit::mobile::plan::file::load_obstacles;
use denavit::mobile::plan::{plan, Problem, Vehicle};
use std::hint::black_box;
use std::time::Duration;

fn problem(file: &str, goal: [f64; 4], iterations: usize) -> Problem {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let f = load_obstacles(&root.join(file), "bicycle").expect("bundled obstacles");
    Problem::new(
        Vehicle::Bicycle { l: 1.0 },
        [0.0, 0.0, 0.0, 1.0],
        goal,
        f,
        iterations,
        1,
    )
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    let forest = problem("examples/mobile/forest.toml", [20.0, 10.0, 0.0, 1.0], 5000);
    assert_eq!(forest.world.obstacles.len(), 20);
    g.bench_function("forest_20_obstacles_5000_iterations", |b| {
        b.iter(|| black_box(plan(black_box(&forest)).unwrap().found))
    });
    let wall = problem(
        "examples/mobile/circle_and_wall.toml",
        [10.0, 0.0, 0.0, 1.0],
        3000,
    );
    g.bench_function("circle_and_wall_3000_iterations", |b| {
        b.iter(|| black_box(plan(black_box(&wall)).unwrap().found))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
