//! Runs that used to panic, abort or stop at an arbitrary cap: each now ends
//! with a typed error before any work (or runs to its end when it is valid).

use aerostab::coefficients::{Coefficient, RangePolicy, VariableUnit};
use aerostab::integrator::{IntegrationError, MAX_STEPS, Method};
use aerostab::simulation::{MAX_OUTPUT_SAMPLES, SimulationError, output_sample_count, simulate};
use aerostab::test_models::{linear_yaw, run};

/// The linear yaw aerostat with C_n fitted over [0, 50]° only (a fit of the
/// positive half, as data often are) and the "error" policy.
fn half_range_fit() -> aerostab::Aerostat {
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.aero.yaw_moment =
        Coefficient::polynomial(vec![0.0, -0.02], VariableUnit::Deg, (0.0, 50.0)).unwrap();
    aerostat.aero.out_of_range = RangePolicy::Error;
    aerostat
}

#[test]
fn a_start_beyond_the_yaw_moment_fit_is_an_error_naming_it_at_t0() {
    // β0 = 50.0001° is 1e-4° beyond the fit: the monitor stopped the run at
    // its initial point, before any step, and the empty trajectory was then
    // indexed (a panic in DenseTrajectory::at). Now: the coefficient, its
    // variable at t = 0 (50.0001°), the range and the key that set it.
    let spec = run(10.0, 50.0001f64.to_radians(), 60.0);
    match simulate(&half_range_fit(), &spec) {
        Err(
            ref e @ SimulationError::StartsOutsideFitRange {
                key,
                unit,
                value,
                lo,
                hi,
                set_by,
                ..
            },
        ) => {
            assert_eq!((key, unit, set_by), ("yaw_moment", "deg", "run.beta0_deg"));
            assert!((value - 50.0001).abs() < 1e-9, "{value}");
            assert_eq!((lo, hi), (0.0, 50.0));
            let text = e.to_string();
            assert!(
                text.contains("t = 0 s") && text.contains("[0, 50] deg"),
                "{text}"
            );
        }
        other => panic!("expected StartsOutsideFitRange, got {other:?}"),
    }
}

#[test]
fn a_start_at_the_edge_of_the_fit_runs() {
    // β0 = 50° is on the range (inclusive): the run starts, and as β decays
    // toward 0 and overshoots below it, it leaves [0, 50]° mid-run.
    let spec = run(10.0, 50f64.to_radians(), 60.0);
    match simulate(&half_range_fit(), &spec) {
        Err(SimulationError::OutOfFitRange { key, t_s, .. }) => {
            assert_eq!(key, "yaw_moment");
            assert!(t_s > 0.0, "{t_s}");
        }
        other => panic!("expected a mid-run OutOfFitRange, got {other:?}"),
    }
}

#[test]
fn a_start_beyond_the_damping_fit_is_an_error_naming_the_rate() {
    // No wind, a yaw rate of 10 °/s and C_dψ fitted over ±5 °/s: outside at
    // t = 0, so under "error" this panicked too. The variable is the rate
    // itself (no flow: the paper's scaling leaves it as is), 10 °/s.
    let mut aerostat = linear_yaw(-0.5, -1.0);
    aerostat.aero.yaw_damping =
        Coefficient::polynomial(vec![0.0, -0.1], VariableUnit::DegS, (-5.0, 5.0)).unwrap();
    aerostat.aero.out_of_range = RangePolicy::Error;
    let mut spec = run(0.0, 0.0, 8.0);
    spec.yaw_rate0_rad_s = 10f64.to_radians();
    match simulate(&aerostat, &spec) {
        Err(SimulationError::StartsOutsideFitRange {
            key,
            unit,
            value,
            lo,
            hi,
            set_by,
            ..
        }) => {
            assert_eq!(
                (key, unit, set_by),
                ("yaw_damping", "deg/s", "run.yaw_rate0_deg_s")
            );
            assert!((value - 10.0).abs() < 1e-12, "{value}");
            assert_eq!((lo, hi), (-5.0, 5.0));
        }
        other => panic!("expected StartsOutsideFitRange, got {other:?}"),
    }
}

fn rk4(step_s: f64, duration_s: f64) -> aerostab::RunSpec {
    let mut spec = run(10.0, 30f64.to_radians(), duration_s);
    spec.method = Method::Rk4 { step_s };
    spec
}

#[test]
fn rk4_runs_past_ten_thousand_steps() {
    // 101 s at 0.01 s (10 100 steps) and 20 s at 0.001 s (20 000) both
    // stopped at the crate's default cap of 10 000 steps. They run to the end.
    let aerostat = linear_yaw(-0.5, -1.0);
    for (step, duration, steps) in [(0.01, 101.0, 10_100), (0.001, 20.0, 20_000)] {
        let sim = simulate(&aerostat, &rk4(step, duration)).unwrap();
        let n = sim.stats.accepted_steps;
        // ⌈duration / step⌉, or one more when the summed time falls short.
        assert!(
            n == steps || n == steps + 1,
            "{n} steps for {duration} s at {step} s"
        );
        assert_eq!(sim.trajectory.end_s(), duration);
        assert_eq!(sim.samples.last().map(|s| s.t_s), Some(duration));
    }
}

#[test]
fn a_run_over_the_step_limit_fails_before_integrating() {
    // RK4 at 1e-5 s over 100 s: 10^7 + 1 steps counted ahead, beyond
    // MAX_STEPS = 2^20. Dormand–Prince with a largest step of 1e-5 s: at
    // least 10^7. Both fail at once, naming the keys and the limit.
    let aerostat = linear_yaw(-0.5, -1.0);
    let mut dp = run(10.0, 30f64.to_radians(), 100.0);
    dp.method = Method::DormandPrince {
        rtol: 1e-9,
        atol: 1e-12,
        max_step_s: Some(1e-5),
        initial_step_s: None,
    };
    for (spec, needed, keys) in [
        (
            rk4(1e-5, 100.0),
            1e7 + 1.0,
            ["run.step_s", "run.duration_s"],
        ),
        (dp, 1e7, ["run.max_step_s", "run.duration_s"]),
    ] {
        let started = std::time::Instant::now();
        let err = simulate(&aerostat, &spec).unwrap_err();
        // Well under the seconds 10^7 steps would take.
        assert!(started.elapsed().as_secs_f64() < 0.5);
        match &err {
            SimulationError::Integration(IntegrationError::TooManyStepsAhead {
                needed: n,
                limit,
                ..
            }) => {
                assert_eq!((*n, *limit), (needed, MAX_STEPS));
            }
            other => panic!("expected TooManyStepsAhead, got {other:?}"),
        }
        let text = err.to_string();
        for key in keys {
            assert!(text.contains(key), "{text}");
        }
        assert!(text.contains(&MAX_STEPS.to_string()), "{text}");
    }
}

#[test]
fn too_many_output_samples_fail_before_any_allocation() {
    // 100 s at 1e-9 s is 10^11 + 1 samples (10 TB: the allocation aborted the
    // process); at 1e-320 s the count overflows (a capacity-overflow panic).
    let aerostat = linear_yaw(-0.5, -1.0);
    for (interval, samples) in [(1e-9, 1e11 + 1.0), (1e-320, f64::INFINITY)] {
        let mut spec = run(10.0, 30f64.to_radians(), 100.0);
        spec.output_interval_s = interval;
        let err = simulate(&aerostat, &spec).unwrap_err();
        match &err {
            SimulationError::TooManySamples {
                samples: s,
                limit,
                duration_s,
                output_interval_s,
            } => {
                assert_eq!(*s, samples);
                assert_eq!(*limit, MAX_OUTPUT_SAMPLES);
                assert_eq!((*duration_s, *output_interval_s), (100.0, interval));
            }
            other => panic!("expected TooManySamples, got {other:?}"),
        }
        let text = err.to_string();
        assert!(
            text.contains("run.output_interval_s")
                && text.contains("run.duration_s")
                && text.contains(&MAX_OUTPUT_SAMPLES.to_string()),
            "{text}"
        );
    }
}

#[test]
fn the_sample_limit_is_exact() {
    // At 1 s: a run of L − 1 s writes L samples (0, 1, …, L − 1), one of L s
    // writes L + 1, where L = MAX_OUTPUT_SAMPLES.
    let limit = MAX_OUTPUT_SAMPLES as f64;
    assert_eq!(output_sample_count(limit - 1.0, 1.0), limit);
    assert_eq!(output_sample_count(limit, 1.0), limit + 1.0);
    let mut spec = run(10.0, 30f64.to_radians(), limit);
    spec.output_interval_s = 1.0;
    assert!(matches!(
        simulate(&linear_yaw(-0.5, -1.0), &spec),
        Err(SimulationError::TooManySamples { samples, .. }) if samples == limit + 1.0
    ));
    // 100 s at 1e-4 s, 1 000 001 samples, fits.
    assert_eq!(output_sample_count(100.0, 1e-4), 1_000_001.0);
}

#[test]
fn a_sample_is_144_bytes() {
    // The memory figure of MAX_OUTPUT_SAMPLES: 2^20 × 144 B = 144 MiB.
    assert_eq!(std::mem::size_of::<aerostab::simulation::Sample>(), 144);
    assert_eq!(MAX_OUTPUT_SAMPLES * 144, 144 << 20);
}

#[test]
fn the_sample_count_is_the_number_written() {
    // On the grid (8 s at 0.1 s: 81) and off it (10 s at 0.3 s: 0 … 9.9 and
    // the end, 35).
    let aerostat = linear_yaw(-0.5, -1.0);
    for (duration, interval, count) in [(8.0, 0.1, 81), (10.0, 0.3, 35)] {
        let mut spec = run(10.0, 30f64.to_radians(), duration);
        spec.output_interval_s = interval;
        let sim = simulate(&aerostat, &spec).unwrap();
        assert_eq!(sim.samples.len(), count);
        assert_eq!(output_sample_count(duration, interval), count as f64);
    }
}
