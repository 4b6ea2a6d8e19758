//! `RunSpec::validate`: every number of a run against its range, named by the
//! configuration key, with the range in the message; and `simulate` refuses
//! an invalid run before doing anything.

use aerostab::atmosphere::{M0, R_STAR};
use aerostab::integrator::Method;
use aerostab::simulation::{
    MAX_INITIAL_ANGLE_DEG, MAX_INITIAL_RATE_DEG_S, MAX_WIND_SPEED_M_S, MIN_RTOL, RunSpec,
    SimulationError, simulate,
};
use aerostab::test_models::{linear_yaw, run};
use aerostab::wind::Wind;

fn base() -> RunSpec {
    run(10.0, 45f64.to_radians(), 60.0)
}

fn steady(speed_m_s: f64) -> Wind {
    Wind::Steady {
        speed_m_s,
        heading_rad: 0.0,
    }
}

fn dp5(rtol: f64, atol: f64, max_step_s: Option<f64>) -> Method {
    Method::DormandPrince {
        rtol,
        atol,
        max_step_s,
        initial_step_s: None,
    }
}

type Edit = Box<dyn Fn(&mut RunSpec)>;

/// (what is changed, the key named, the value reported in the key's unit,
/// a piece of the allowed range the message must state).
fn rejected() -> Vec<(Edit, &'static str, f64, &'static str)> {
    let deg = |x: f64| x.to_radians();
    vec![
        // A relative tolerance of 1 or more controls nothing.
        (
            Box::new(|r| r.method = dp5(1.0, 1e-12, None)),
            "run.rtol",
            1.0,
            "(2.2e-15, 1)",
        ),
        (
            Box::new(|r| r.method = dp5(0.0, 1e-12, None)),
            "run.rtol",
            0.0,
            "(2.2e-15, 1)",
        ),
        // Below ten rounding errors a tolerance cannot be met.
        (
            Box::new(|r| r.method = dp5(1e-15, 1e-12, None)),
            "run.rtol",
            1e-15,
            "(2.2e-15, 1)",
        ),
        (
            Box::new(|r| r.method = dp5(f64::NAN, 1e-12, None)),
            "run.rtol",
            f64::NAN,
            "(2.2e-15, 1)",
        ),
        (
            Box::new(|r| r.method = dp5(1e-9, 0.0, None)),
            "run.atol",
            0.0,
            "at least 2.2e-308",
        ),
        (
            // Subnormal: the solver's first step, scaled by it, would be 0.
            Box::new(|r| r.method = dp5(1e-9, 1e-320, None)),
            "run.atol",
            1e-320,
            "at least 2.2e-308",
        ),
        (
            Box::new(|r| r.method = dp5(1e-9, f64::INFINITY, None)),
            "run.atol",
            f64::INFINITY,
            "finite",
        ),
        (
            Box::new(|r| r.method = dp5(1e-9, 1e-12, Some(0.0))),
            "run.max_step_s",
            0.0,
            "greater than 0",
        ),
        (
            Box::new(|r| r.method = Method::Rk4 { step_s: 0.0 }),
            "run.step_s",
            0.0,
            "greater than 0",
        ),
        // A step longer than the run (60 s).
        (
            Box::new(|r| r.method = Method::Rk4 { step_s: 61.0 }),
            "run.step_s",
            61.0,
            "at most run.duration_s",
        ),
        (
            Box::new(|r| r.duration_s = 0.0),
            "run.duration_s",
            0.0,
            "greater than 0",
        ),
        (
            Box::new(|r| r.duration_s = f64::INFINITY),
            "run.duration_s",
            f64::INFINITY,
            "finite",
        ),
        (
            Box::new(|r| r.output_interval_s = -0.1),
            "run.output_interval_s",
            -0.1,
            "greater than 0",
        ),
        (
            Box::new(move |r| r.beta0_rad = deg(181.0)),
            "run.beta0_deg",
            181.0,
            "[-180, 180] deg",
        ),
        (
            Box::new(move |r| r.phi0_rad = deg(-180.5)),
            "run.phi0_deg",
            -180.5,
            "[-180, 180] deg",
        ),
        (
            Box::new(|r| r.phi0_rad = f64::NAN),
            "run.phi0_deg",
            f64::NAN,
            "finite",
        ),
        (
            Box::new(move |r| r.yaw_rate0_rad_s = deg(361.0)),
            "run.yaw_rate0_deg_s",
            361.0,
            "[-360, 360] deg/s",
        ),
        (
            Box::new(move |r| r.roll_rate0_rad_s = deg(-400.0)),
            "run.roll_rate0_deg_s",
            -400.0,
            "[-360, 360] deg/s",
        ),
        (
            Box::new(|r| r.wind = steady(88.6)),
            "run.wind_speed_m_s",
            88.6,
            "[0, 88.5] m/s",
        ),
        (
            Box::new(|r| r.wind = steady(-1.0)),
            "run.wind_speed_m_s",
            -1.0,
            "[0, 88.5] m/s",
        ),
        (
            Box::new(|r| r.wind = steady(f64::NAN)),
            "run.wind_speed_m_s",
            f64::NAN,
            "finite",
        ),
        (
            Box::new(|r| {
                r.wind = Wind::Steady {
                    speed_m_s: 10.0,
                    heading_rad: f64::INFINITY,
                }
            }),
            "run.wind_heading_deg",
            f64::INFINITY,
            "finite",
        ),
        (
            Box::new(move |r| r.pitch_rad = deg(90.0)),
            "run.pitch_deg",
            90.0,
            "between -90 and 90",
        ),
        (
            Box::new(|r| r.metrics.settling_fraction = 1.0),
            "run.settling_fraction",
            1.0,
            "(0, 1)",
        ),
    ]
}

fn same(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() < 1e-9 * b.abs()
}

#[test]
fn every_out_of_range_value_is_named_with_its_range() {
    for (edit, key, value, range) in rejected() {
        let mut spec = base();
        edit(&mut spec);
        let e = spec.validate().unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(
            same(e.value, value),
            "{key}: reported {} for {value}",
            e.value
        );
        assert!(
            e.allowed.contains(range),
            "{key}: {:?} lacks {range:?}",
            e.allowed
        );
    }
}

#[test]
fn simulate_refuses_an_invalid_run_before_anything() {
    // rtol = 2 and β0 = 181° used to run (an rtol of 2 controls nothing; a
    // yaw of 181° is −179°): now each is an Invalid error naming its key.
    let aerostat = linear_yaw(-0.5, -1.0);
    for (edit, key, _, _) in rejected() {
        let mut spec = base();
        edit(&mut spec);
        match simulate(&aerostat, &spec) {
            Err(SimulationError::Invalid(e)) => assert_eq!(e.key, key),
            other => panic!("{key}: expected Invalid, got {other:?}"),
        }
    }
}

#[test]
fn the_bounds_themselves_are_allowed() {
    let deg = |x: f64| x.to_radians();
    let mut spec = base();
    spec.beta0_rad = deg(-180.0);
    spec.phi0_rad = deg(180.0);
    spec.yaw_rate0_rad_s = deg(360.0);
    spec.roll_rate0_rad_s = deg(-360.0);
    spec.wind = steady(88.5);
    spec.method = Method::Rk4 { step_s: 60.0 };
    assert_eq!(spec.validate(), Ok(()));
    spec.method = dp5(3e-15, 1e-12, None);
    assert_eq!(spec.validate(), Ok(()));
    // No wind is the free roll pendulum.
    spec.wind = steady(0.0);
    assert_eq!(spec.validate(), Ok(()));
    // With the step pinned (initial = largest), tolerances are inert on
    // purpose: any finite value > 0 (the convergence tests use 1e6).
    spec.method = Method::DormandPrince {
        rtol: 1e6,
        atol: 1e6,
        max_step_s: Some(0.1),
        initial_step_s: Some(0.1),
    };
    assert_eq!(spec.validate(), Ok(()));
}

#[test]
fn the_documented_bounds_are_the_constants() {
    assert_eq!(MAX_INITIAL_ANGLE_DEG, 180.0);
    assert_eq!(MAX_INITIAL_RATE_DEG_S, 360.0);
    // Mach 0.3 at the speed of sound of 216.65 K, the coldest of the 1976
    // standard below 32 km: a = √(γ R* T / M0) = 295.07 m/s, 0.3 a = 88.52.
    let a = (1.4 * R_STAR / M0 * 216.65).sqrt();
    assert!((a - 295.07).abs() < 0.005, "{a}");
    assert!(MAX_WIND_SPEED_M_S <= 0.3 * a && 0.3 * a - MAX_WIND_SPEED_M_S < 0.05);
    assert_eq!(MAX_WIND_SPEED_M_S, 88.5);
    // Ten rounding errors, as the messages say.
    assert_eq!(format!("{MIN_RTOL:.1e}"), "2.2e-15");
}
