//! The Dormand–Prince stepper written out in `aerostab::integrator` against
//! the `differential-equations` crate's, on every model the tests use: the
//! same steps to the same states and the same metrics, bit for bit, with
//! one evaluation fewer where the first step is estimated (the crate
//! evaluates the start twice there).

use aerostab::Model;
use aerostab::integrator::{Integration, Method, Stepper, integrate_with};
use aerostab::metrics::measure;
use aerostab::simulation::{Rhs, RunSpec, SimulatedResponse};
use aerostab::test_models::{linear_yaw, run, with_fins};
use aerostab_io::{load, preset};

fn integrate(stepper: Stepper, model: &Model, run: &RunSpec) -> Integration {
    let y0 = [
        run.beta0_rad + run.wind.at(0.0).heading_rad,
        run.yaw_rate0_rad_s,
        run.phi0_rad,
        run.roll_rate0_rad_s,
    ];
    let rhs = Rhs {
        model,
        wind: &run.wind,
    };
    integrate_with(
        stepper,
        &rhs,
        (0.0, y0),
        run.duration_s,
        run.method,
        &mut |_, _| None,
    )
    .expect("the run integrates")
}

/// Compares the two steppers on one case; returns the steps taken.
fn compare(name: &str, model: &Model, run: &RunSpec) -> usize {
    let written = integrate(Stepper::Written, model, run);
    let reference = integrate(Stepper::Crate, model, run);
    let (a, b) = (&written.trajectory, &reference.trajectory);
    assert_eq!(a.stats.accepted_steps, b.stats.accepted_steps, "{name}");
    assert_eq!(a.stats.rejected_steps, b.stats.rejected_steps, "{name}");
    // The crate's first-step estimate evaluates the start once more (the
    // written stepper takes that derivative from the check of the start).
    let estimated = matches!(
        run.method,
        Method::DormandPrince {
            initial_step_s: None,
            ..
        }
    );
    assert_eq!(
        b.stats.rhs_evaluations - a.stats.rhs_evaluations,
        usize::from(estimated),
        "{name}"
    );
    let (grid_a, grid_b) = (a.scan_grid(), b.scan_grid());
    assert_eq!(grid_a.len(), grid_b.len());
    for (&ta, &tb) in grid_a.iter().zip(&grid_b) {
        assert_eq!(ta.to_bits(), tb.to_bits(), "{name}: t {ta} vs {tb}");
        let (ya, yb) = (a.at(ta), b.at(tb));
        assert_eq!(
            ya.map(f64::to_bits),
            yb.map(f64::to_bits),
            "{name} at {ta} s"
        );
    }
    let metrics = |trajectory| {
        measure(
            &SimulatedResponse {
                model,
                wind: &run.wind,
                trajectory,
            },
            &run.metrics,
        )
    };
    let (ma, mb) = (metrics(a), metrics(b));
    for (metric, (x, y)) in aerostab::metrics::Metrics::NAMES
        .iter()
        .zip(ma.values().into_iter().zip(mb.values()))
    {
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "{name}: {metric}");
    }
    a.stats.accepted_steps
}

#[test]
fn the_written_stepper_takes_the_crates_steps_on_the_presets() {
    for name in preset::NAMES {
        let text = preset::text(name).unwrap();
        for beta0 in ["10", "45", "60"] {
            let sets = [format!("run.beta0_deg={beta0}")];
            let (aerostat, run) = load(name, &text, &sets).unwrap().inputs().unwrap();
            let model = Model::new(&aerostat, run.pitch_rad).unwrap();
            let steps = compare(&format!("{name} at β0 = {beta0}°"), &model, &run);
            assert!(steps > 100, "{name}: {steps} steps");
        }
    }
}

#[test]
fn the_written_stepper_takes_the_crates_steps_on_the_test_models() {
    // The damped linear yaw (under-, critically and over-damped), with fins,
    // the free roll pendulum (no wind), and a largest step and a given
    // first step.
    let beta0 = 30f64.to_radians();
    for (cn, cd) in [(-0.05, -0.02), (-0.05, -0.3), (-0.01, -0.6)] {
        for fins in [false, true] {
            let mut aerostat = linear_yaw(cn, cd);
            if fins {
                aerostat = with_fins(aerostat);
            }
            let model = Model::new(&aerostat, 0.0).unwrap();
            let name = format!("linear yaw {cn} {cd}, fins {fins}");
            compare(&name, &model, &run(10.0, beta0, 60.0));
            let mut pendulum = run(0.0, 0.0, 60.0);
            pendulum.phi0_rad = 5f64.to_radians();
            compare(&format!("{name}, pendulum"), &model, &pendulum);
        }
    }
    let model = Model::new(&with_fins(linear_yaw(-0.05, -0.1)), 0.0).unwrap();
    let mut limited = run(10.0, beta0, 60.0);
    limited.method = Method::DormandPrince {
        rtol: 1e-8,
        atol: 1e-10,
        max_step_s: Some(0.05),
        initial_step_s: Some(0.01),
    };
    assert!(compare("largest and first step given", &model, &limited) >= 1200);
}
