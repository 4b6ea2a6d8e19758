//! What the paper measures from a step response (its Figures 7, 9–12;
//! docs/model.md §7). Every metric is located on the continuous solution (events
//! refined by Brent's method on the dense output), and a metric the response
//! does not have is `None` — never zero, never NaN.

use serde::Serialize;

use crate::events::{Crossing, Scan};

/// A response as continuous functions of time. Angles in rad, rates in rad/s,
/// moments in N·m. Implemented by a simulation, and by analytic signals in tests.
pub trait Response {
    /// The time span of the response, s.
    fn span(&self) -> (f64, f64);
    /// Times close enough together to bracket every sign change of interest.
    fn scan_grid(&self) -> Vec<f64>;
    /// Relative yaw β = ψ − ψ_w.
    fn beta(&self, t: f64) -> f64;
    fn beta_rate(&self, t: f64) -> f64;
    fn roll(&self, t: f64) -> f64;
    fn roll_rate(&self, t: f64) -> f64;
    /// The static aerodynamic yaw moment N_Λ and the yaw damping moment N_d.
    fn yaw_moments(&self, t: f64) -> (f64, f64);
    /// The aerodynamic roll moment L_Λ.
    fn roll_moment(&self, t: f64) -> f64;
    /// The quasi-static roll of stage II (Eq. 28), if the roll has a restoring stiffness.
    fn quasi_static_roll(&self, t: f64) -> Option<f64>;

    /// The signals the metrics scan, at one time: each field equal, bit for
    /// bit, to its own function above. The default calls them one by one; a
    /// simulation evaluates its state and moments once for all of them.
    fn signals(&self, t: f64) -> Signals {
        let (yaw_n_m, yaw_damping_n_m) = self.yaw_moments(t);
        Signals {
            beta: self.beta(t),
            beta_rate: self.beta_rate(t),
            roll: self.roll(t),
            roll_rate: self.roll_rate(t),
            yaw_n_m,
            yaw_damping_n_m,
            roll_moment_n_m: self.roll_moment(t),
        }
    }
}

/// The values of a [`Response`]'s functions at one time (rad, rad/s, N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    pub beta: f64,
    pub beta_rate: f64,
    pub roll: f64,
    pub roll_rate: f64,
    /// N_Λ and N_d of [`Response::yaw_moments`].
    pub yaw_n_m: f64,
    pub yaw_damping_n_m: f64,
    /// L_Λ of [`Response::roll_moment`].
    pub roll_moment_n_m: f64,
}

/// How the metrics are measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricSettings {
    /// The yaw settling band as a fraction of |β0| (paper: 5 %, 2.25° for 45°).
    pub settling_fraction: f64,
    /// Stage-I roll oscillation is over when its deviation from the stage-II
    /// balance falls below this fraction of the first swing amplitude φ_a.
    pub oscillation_decay_fraction: f64,
    /// Roll stage III (line D) starts when the aerodynamic roll moment has
    /// fallen below this fraction of its largest value.
    pub roll_moment_decay_fraction: f64,
}

impl Default for MetricSettings {
    fn default() -> Self {
        Self {
            settling_fraction: 0.05,
            oscillation_decay_fraction: 0.05,
            roll_moment_decay_fraction: 0.05,
        }
    }
}

/// The metrics of docs/model.md §7, with units in the names. [`METRICS`] describes
/// each (column name, symbol, unit, meaning, why it can be absent, label).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Metrics {
    /// t_ψd, yaw decay time: the first time β crosses 0 (s).
    pub t_psi_d_s: Option<f64>,
    /// t_ψp, yaw peak time: the time of the largest |β| at an extremum of β after the first crossing (s).
    pub t_psi_p_s: Option<f64>,
    /// ψ_o, yaw overshoot: that largest |β| past 0 (deg, positive).
    pub psi_o_deg: Option<f64>,
    /// t_ψs, yaw settling time: the time after which |β| stays within
    /// `settling_fraction`·|β0| to the end of the run (s). Absent when the run
    /// ends outside the band.
    pub t_psi_s_s: Option<f64>,
    /// φ_o, roll peak: the largest |φ| of the run, at an extremum of φ or an end (deg, positive).
    pub phi_o_deg: Option<f64>,
    /// t_φp, the time of φ_o (s).
    pub t_phi_p_s: Option<f64>,
    /// ω_a, stage-(I) roll oscillation frequency: π over the time between the
    /// first two roll extrema after the step (rad/s; the damped frequency).
    pub omega_a_rad_s: Option<f64>,
    /// φ_a, stage-(I) roll amplitude: half the difference of those two extrema (deg).
    pub phi_a_deg: Option<f64>,
    /// Line A, end of yaw stage I: the first time the yaw damping moment
    /// exceeds the aerodynamic yaw moment in size (s).
    pub stage_a_s: Option<f64>,
    /// Line B, end of yaw stage II: the first time after A that the two
    /// moments act the same way, i.e. β has crossed 0 (s).
    pub stage_b_s: Option<f64>,
    /// Line C, end of roll stage I: the first extremum of the roll's deviation
    /// from its stage-II balance (Eq. 28) after the first swing whose size is
    /// below `oscillation_decay_fraction`·φ_a (s).
    pub stage_c_s: Option<f64>,
    /// Line D, start of roll stage III: the first time after C that the
    /// aerodynamic roll moment falls below `roll_moment_decay_fraction` of its
    /// largest value, so the balance of stage II is lost and the roll returns (s).
    pub stage_d_s: Option<f64>,
}

/// What one metric of [`Metrics`] is: the single description every consumer
/// (JSON and CSV columns, figure labels, tables, the README) takes its words from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct MetricInfo {
    /// The column name in JSON and CSV, with the unit in it (`t_psi_d_s`).
    pub name: &'static str,
    /// The paper's symbol (`t_ψd`, `line A`).
    pub symbol: &'static str,
    /// The unit of the value: `"s"`, `"deg"` or `"rad/s"`.
    pub unit: &'static str,
    /// What the metric measures and how it is located.
    pub description: &'static str,
    /// Why the metric can be absent (`None`).
    pub absent_when: &'static str,
    /// The figure label, `"{symbol} ({unit})"`.
    pub label: &'static str,
}

/// Every metric of docs/model.md §7, in the fixed order of [`Metrics::NAMES`] and
/// [`Metrics::values`]. The one list of the metrics: use its length
/// ([`Metrics::COUNT`]) rather than a count of your own.
pub const METRICS: [MetricInfo; 12] = [
    MetricInfo {
        name: "t_psi_d_s",
        symbol: "t_ψd",
        unit: "s",
        description: "yaw decay time: the first time β crosses 0",
        absent_when: "β does not cross 0 during the run (or β0 = 0)",
        label: "t_ψd (s)",
    },
    MetricInfo {
        name: "t_psi_p_s",
        symbol: "t_ψp",
        unit: "s",
        description: "yaw peak time: the time of the largest |β| at an extremum of β after \
                      that crossing",
        absent_when: "no overshoot: β does not cross 0, or has no extremum after the crossing",
        label: "t_ψp (s)",
    },
    MetricInfo {
        name: "psi_o_deg",
        symbol: "ψ_o",
        unit: "deg",
        description: "yaw overshoot: that largest |β| past 0 (positive)",
        absent_when: "no overshoot: β does not cross 0, or has no extremum after the crossing",
        label: "ψ_o (deg)",
    },
    MetricInfo {
        name: "t_psi_s_s",
        symbol: "t_ψs",
        unit: "s",
        description: "yaw settling time: after it |β| stays within settling_fraction·|β0| \
                      to the end of the run",
        absent_when: "not settled: the run ends outside the band settling_fraction·|β0| \
                      (or β0 = 0)",
        label: "t_ψs (s)",
    },
    MetricInfo {
        name: "phi_o_deg",
        symbol: "φ_o",
        unit: "deg",
        description: "roll peak: the largest |φ| of the run, at an extremum of φ or an end \
                      (positive)",
        absent_when: "no roll: φ is 0 at every extremum and at both ends",
        label: "φ_o (deg)",
    },
    MetricInfo {
        name: "t_phi_p_s",
        symbol: "t_φp",
        unit: "s",
        description: "roll peak time: the time of φ_o",
        absent_when: "no roll: φ is 0 at every extremum and at both ends",
        label: "t_φp (s)",
    },
    MetricInfo {
        name: "omega_a_rad_s",
        symbol: "ω_a",
        unit: "rad/s",
        description: "stage-I roll oscillation frequency: π over the time between the first \
                      two roll extrema after the step (the damped frequency)",
        absent_when: "no oscillation: fewer than two roll extrema after the step",
        label: "ω_a (rad/s)",
    },
    MetricInfo {
        name: "phi_a_deg",
        symbol: "φ_a",
        unit: "deg",
        description: "stage-I roll oscillation amplitude: half the difference of those two \
                      extrema",
        absent_when: "no oscillation: fewer than two roll extrema after the step",
        label: "φ_a (deg)",
    },
    MetricInfo {
        name: "stage_a_s",
        symbol: "line A",
        unit: "s",
        description: "end of yaw stage I: the first time the yaw damping moment exceeds the \
                      aerodynamic yaw moment in size",
        absent_when: "never: the yaw damping moment never exceeds the aerodynamic yaw moment \
                      in size (or β0 = 0)",
        label: "line A (s)",
    },
    MetricInfo {
        name: "stage_b_s",
        symbol: "line B",
        unit: "s",
        description: "end of yaw stage II: the first time after line A that the two yaw \
                      moments act the same way, i.e. β has crossed 0",
        absent_when: "never: there is no line A, or the two yaw moments never act the same \
                      way after it",
        label: "line B (s)",
    },
    MetricInfo {
        name: "stage_c_s",
        symbol: "line C",
        unit: "s",
        description: "end of roll stage I: the first extremum of the roll's deviation from its \
                      stage-II balance (Eq. 28) after the first swing whose size is below \
                      oscillation_decay_fraction·φ_a",
        absent_when: "never: there is no stage-I oscillation, no roll stiffness for a stage-II \
                      balance, or the oscillation never decays below \
                      oscillation_decay_fraction·φ_a",
        label: "line C (s)",
    },
    MetricInfo {
        name: "stage_d_s",
        symbol: "line D",
        unit: "s",
        description: "start of roll stage III: the first time after line C that the \
                      aerodynamic roll moment falls below roll_moment_decay_fraction of its \
                      largest value, so the stage-II balance is lost and the roll returns",
        absent_when: "never: there is no line C, no aerodynamic roll moment, or it never falls \
                      below roll_moment_decay_fraction of its largest value after line C",
        label: "line D (s)",
    },
];

impl Metrics {
    /// The number of metrics: the length of [`METRICS`].
    pub const COUNT: usize = METRICS.len();

    /// The metric names, as in JSON and CSV, in a fixed order: the `name`s of
    /// [`METRICS`].
    pub const NAMES: [&'static str; Self::COUNT] = {
        let mut names = [""; Self::COUNT];
        let mut i = 0;
        while i < Self::COUNT {
            names[i] = METRICS[i].name;
            i += 1;
        }
        names
    };

    /// The description of the metric named `name` (a [`Metrics::NAMES`] entry).
    pub fn info(name: &str) -> Option<&'static MetricInfo> {
        const TABLE: &[MetricInfo; Metrics::COUNT] = &METRICS;
        TABLE.iter().find(|m| m.name == name)
    }

    /// The values in the order of [`Metrics::NAMES`] (and of [`METRICS`]).
    pub fn values(&self) -> [Option<f64>; Self::COUNT] {
        [
            self.t_psi_d_s,
            self.t_psi_p_s,
            self.psi_o_deg,
            self.t_psi_s_s,
            self.phi_o_deg,
            self.t_phi_p_s,
            self.omega_a_rad_s,
            self.phi_a_deg,
            self.stage_a_s,
            self.stage_b_s,
            self.stage_c_s,
            self.stage_d_s,
        ]
    }

    /// A metric by name.
    pub fn get(&self, name: &str) -> Option<Option<f64>> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| self.values()[i])
    }
}

/// Central-difference step for derivatives of derived signals, s.
const DIFF_STEP_S: f64 = 1e-4;

/// The crossings of f on the grid, with its grid values read from the
/// signals there by `of`, each refined (by `f`) only when it is asked for.
fn scan<'a>(
    grid: &'a [f64],
    on_grid: &'a [Signals],
    of: impl Fn(&Signals) -> f64 + 'a,
    f: &'a dyn Fn(f64) -> f64,
) -> Scan<'a, impl FnMut(usize) -> f64 + 'a> {
    Scan::new(grid, move |i| of(&on_grid[i]), f)
}

/// Measures every metric of `response` (docs/model.md §7).
///
/// The response is evaluated once per scan-grid point ([`Response::signals`]);
/// each function is called again only inside a bracket, to refine its root,
/// and only for the crossings a metric reads (the first one after a time is
/// found without refining the rest).
pub fn measure(response: &dyn Response, settings: &MetricSettings) -> Metrics {
    let (t0, t_end) = response.span();
    let grid = response.scan_grid();
    let on_grid: Vec<Signals> = grid.iter().map(|&t| response.signals(t)).collect();
    let on_grid = on_grid.as_slice();
    let mut m = Metrics::default();
    let later = |t: f64| move |c: &Crossing| c.t_s > t + 1e-9;

    // Yaw.
    let beta0 = response.beta(t0);
    if beta0 != 0.0 {
        let beta = |t: f64| response.beta(t);
        m.t_psi_d_s = scan(&grid, on_grid, |s| s.beta, &beta)
            .next()
            .map(|c| c.t_s);
        if let Some(td) = m.t_psi_d_s {
            let beta_rate = |t: f64| response.beta_rate(t);
            if let Some((t, b)) = scan(&grid, on_grid, |s| s.beta_rate, &beta_rate)
                .filter(later(td))
                .map(|c| (c.t_s, response.beta(c.t_s).abs()))
                .max_by(|a, b| a.1.total_cmp(&b.1))
            {
                m.t_psi_p_s = Some(t);
                m.psi_o_deg = Some(b.to_degrees());
            }
        }
        let band = settings.settling_fraction * beta0.abs();
        if response.beta(t_end).abs() <= band {
            let above = |t: f64| response.beta(t) - band;
            let below = |t: f64| response.beta(t) + band;
            let upper = scan(&grid, on_grid, move |s| s.beta - band, &above);
            let lower = scan(&grid, on_grid, move |s| s.beta + band, &below);
            let last = upper.chain(lower).map(|c| c.t_s).reduce(f64::max);
            m.t_psi_s_s = Some(last.unwrap_or(t0));
        }
        // Line A: |N_d| − |N_Λ| rises through 0.
        let gap = |n: f64, d: f64| d.abs() - n.abs();
        let gap_at = |t: f64| {
            let (n, d) = response.yaw_moments(t);
            gap(n, d)
        };
        m.stage_a_s = scan(
            &grid,
            on_grid,
            |s| gap(s.yaw_n_m, s.yaw_damping_n_m),
            &gap_at,
        )
        .find(|c| c.rising)
        .map(|c| c.t_s);
        // Line B: N_Λ N_d rises through 0 after A.
        if let Some(a) = m.stage_a_s {
            let same_way = |t: f64| {
                let (n, d) = response.yaw_moments(t);
                n * d
            };
            let values = move |i: usize| on_grid[i].yaw_n_m * on_grid[i].yaw_damping_n_m;
            m.stage_b_s = Scan::after(&grid, values, &same_way, a)
                .filter(later(a))
                .find(|c| c.rising)
                .map(|c| c.t_s);
        }
    }

    // Roll peak: the largest |φ| at an extremum or an end.
    let roll_rate = |t: f64| response.roll_rate(t);
    let roll_extrema: Vec<Crossing> = scan(&grid, on_grid, |s| s.roll_rate, &roll_rate)
        .filter(later(t0))
        .collect();
    let candidates = roll_extrema
        .iter()
        .map(|c| c.t_s)
        .chain([t0, t_end])
        .map(|t| (t, response.roll(t).abs()));
    if let Some((t, phi)) = candidates.max_by(|a, b| a.1.total_cmp(&b.1))
        && phi > 0.0
    {
        m.t_phi_p_s = Some(t);
        m.phi_o_deg = Some(phi.to_degrees());
    }

    // Stage-I oscillation: the first two extrema after the step.
    if let [e1, e2, ..] = roll_extrema.as_slice() {
        let (p1, p2) = (response.roll(e1.t_s), response.roll(e2.t_s));
        m.omega_a_rad_s = Some(std::f64::consts::PI / (e2.t_s - e1.t_s));
        let amplitude = 0.5 * (p1 - p2).abs();
        m.phi_a_deg = Some(amplitude.to_degrees());

        // Line C: the oscillation about the stage-II balance has decayed.
        if response.quasi_static_roll(t0).is_some() {
            let deviation =
                |t: f64| response.roll(t) - response.quasi_static_roll(t).unwrap_or(0.0);
            let deviation_rate = |t: f64| {
                (deviation(t + DIFF_STEP_S) - deviation(t - DIFF_STEP_S)) / (2.0 * DIFF_STEP_S)
            };
            let threshold = settings.oscillation_decay_fraction * amplitude;
            let values = |i: usize| deviation_rate(grid[i]);
            m.stage_c_s = Scan::after(&grid, values, &deviation_rate, e2.t_s)
                .filter(later(e2.t_s))
                .map(|c| c.t_s)
                .find(|&t| deviation(t).abs() < threshold);
        }
    }

    // Line D: the aerodynamic roll moment has died away after C.
    if let Some(c) = m.stage_c_s {
        let peak = on_grid
            .iter()
            .map(|s| s.roll_moment_n_m.abs())
            .fold(0.0, f64::max);
        if peak > 0.0 {
            let level = settings.roll_moment_decay_fraction * peak;
            let below = |t: f64| level - response.roll_moment(t).abs();
            m.stage_d_s = if below(c) >= 0.0 {
                Some(c)
            } else {
                let values = |i: usize| level - on_grid[i].roll_moment_n_m.abs();
                Scan::after(&grid, values, &below, c)
                    .filter(later(c))
                    .find(|x| x.rising)
                    .map(|x| x.t_s)
            };
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Analytic signals: β a damped cosine (or an exponential), φ a damped
    /// cosine about zero; moments chosen to make the stage lines known.
    type Signal = Box<dyn Fn(f64) -> f64>;

    struct Analytic {
        beta: Signal,
        beta_rate: Signal,
        roll: Signal,
        roll_rate: Signal,
        t_end: f64,
    }

    impl Response for Analytic {
        fn span(&self) -> (f64, f64) {
            (0.0, self.t_end)
        }
        fn scan_grid(&self) -> Vec<f64> {
            let n = (self.t_end / 0.05) as usize;
            (0..=n).map(|i| i as f64 * self.t_end / n as f64).collect()
        }
        fn beta(&self, t: f64) -> f64 {
            (self.beta)(t)
        }
        fn beta_rate(&self, t: f64) -> f64 {
            (self.beta_rate)(t)
        }
        fn roll(&self, t: f64) -> f64 {
            (self.roll)(t)
        }
        fn roll_rate(&self, t: f64) -> f64 {
            (self.roll_rate)(t)
        }
        fn yaw_moments(&self, t: f64) -> (f64, f64) {
            // A linear yaw: N_Λ = −k β, N_d = −c β̇ with k = 1, c = 2.
            (-(self.beta)(t), -2.0 * (self.beta_rate)(t))
        }
        fn roll_moment(&self, _t: f64) -> f64 {
            0.0
        }
        fn quasi_static_roll(&self, _t: f64) -> Option<f64> {
            Some(0.0)
        }
    }

    /// x(t) = A e^{−σt} cos(ωt) and its derivative.
    fn damped_cosine(a: f64, sigma: f64, omega: f64) -> (Signal, Signal) {
        (
            Box::new(move |t| a * (-sigma * t).exp() * (omega * t).cos()),
            Box::new(move |t| {
                -a * (-sigma * t).exp() * (sigma * (omega * t).cos() + omega * (omega * t).sin())
            }),
        )
    }

    #[test]
    fn damped_cosine_metrics_match_the_closed_forms() {
        // β = 45° e^{−0.1 t} cos(0.2 t). Zero at ωt = π/2 → t_ψd = 7.854 s.
        // Extrema where tan(ωt) = −σ/ω: ωt = π − atan(σ/ω) (+kπ). The first one
        // after the crossing is the largest overshoot.
        let (sigma, omega) = (0.1, 0.2);
        let a = 45f64.to_radians();
        let (beta, beta_rate) = damped_cosine(a, sigma, omega);
        let (roll, roll_rate) = damped_cosine(3f64.to_radians(), 0.15, 1.5);
        let r = Analytic {
            beta,
            beta_rate,
            roll,
            roll_rate,
            t_end: 120.0,
        };
        let m = measure(&r, &MetricSettings::default());
        assert!((m.t_psi_d_s.unwrap() - PI / 2.0 / omega).abs() < 1e-8);
        let tp = (PI - (sigma / omega).atan()) / omega;
        assert!((m.t_psi_p_s.unwrap() - tp).abs() < 1e-7);
        let overshoot = a * (-sigma * tp).exp() * (omega * tp).cos().abs();
        assert!((m.psi_o_deg.unwrap() - overshoot.to_degrees()).abs() < 1e-7);
        // Settling: the last time |β| = 2.25° on the decaying envelope; check
        // the defining property at the located time.
        let ts = m.t_psi_s_s.unwrap();
        assert!(((r.beta)(ts).abs() - 0.05 * a).abs() < 1e-9);
        // Roll: φ = 3° e^{−0.15t} cos 1.5t; consecutive extrema are exactly π/ω_d apart.
        assert!((m.omega_a_rad_s.unwrap() - 1.5).abs() < 1e-7);
        let t1 = (PI - (0.15f64 / 1.5).atan()) / 1.5;
        let t2 = t1 + PI / 1.5;
        let phi = |t: f64| 3.0 * (-0.15 * t).exp() * (1.5 * t).cos();
        assert!((m.phi_a_deg.unwrap() - 0.5 * (phi(t1) - phi(t2)).abs()).abs() < 1e-7);
        // The largest |φ| is the start (3° at t = 0).
        assert_eq!(m.t_phi_p_s, Some(0.0));
        assert!((m.phi_o_deg.unwrap() - 3.0).abs() < 1e-12);
        // Line A: |2β̇| = |β| first. Line B: β·β̇ > 0 first after A is where β crosses 0.
        let a_line = m.stage_a_s.unwrap();
        let (n, d) = r.yaw_moments(a_line);
        assert!((n.abs() - d.abs()).abs() < 1e-9);
        assert!((m.stage_b_s.unwrap() - m.t_psi_d_s.unwrap()).abs() < 1e-8);
    }

    #[test]
    fn a_pure_exponential_has_no_overshoot_metrics() {
        // β = 45° e^{−t/8}: it never crosses 0, so t_ψd, t_ψp and ψ_o are
        // absent, while the settling time is where e^{−t/8} = 0.05: 8 ln 20 = 23.966 s.
        let a = 45f64.to_radians();
        let r = Analytic {
            beta: Box::new(move |t| a * (-t / 8.0).exp()),
            beta_rate: Box::new(move |t| -a / 8.0 * (-t / 8.0).exp()),
            roll: Box::new(|_| 0.0),
            roll_rate: Box::new(|_| 0.0),
            t_end: 100.0,
        };
        let m = measure(&r, &MetricSettings::default());
        assert_eq!((m.t_psi_d_s, m.t_psi_p_s, m.psi_o_deg), (None, None, None));
        assert!((m.t_psi_s_s.unwrap() - 8.0 * 20f64.ln()).abs() < 1e-8);
        // No roll at all: no roll metrics.
        assert_eq!(
            (m.phi_o_deg, m.omega_a_rad_s, m.phi_a_deg),
            (None, None, None)
        );
        assert_eq!(m.stage_b_s, None);
    }

    #[test]
    fn settling_is_absent_when_the_run_ends_outside_the_band() {
        let a = 45f64.to_radians();
        let r = Analytic {
            beta: Box::new(move |t| a * (-t / 8.0).exp()),
            beta_rate: Box::new(move |t| -a / 8.0 * (-t / 8.0).exp()),
            roll: Box::new(|_| 0.0),
            roll_rate: Box::new(|_| 0.0),
            t_end: 20.0,
        };
        assert_eq!(measure(&r, &MetricSettings::default()).t_psi_s_s, None);
    }
}
