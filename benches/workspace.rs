//! Criterion benches of the grid search and the global reduction (points per second as
//! throughput), and of the scalar kinematics per call.
//!
//! Grids: "n × n" means n² nodes spread over the design's rectangle x_P ∈ [0, L1],
//! y_P ∈ [0, L2] with one step (a `Grid` has a single step), so 1000 × 1000 is 1396 × 717 nodes
//! and 4000 × 4000 is 5584 × 2865 nodes on the prototype; `benches/compare.py` uses the same grids.

use _core::batch::{self, Columns};
use _core::cancel::NEVER;
use _core::kinematics::{solve_fk, solve_ik, AssemblyMode};
use _core::workspace::{all_fields, global_indices, search};
use _core::{Design, Grid, Norm, Path};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

/// About n² nodes over [0, L1] × [0, L2] with one step.
fn bench_grid(d: &Design, n: usize) -> Grid {
    let step = (d.l1 * d.l2).sqrt() / n as f64;
    Grid::new([0.0, d.l1], [0.0, d.l2], step, [0.0, 0.0]).expect("a valid grid")
}

fn bench_search(c: &mut Criterion) {
    let d = Design::paper();
    let mut group = c.benchmark_group("search");
    for n in [1000usize, 4000] {
        let g = bench_grid(&d, n);
        group.throughput(Throughput::Elements(g.len()));
        if n > 1000 {
            group.sample_size(10).measurement_time(Duration::from_secs(8)).warm_up_time(Duration::from_secs(1));
        } else {
            group.sample_size(10).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
        }
        for (name, path) in [("rows", Path::Rows), ("nodes", Path::Nodes)] {
            group.bench_with_input(BenchmarkId::new(name, format!("{n}x{n}")), &g, |b, g| {
                b.iter(|| black_box(search(&d, g, &all_fields(), Norm::Spectral, path, &NEVER)))
            });
        }
        // The compared workload of benches/compare.py: LCI, LECI, LEC(Tx), LEC(Ty).
        group.bench_with_input(BenchmarkId::new("rows-4-fields", format!("{n}x{n}")), &g, |b, g| {
            b.iter(|| black_box(search(&d, g, &[4, 5, 6, 7], Norm::Spectral, Path::Rows, &NEVER)))
        });
    }
    group.finish();
}

fn bench_global(c: &mut Criterion) {
    let d = Design::paper();
    let mut group = c.benchmark_group("global_indices");
    group.sample_size(10).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    // The row path streams: its cost grows with the rows, so a 10⁶ × 10⁶-node grid is cheap.
    for n in [4000usize, 100_000, 1_000_000] {
        let g = bench_grid(&d, n);
        group.throughput(Throughput::Elements(g.len()));
        group.bench_with_input(BenchmarkId::new("rows", format!("{n}x{n}")), &g, |b, g| {
            b.iter(|| black_box(global_indices(&d, g, Norm::Spectral, Path::Rows, &NEVER)))
        });
    }
    // The per-node oracle, for a per-point figure without the row structure.
    let g = bench_grid(&d, 4000);
    group.throughput(Throughput::Elements(g.len()));
    group.bench_with_input(BenchmarkId::new("nodes", "4000x4000"), &g, |b, g| {
        b.iter(|| black_box(global_indices(&d, g, Norm::Spectral, Path::Nodes, &NEVER)))
    });
    group.finish();
}

fn bench_batch(c: &mut Criterion) {
    // 10⁶ points of x_P ∈ [0, L1], y_P ∈ [0, L2] into warm output columns (compute and the writes
    // of 36 bytes a point; the fresh-page cost of new NumPy arrays is measured by compare.py).
    let d = Design::paper();
    let n = 1_000_000usize;
    let side = 1000;
    let pts: Vec<f64> =
        (0..n).flat_map(|k| [d.l1 * (k % side) as f64 / side as f64, d.l2 * (k / side) as f64 / side as f64]).collect();
    let mut v = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut r = vec![0u32; n];
    let mut group = c.benchmark_group("batch");
    group.sample_size(20).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("ik/1e6", |b| {
        b.iter(|| {
            let [x, y, t1, t2] = &mut v;
            batch::ik(&d, &pts, true, Columns { values: [x, y, t1, t2], reason: &mut r }, true, &NEVER)
        })
    });
    let joints: Vec<f64> =
        (0..n).flat_map(|k| [60.0 + 0.1 * (k % 300) as f64, 150.0 + 0.05 * (k % 200) as f64]).collect();
    group.bench_function("fk/1e6", |b| {
        b.iter(|| {
            let [x, y, t1, t2] = &mut v;
            batch::fk(
                &d,
                &joints,
                AssemblyMode::Up,
                true,
                Columns { values: [x, y, t1, t2], reason: &mut r },
                true,
                &NEVER,
            )
        })
    });
    group.finish();
}

fn bench_scalar(c: &mut Criterion) {
    let d = Design::paper();
    let mut group = c.benchmark_group("scalar");
    group.throughput(Throughput::Elements(1));
    group.bench_function("ik", |b| b.iter(|| solve_ik(&d, black_box(110.0), black_box(90.0))));
    let (q, _) = solve_ik(&d, 110.0, 90.0);
    group.bench_function("fk", |b| b.iter(|| solve_fk(&d, black_box(q.x_a5), black_box(q.x_b5), AssemblyMode::Up)));
    group.finish();
}

criterion_group!(benches, bench_search, bench_global, bench_batch, bench_scalar);
criterion_main!(benches);
