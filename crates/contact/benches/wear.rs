//! Criterion benchmarks of the wear kernels: `cargo bench -p railwear-contact --bench wear`.

use criterion::{criterion_group, criterion_main, Criterion};
use railwear_contact::wear::{
    patch_wear, wear_accumulate, JendelMap, PatchSample, PatchShape, ProfileGrid, ShapeSamples,
    WearLaw, WearSamples, WearSettings, SHAPE_NODES, WHEEL_HARDNESS,
};
use railwear_contact::{Grid, TractionBound};
use std::hint::black_box;

fn settings(law: WearLaw) -> WearSettings {
    WearSettings {
        law,
        hardness: WHEEL_HARDNESS,
        mu: 0.3,
        shear_modulus: 8.2e10,
        poisson: 0.28,
        bound: TractionBound::Parabolic,
        grid: Grid { nx: 20, ny: 20 },
        slip_model: railwear_contact::wear::SlipModel::Carter,
    }
}

fn bench(c: &mut Criterion) {
    // A tread contact at 300 km/h: 6 x 4 mm ellipse, 70 kN, partial slip with spin.
    let sample = PatchSample {
        a: 6e-3,
        b: 4e-3,
        normal_force: 7e4,
        xi: 5e-4,
        eta: -3e-4,
        phi: 0.2,
        speed: 83.3,
    };
    let archard = settings(WearLaw::Archard(JendelMap::paper()));
    c.bench_function("patch wear 20x20 (Archard, Jendel map)", |b| {
        b.iter(|| patch_wear(black_box(&sample), &archard))
    });
    let n = 100_000;
    let wave = |k: usize, m: usize, lo: f64, hi: f64| lo + (hi - lo) * (k % m) as f64 / m as f64;
    let nf: Vec<f64> = (0..n)
        .map(|k| {
            if k % 10 == 0 {
                0.0
            } else {
                wave(k, 101, 5e4, 9e4)
            }
        })
        .collect();
    let a: Vec<f64> = (0..n).map(|k| wave(k, 97, 4e-3, 8e-3)).collect();
    let bb: Vec<f64> = (0..n).map(|k| wave(k, 89, 3e-3, 7e-3)).collect();
    let xi: Vec<f64> = (0..n).map(|k| wave(k, 83, -2e-3, 2e-3)).collect();
    let eta: Vec<f64> = (0..n).map(|k| wave(k, 79, -1e-3, 1e-3)).collect();
    let phi: Vec<f64> = (0..n).map(|k| wave(k, 73, -0.5, 0.5)).collect();
    let pos: Vec<f64> = (0..n).map(|k| wave(k, 71, -1e-2, 1e-2)).collect();
    let v = vec![83.3; n];
    let r = vec![0.43; n];
    let dt = vec![2e-3; n];
    let sign = vec![1.0; n];
    let samples = WearSamples {
        normal_force: &nf,
        a: &a,
        b: &bb,
        xi: &xi,
        eta: &eta,
        phi: &phi,
        speed: &v,
        position: &pos,
        radius: &r,
        duration: &dt,
        lateral_sign: &sign,
        shapes: None,
    };
    let grid = ProfileGrid {
        s0: -0.03,
        ds: 2.5e-4,
        n: 241,
    };
    let mut group = c.benchmark_group("wear accumulate");
    group.sample_size(10);
    group.bench_function("100,000 samples, 20x20, Archard", |b| {
        b.iter(|| wear_accumulate(black_box(&samples), &archard, &grid))
    });
    let tgamma = settings(WearLaw::TGamma);
    group.bench_function("100,000 samples, 20x20, T-gamma", |b| {
        b.iter(|| wear_accumulate(black_box(&samples), &tgamma, &grid))
    });
    // The same samples on non-elliptic patches: eight shapes (a tread patch with a
    // second hump, widths 9 to 16 mm) cycled through.
    let shapes: Vec<PatchShape> = (0..8)
        .map(|m| {
            let mut sh = PatchShape {
                load: 7e4,
                lo: -4e-3 - 5e-4 * m as f64,
                hi: 5e-3 + 5e-4 * m as f64,
                area: 9e-5,
                ..PatchShape::default()
            };
            for k in 1..SHAPE_NODES - 1 {
                let t = k as f64 / (SHAPE_NODES - 1) as f64;
                let bump = ((std::f64::consts::PI * t).sin() * (1.0 + 0.5 * (5.0 * t).sin())).abs();
                sh.half_length[k] = 6e-3 * bump.sqrt();
                sh.pressure[k] = 1.1e9 * bump.sqrt();
            }
            sh
        })
        .collect();
    let index: Vec<i64> = (0..n).map(|k| (k % 8) as i64).collect();
    let on_shapes = WearSamples {
        shapes: Some(ShapeSamples {
            table: &shapes,
            index: &index,
        }),
        ..samples
    };
    group.bench_function(
        "100,000 samples on non-Hertzian patches, 20x20, Archard",
        |b| b.iter(|| wear_accumulate(black_box(&on_shapes), &archard, &grid)),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
