//! Criterion benchmarks of the contact kernels: `cargo bench -p railwear-contact`.

use criterion::{criterion_group, criterion_main, Criterion};
use railwear_contact::{
    fastsim, fastsim_batch, hertz, ContactBatch, CreepTable, Elastic, FastsimInput, Grid,
    TractionBound,
};
use std::hint::black_box;

fn input() -> FastsimInput {
    // A tread contact at 300 km/h: 6 x 4 mm ellipse, 70 kN, partial slip with spin.
    FastsimInput {
        a: 6e-3,
        b: 4e-3,
        normal_force: 7e4,
        xi: 5e-4,
        eta: -3e-4,
        phi: 0.2,
        mu: 0.35,
        shear_modulus: 8.2e10,
        poisson: 0.28,
        bound: TractionBound::Parabolic,
    }
}

fn bench(c: &mut Criterion) {
    let grid = Grid { nx: 20, ny: 20 };
    let inp = input();
    c.bench_function("fastsim 20x20", |b| {
        b.iter(|| fastsim(black_box(&inp), grid))
    });
    let el = Elastic::default();
    c.bench_function("hertz (elliptic integrals)", |b| {
        b.iter(|| hertz(black_box(1.16), black_box(8.0), black_box(7e4), &el))
    });
    let table = CreepTable::global();
    c.bench_function("creep table lookup", |b| {
        b.iter(|| {
            table.creep_forces(
                6e-3,
                4e-3,
                7e4,
                black_box([5e-4, -3e-4, 0.2]),
                0.35,
                8.2e10,
                0.28,
            )
        })
    });
    let n = 100_000;
    let a: Vec<f64> = (0..n)
        .map(|k| 4e-3 + 4e-3 * (k % 97) as f64 / 97.0)
        .collect();
    let bb = vec![5e-3; n];
    let nf = vec![7e4; n];
    let xi: Vec<f64> = (0..n)
        .map(|k| 2e-3 * ((k % 89) as f64 / 89.0 - 0.5))
        .collect();
    let eta: Vec<f64> = (0..n)
        .map(|k| 1e-3 * ((k % 83) as f64 / 83.0 - 0.5))
        .collect();
    let phi = vec![0.1; n];
    let mu = vec![0.35; n];
    let batch = ContactBatch {
        a: &a,
        b: &bb,
        normal_force: &nf,
        xi: &xi,
        eta: &eta,
        phi: &phi,
        mu: &mu,
    };
    let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut g = c.benchmark_group("batch");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.bench_function("fastsim_batch 100k contacts 20x20", |b| {
        b.iter(|| {
            fastsim_batch(
                &batch,
                8.2e10,
                0.28,
                TractionBound::Parabolic,
                grid,
                &mut fx,
                &mut fy,
                &mut mz,
            )
        })
    });
    g.finish();
}

/// A tread-like Hertzian overlap (A 1.09, B 1.67 1/m at 70 kN's approach), 400 samples.
fn hertzian_overlap() -> (f64, f64, Vec<f64>, Vec<f64>) {
    let (a_curv, b_curv) = (1.087, 1.667);
    let approach = railwear_contact::HertzShape::new(a_curv, b_curv, &Elastic::default())
        .map(|s| s.approach_coef * 7e4_f64.powf(2.0 / 3.0))
        .unwrap_or(1e-4);
    let half = 1.5 * (approach / b_curv).sqrt();
    let n = 400;
    let ds = 2.0 * half / (n - 1) as f64;
    let depth = (0..n)
        .map(|k| {
            let s = -half + k as f64 * ds;
            approach - b_curv * s * s
        })
        .collect();
    (-half, ds, depth, vec![a_curv; n])
}

fn bench_nonhertz(c: &mut Criterion) {
    use railwear_contact::nonhertz::{
        normal_patch, patch_creep_forces, Interpenetration, PatchRolling,
    };
    let (s0, ds, depth, curvature) = hertzian_overlap();
    let region = Interpenetration {
        s0,
        ds,
        depth: &depth,
        curvature: &curvature,
    };
    let el = Elastic::default();
    c.bench_function("non-Hertzian normal patch (400 samples)", |b| {
        b.iter(|| normal_patch(black_box(&region), &el))
    });
    let Ok(patches) = normal_patch(&region, &el) else {
        return;
    };
    let Some(patch) = patches.first() else {
        return;
    };
    let rolling = PatchRolling {
        xi: 5e-4,
        eta: -3e-4,
        phi: 0.2,
        mu: 0.35,
        shear_modulus: 8.2e10,
        poisson: 0.28,
    };
    c.bench_function("non-Hertzian FASTSIM by strips (40 cells)", |b| {
        b.iter(|| patch_creep_forces(black_box(patch), &rolling, 40))
    });
}

criterion_group!(benches, bench, bench_nonhertz);
criterion_main!(benches);
