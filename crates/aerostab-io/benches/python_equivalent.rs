//! The Rust work of one `aerostab.simulate(config)` call from Python, without
//! Python: what `crates/aerostab-py/src/simulate.rs` does per call, so that
//! `benches/python_overhead.py` can subtract it from the Python call's time.
//!
//! A `Config` is parsed and resolved once, when it is made; per call the
//! binding copies the parsed configuration (kept for located messages) and
//! its aerostat and run, builds the model, simulates with metrics and
//! samples, and copies the samples into the 18 columns of `timeseries.csv`
//! (which become numpy arrays). What is left out here is the conversion to
//! Python: the numpy arrays, the run's summary and its `pythonize`, the
//! dicts and the `SimulationResult`. That, and the call itself, is the
//! overhead the Python script reports.
//!
//! - `simulate_from_config/paper_100s`: the `paper` preset as it is (100 s).
//! - `simulate_from_config/paper_1s`: with `run.duration_s=1.0`, as
//!   `preset("paper").with_values({"run.duration_s": 1.0})` passes it.
//! - `simulate_from_config/config_check`: what making that `Config` costs
//!   (`with_values` loads and resolves it), and
//!   `simulate_from_config/config_load` its first half (TOML and `--set`).

use std::hint::black_box;

use aerostab::simulation::{Simulation, simulate_model};
use aerostab::{Aerostat, Model, RunSpec};
use aerostab_io::output::{TIMESERIES_HEADER, sample_values};
use aerostab_io::{LoadedConfig, load, preset};
use criterion::{Criterion, criterion_group, criterion_main};

/// The preset's name as `aerostab.preset("paper")` gives it.
const NAME: &str = "preset paper";

/// A `Config` as the binding keeps it: parsed, and its aerostat and run.
fn config(text: &str, sets: &[String]) -> (LoadedConfig, (Aerostat, RunSpec)) {
    let loaded = load(NAME, text, sets).expect("the configuration loads");
    let inputs = loaded.inputs().expect("the configuration resolves");
    (loaded, inputs)
}

/// One `aerostab.simulate(config)`, the Rust part: copies, model, run, columns.
fn simulate_from_config(
    config: &(LoadedConfig, (Aerostat, RunSpec)),
) -> (LoadedConfig, Simulation, Vec<Vec<f64>>) {
    let loaded = config.0.clone();
    let (aerostat, run) = config.1.clone();
    let model = Model::new(&aerostat, run.pitch_rad).expect("the model builds");
    let sim = simulate_model(&model, &run).expect("the run succeeds");
    let n = sim.samples.len();
    let mut columns = vec![Vec::with_capacity(n); TIMESERIES_HEADER.len()];
    for s in &sim.samples {
        for (c, v) in columns.iter_mut().zip(sample_values(s)) {
            c.push(v);
        }
    }
    (loaded, sim, columns)
}

fn python_equivalent(c: &mut Criterion) {
    let text = preset::text("paper").expect("the paper preset exists");
    let none: Vec<String> = Vec::new();
    let short = vec!["run.duration_s=1.0".to_owned()];
    let (whole, brief) = (config(&text, &none), config(&text, &short));
    // The same run as Python's: 2001 samples over 100 s, 21 over 1 s.
    assert_eq!(simulate_from_config(&whole).2[0].len(), 2001);
    assert_eq!(simulate_from_config(&brief).2[0].len(), 21);

    let mut group = c.benchmark_group("simulate_from_config");
    group.bench_function("paper_100s", |b| {
        b.iter(|| black_box(simulate_from_config(black_box(&whole))))
    });
    group.bench_function("paper_1s", |b| {
        b.iter(|| black_box(simulate_from_config(black_box(&brief))))
    });
    group.bench_function("config_check", |b| {
        b.iter(|| {
            let loaded = load(NAME, black_box(&text), black_box(&short)).unwrap();
            black_box(loaded.inputs().unwrap())
        })
    });
    group.bench_function("config_load", |b| {
        b.iter(|| black_box(load(NAME, black_box(&text), black_box(&short)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, python_equivalent);
criterion_main!(benches);
