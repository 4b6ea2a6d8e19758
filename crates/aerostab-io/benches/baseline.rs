//! One baseline simulation of the `paper` preset (β0 = 45°, 10 m/s, 100 s,
//! Dormand–Prince at rtol 1e-9): model build, integration, metrics and
//! sampled output, as `aerostab simulate` does it — and its parts, down to
//! one evaluation of the right-hand side.

use std::hint::black_box;

use aerostab::Model;
use aerostab::integrator::Method;
use aerostab::simulation::simulate_model;
use aerostab_io::{load, preset};
use criterion::{Criterion, criterion_group, criterion_main};

fn baseline(c: &mut Criterion) {
    let (aerostat, run) = load("preset paper", preset::PAPER, &[])
        .and_then(|l| l.inputs())
        .expect("the preset is valid");
    c.bench_function("baseline simulation (paper preset, 100 s)", |b| {
        b.iter(|| {
            let model = Model::new(black_box(&aerostat), run.pitch_rad).unwrap();
            black_box(simulate_model(&model, &run).unwrap())
        })
    });
    let mut rk4 = run.clone();
    rk4.method = Method::Rk4 { step_s: 0.01 };
    c.bench_function("baseline simulation, RK4 h = 0.01 s", |b| {
        b.iter(|| {
            let model = Model::new(black_box(&aerostat), run.pitch_rad).unwrap();
            black_box(simulate_model(&model, &rk4).unwrap())
        })
    });
    let model = Model::new(&aerostat, run.pitch_rad).unwrap();
    let y = [0.5, -0.01, 0.02, 0.003];
    c.bench_function("Model::evaluate, one right-hand side", |b| {
        b.iter(|| {
            black_box(
                model
                    .evaluate(black_box(12.5), black_box(&y), &run.wind)
                    .derivative,
            )
        })
    });
    c.bench_function("model build and derived quantities", |b| {
        b.iter(|| black_box(Model::new(black_box(&aerostat), run.pitch_rad).unwrap()))
    });
}

criterion_group!(benches, baseline);
criterion_main!(benches);
