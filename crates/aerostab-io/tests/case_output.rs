//! A study's case without its time series is the same case.

use aerostab_io::case::{CaseSetup, key_paths};
use aerostab_io::preset;

#[test]
fn a_case_without_samples_has_the_same_row_and_metrics() {
    // The samples are read off the finished trajectory after the metrics,
    // so leaving them out cannot change a number of the row: bit for bit,
    // at two payload stations (trim and mass properties in every case).
    let setup = CaseSetup::new("preset paper", preset::PAPER, &[]).unwrap();
    let keys = key_paths(&["payload.position_m[0]", "run.beta0_deg"]).unwrap();
    for values in [[-3.0, 45.0], [-6.0, 20.0]] {
        let full = setup.run(&keys, &values).unwrap();
        let lean = setup.run_metrics(&keys, &values).unwrap();
        assert!(!full.simulation.samples.is_empty());
        assert!(lean.simulation.samples.is_empty());
        let (a, b) = (full.row(), lean.row());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
        }
        assert_eq!(full.simulation.out_of_range, lean.simulation.out_of_range);
    }
}

/// A simulation seen one function at a time: the `Response` default of
/// `signals`, which calls each function separately, as the metrics did
/// before they evaluated the state once per grid point.
struct OneByOne<'a>(aerostab::simulation::SimulatedResponse<'a>);

impl aerostab::metrics::Response for OneByOne<'_> {
    fn span(&self) -> (f64, f64) {
        self.0.span()
    }
    fn scan_grid(&self) -> Vec<f64> {
        self.0.scan_grid()
    }
    fn beta(&self, t: f64) -> f64 {
        self.0.beta(t)
    }
    fn beta_rate(&self, t: f64) -> f64 {
        self.0.beta_rate(t)
    }
    fn roll(&self, t: f64) -> f64 {
        self.0.roll(t)
    }
    fn roll_rate(&self, t: f64) -> f64 {
        self.0.roll_rate(t)
    }
    fn yaw_moments(&self, t: f64) -> (f64, f64) {
        self.0.yaw_moments(t)
    }
    fn roll_moment(&self, t: f64) -> f64 {
        self.0.roll_moment(t)
    }
    fn quasi_static_roll(&self, t: f64) -> Option<f64> {
        self.0.quasi_static_roll(t)
    }
}

#[test]
fn the_metrics_read_from_one_evaluation_per_grid_point_are_the_functions_own() {
    // The simulation's `signals` evaluates the state and the moments once per
    // scan-grid point for every metric; each value must be the one its own
    // function gives, so every metric is the same to the bit, and every
    // metric is present in these cases (so each is compared).
    use aerostab::metrics::{Response, measure};
    use aerostab::simulation::SimulatedResponse;
    let setup = CaseSetup::new("preset paper", preset::PAPER, &[]).unwrap();
    let keys = key_paths(&["run.beta0_deg"]).unwrap();
    for beta0 in [10.0, 45.0, 60.0] {
        let case = setup.run_metrics(&keys, &[beta0]).unwrap();
        let (_, run) = setup.configure(&keys, &[beta0]).unwrap().inputs().unwrap();
        let response = SimulatedResponse {
            model: &case.model,
            wind: &run.wind,
            trajectory: &case.simulation.trajectory,
        };
        let t = 7.3;
        let s = response.signals(t);
        assert_eq!(s.beta.to_bits(), response.beta(t).to_bits());
        assert_eq!(s.yaw_n_m.to_bits(), response.yaw_moments(t).0.to_bits());
        assert_eq!(
            s.roll_moment_n_m.to_bits(),
            response.roll_moment(t).to_bits()
        );
        let fast = measure(&response, &run.metrics);
        let plain = measure(&OneByOne(response), &run.metrics);
        assert_eq!(fast, case.simulation.metrics);
        for (name, (a, b)) in aerostab::metrics::Metrics::NAMES
            .iter()
            .zip(fast.values().iter().zip(plain.values()))
        {
            assert!(a.is_some(), "{name} absent at β0 = {beta0}°");
            assert_eq!(
                a.map(f64::to_bits),
                b.map(f64::to_bits),
                "{name} at β0 = {beta0}°"
            );
        }
    }
}

#[test]
fn cases_share_an_aerostat_only_when_its_keys_agree() {
    // One setup runs the cases in an order that revisits design points; each
    // row must be the row of a setup that has run nothing before (so built
    // its aerostat for this case alone), to the bit. The payload mass and
    // the pitch change the aerostat (net lift, cos θ in the roll stiffness),
    // so a wrongly shared aerostat would show in those columns.
    let shared = CaseSetup::new("preset paper", preset::PAPER, &[]).unwrap();
    let keys = key_paths(&["payload.mass_kg", "run.pitch_deg", "run.beta0_deg"]).unwrap();
    let cases = [
        [528.0, 0.0, 45.0],
        [528.0, 0.0, 20.0],
        [600.0, 0.0, 20.0],
        [528.0, 3.0, 20.0],
        [528.0, 0.0, 30.0],
        [600.0, 0.0, 45.0],
    ];
    let mut lifts = Vec::new();
    for values in cases {
        let fresh = CaseSetup::new("preset paper", preset::PAPER, &[]).unwrap();
        let (a, b) = (
            shared.run_metrics(&keys, &values).unwrap().row(),
            fresh.run_metrics(&keys, &values).unwrap().row(),
        );
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "{values:?}");
        }
        lifts.push((a[12], a[17]));
    }
    // Net lift falls by the added payload weight; the pitch moves the trim
    // and turns the restoring moment (so a shared aerostat would show).
    let g = 9.80665;
    let (l528, l600) = (lifts[0].0.unwrap(), lifts[2].0.unwrap());
    assert!(
        (l528 - l600 - 72.0 * g).abs() < 1e-6 * l528,
        "{l528} {l600}"
    );
    let (k0, k3) = (lifts[1].1.unwrap(), lifts[3].1.unwrap());
    assert!((k3 - k0).abs() > 1e-6 * k0, "{k0} {k3}");

    // A bad aerostat key is reported before a bad run key, as a setup that
    // builds the aerostat anew reports it, and again when the case repeats.
    let bad = [-5.0, 0.0, 500.0];
    let fresh = CaseSetup::new("preset paper", preset::PAPER, &[]).unwrap();
    let expected = fresh.run(&keys, &bad).unwrap_err().to_string();
    assert!(expected.contains("payload.mass_kg"), "{expected}");
    for _ in 0..2 {
        assert_eq!(shared.run(&keys, &bad).unwrap_err().to_string(), expected);
    }
    // A bad run key with a good aerostat names the run key.
    let message = shared
        .run(&keys, &[528.0, 0.0, 500.0])
        .unwrap_err()
        .to_string();
    assert!(message.contains("run.beta0_deg"), "{message}");
}
