//! Tests of `tether`: the elastic catenary of docs/model.md §22 against the classical
//! catenary, Hooke's law, the parabolic cable, an independent quadrature and the
//! line's own equilibrium.

use aerostab::tether::{Catenary, TetherError, TetherLine};
use proptest::prelude::*;

fn line(length_m: f64, weight_n_per_m: f64, ea_n: f64) -> TetherLine {
    TetherLine::new(length_m, weight_n_per_m, ea_n).unwrap()
}

/// n-point Gauss–Legendre nodes and weights on [−1, 1]: Newton on P_n from
/// Chebyshev's estimate of each root (Golub–Welsch would do as well).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (1..=n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// ∫ f over [a, b] by `panels` panels of 16-point Gauss–Legendre.
fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let rule = gauss_legendre(16);
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|p| {
            let mid = a + (p as f64 + 0.5) * h;
            rule.iter()
                .map(|&(x, wt)| wt * f(mid + 0.5 * h * x))
                .sum::<f64>()
                * 0.5
                * h
        })
        .sum()
}

/// Slack, taut, near-vertical, near-weightless and upper-end-below lines, as
/// (L m, w N/m, EA N, H N, V_top N).
const CASES: [(f64, f64, f64, f64, f64); 7] = [
    // A 1 km aerostat tether, 0.5 kg/m, pulled at 45° by 20 kN: taut, no low point.
    (1000.0, 4.9, 5e6, 14_142.0, 14_142.0),
    // The same line slack in a light wind: the low point inside (V_bottom < 0).
    (1000.0, 4.9, 5e6, 600.0, 2500.0),
    // Nearly vertical: H is 1e-4 of V.
    (1000.0, 4.9, 5e6, 1.0, 10_000.0),
    // A mooring chain, heavy and stiff, both ends' vertical tensions of one sign.
    (300.0, 1500.0, 8e8, 2e5, 6e5),
    // Soft: 3 % strain.
    (50.0, 2.0, 1e4, 300.0, 100.0),
    // The "upper" end below the lower one: V_top < 0.
    (200.0, 10.0, 1e7, 800.0, -300.0),
    // Near-weightless and taut: wL/T = 1e-9.
    (100.0, 1e-8, 1e8, 8e2, 6e2),
];

#[test]
fn an_inextensible_line_is_the_classical_catenary() {
    // With EA = ∞ the line is z = a (cosh((x − x0)/a) − 1) + z0, a = H/w, its
    // vertex at (x0, z0), and the arc from the lower end to x is
    // a (sinh((x − x0)/a) − sinh(−x0/a)) = s. The library's forms differ
    // (asinh, no cosh), so agreement to 1e-10 of L checks both the
    // cancellation-free algebra and the arc-length coordinate.
    for &(l, w, h, v_bottom) in &[
        (500.0, 4.9, 2000.0, -800.0), // vertex inside the span
        (500.0, 4.9, 2000.0, 300.0),  // vertex beyond the lower end (x0 < 0)
        (80.0, 150.0, 9000.0, -11_000.0),
    ] {
        let c = Catenary::from_end_tensions(
            TetherLine::inextensible(l, w).unwrap(),
            h,
            v_bottom + w * l,
        )
        .unwrap();
        let a = h / w;
        let x0 = a * (-v_bottom / h).asinh();
        let z0 = -a * ((x0 / a).cosh() - 1.0);
        for i in 0..=40 {
            let s = l * i as f64 / 40.0;
            let [x, z] = c.position_m(s).unwrap();
            let z_classical = a * (((x - x0) / a).cosh() - 1.0) + z0;
            assert!(
                (z - z_classical).abs() < 1e-10 * l,
                "s = {s}: z {z} vs {z_classical}"
            );
            let arc = a * (((x - x0) / a).sinh() - (-x0 / a).sinh());
            assert!((arc - s).abs() < 1e-10 * l, "s = {s}: arc {arc}");
        }
        // And the spans give back the tensions.
        let [x, z] = c.spans_m();
        let back = Catenary::from_spans(*c.line(), x, z).unwrap();
        assert!((back.horizontal_tension_n() / h - 1.0).abs() < 1e-10);
        assert!(
            (back.top_vertical_tension_n() - c.top_vertical_tension_n()).abs()
                < 1e-10 * c.top_tension_n()
        );
    }
}

#[test]
fn a_chain_between_level_supports_carries_half_its_weight_at_each() {
    // Symmetry: V_top = −V_bottom = wL/2, and L = 2a sinh(x/2a) fixes H.
    let (l, w) = (120.0f64, 30.0f64);
    for &h in &[50.0, 900.0, 2e4] {
        let x = 2.0 * h / w * (w * l / (2.0 * h)).asinh();
        let c = Catenary::from_spans(TetherLine::inextensible(l, w).unwrap(), x, 0.0).unwrap();
        assert!(
            (c.horizontal_tension_n() / h - 1.0).abs() < 1e-10,
            "H = {h}"
        );
        assert!((c.top_vertical_tension_n() / (0.5 * w * l) - 1.0).abs() < 1e-10);
        // The vertex is mid-length, at the sag a (cosh(x/2a) − 1) below the supports.
        let [s, xv, zv] = c.lowest_point_m();
        let sag = h / w * ((w * x / (2.0 * h)).cosh() - 1.0);
        assert!((s - 0.5 * l).abs() < 1e-9 * l && (xv - 0.5 * x).abs() < 1e-9 * l);
        assert!((zv + sag).abs() < 1e-10 * l, "{zv} vs −{sag}");
    }
}

#[test]
fn the_elastic_catenary_round_trips_through_its_spans() {
    // (H, V) → spans (closed form) → Newton → (H, V): the solve inverts the
    // closed form to 1e-10 of the top tension, slack or taut.
    for &(l, w, ea, h, v) in &CASES {
        let c = Catenary::from_end_tensions(line(l, w, ea), h, v).unwrap();
        let [x, z] = c.spans_m();
        let back = Catenary::from_spans(line(l, w, ea), x, z).unwrap();
        let t = c.top_tension_n();
        assert!(
            (back.horizontal_tension_n() - h).abs() < 1e-10 * h,
            "H {} vs {h} (case {l}, {w}, {ea}, {h}, {v})",
            back.horizontal_tension_n()
        );
        assert!(
            (back.top_vertical_tension_n() - v).abs() < 1e-10 * t,
            "V {} vs {v} (case {l}, {w}, {ea}, {h}, {v})",
            back.top_vertical_tension_n()
        );
    }
}

#[test]
fn the_stretch_is_the_integral_of_tension_over_ea() {
    // Hooke's law element by element: ds stretches by T ds / EA. The closed
    // form against 32 × 16-point Gauss–Legendre of √(H² + (V_b + ws)²)/EA,
    // 1e-12 relative. The integrand's branch points s = (−V_b ± iH)/w lie
    // H/w off the low point; the slack case's 122 m is four panels wide.
    for &(l, w, ea, h, v) in &CASES {
        let c = Catenary::from_end_tensions(line(l, w, ea), h, v).unwrap();
        let vb = v - w * l;
        let quadrature = integrate(|s| h.hypot(vb + w * s) / ea, 0.0, l, 32);
        assert!(
            (c.stretch_m() / quadrature - 1.0).abs() < 1e-12,
            "{} vs {quadrature} (case {l}, {w}, {ea}, {h}, {v})",
            c.stretch_m()
        );
    }
}

#[test]
fn the_shape_is_as_long_as_the_stretched_line() {
    // Independently of the closed-form stretch: the polyline through the
    // library's points, with N and 2N chords and Richardson's step (chord
    // error O(h²) → O(h⁴)), is L + ∫T ds/EA long, to 1e-8 of the stretch.
    for &(l, w, ea, h, v) in &CASES {
        let c = Catenary::from_end_tensions(line(l, w, ea), h, v).unwrap();
        let length = |n: usize| {
            let p: Vec<[f64; 2]> = (0..=n)
                .map(|i| c.position_m(l * i as f64 / n as f64).unwrap())
                .collect();
            p.windows(2)
                .map(|q| (q[1][0] - q[0][0]).hypot(q[1][1] - q[0][1]))
                .sum::<f64>()
        };
        let (coarse, fine) = (length(2000), length(4000));
        let stretched = (4.0 * fine - coarse) / 3.0;
        let stretch = stretched - l;
        assert!(
            (stretch - c.stretch_m()).abs() < 1e-8 * c.stretch_m() + 1e-12 * l,
            "{stretch} vs {} (case {l}, {w}, {ea}, {h}, {v})",
            c.stretch_m()
        );
    }
}

#[test]
fn a_taut_horizontal_line_obeys_hooke_and_sags_as_a_parabola() {
    // L = 100 m at 0.1 % strain, EA = 1e9 N (H ≈ 1 MN), w = 0.01 N/m. The
    // sag stretches the line beyond the chord by (wx/H)²/24 = 4e-14 of it,
    // which changes H by that over the strain, 4e-11; so H = EA (x/L − 1) to 1e-9.
    let (l, w, ea) = (100.0, 0.01, 1e9);
    let x = 100.1;
    let c = Catenary::from_spans(line(l, w, ea), x, 0.0).unwrap();
    let h = c.horizontal_tension_n();
    let hooke = ea * (x / l - 1.0);
    assert!((h / hooke - 1.0).abs() < 1e-9, "H {h} vs Hooke {hooke}");
    // The parabolic cable carries q per horizontal metre: sag = q x²/(8H).
    // Here q = wL/x (the weight is per unstretched metre), so sag = wLx/(8H)
    // up to the catenary's (wx/H)²/48 = 2e-15; with q = w it is off by L/x,
    // the strain.
    let sag = -c.lowest_point_m()[2];
    let parabola = w * x * x / (8.0 * h);
    assert!(
        (sag / (w * l * x / (8.0 * h)) - 1.0).abs() < 1e-9,
        "sag {sag}"
    );
    assert!(
        (sag / parabola - l / x).abs() < 1e-9,
        "sag {sag} vs {parabola}"
    );
}

#[test]
fn a_shallow_cable_departs_from_the_parabola_as_the_series_says() {
    // Inextensible, level supports: sag = a (cosh(x/2a) − 1) and
    // (cosh u − 1)/(u²/2) = 1 + u²/12 + u⁴/360 + …, u = wx/2H. For a 2 %
    // sag (wx/H = 0.16) the parabola is short by (wx/H)²/48 = 5.3e-4, and the
    // next term is below 2e-7.
    let (l, w) = (100.0, 10.0);
    let c = Catenary::from_spans(TetherLine::inextensible(l, w).unwrap(), 99.893, 0.0).unwrap();
    let h = c.horizontal_tension_n();
    let x = c.spans_m()[0];
    let sag = -c.lowest_point_m()[2];
    let ratio = sag / (w * x * x / (8.0 * h));
    let k = w * x / h;
    assert!((0.1..0.2).contains(&k), "wx/H = {k}");
    assert!(
        (ratio - 1.0 - k * k / 48.0).abs() < k.powi(4) / 2000.0,
        "{ratio}, wx/H = {k}"
    );
}

#[test]
fn the_line_is_in_vertical_equilibrium_and_leaves_its_ends_along_the_tension() {
    // The ends hold up the whole weight: V_top − V_bottom = wL to rounding of
    // one subtraction. The tension is tangent to the line, so the slope dz/dx
    // at each end is V/H: measured on the shape by second-order one-sided
    // differences of step 1e-5 L (error ~ (κ δ)² ≲ 1e-8).
    for &(l, w, ea, h, v) in &CASES {
        let c = Catenary::from_end_tensions(line(l, w, ea), h, v).unwrap();
        let (vt, vb) = (c.top_vertical_tension_n(), c.bottom_vertical_tension_n());
        assert!((vt - vb - w * l).abs() <= 4.0 * f64::EPSILON * vt.abs().max(w * l));
        let d = 1e-5 * l;
        let p = |s: f64| c.position_m(s).unwrap();
        let slope = |s0: f64, sign: f64| {
            let (a, b, e) = (p(s0), p(s0 + sign * d), p(s0 + sign * 2.0 * d));
            let dx = -3.0 * a[0] + 4.0 * b[0] - e[0];
            let dz = -3.0 * a[1] + 4.0 * b[1] - e[1];
            dz / dx
        };
        for (s0, sign, vertical) in [(0.0, 1.0, vb), (l, -1.0, vt)] {
            let measured = slope(s0, sign);
            let expected = vertical / h;
            assert!(
                (measured - expected).abs() < 1e-6 * (1.0 + expected.abs()),
                "slope at s = {s0}: {measured} vs {expected} (case {l}, {w}, {ea}, {h}, {v})"
            );
        }
        // The force on each end is the tension there, along the line.
        let [fx, fz] = c.force_on_top_n();
        assert!((fx.hypot(fz) - c.tension_n(l).unwrap()).abs() < 1e-12 * c.top_tension_n());
        assert!((c.inclination_rad(0.0).unwrap() - vb.atan2(h)).abs() < 1e-15);
    }
}

#[test]
fn the_stiffness_is_what_moving_the_upper_end_does() {
    // Moving the aerostat's end by δ changes its pull by K δ: the analytic
    // stiffness against central differences of two solves (δ = 1e-6 L), and
    // K symmetric (Maxwell–Betti: the line is conservative).
    for &(l, w, ea, h, v) in &CASES[..5] {
        let ln = line(l, w, ea);
        let c = Catenary::from_end_tensions(ln, h, v).unwrap();
        let k = c.stiffness_n_per_m();
        let [x, z] = c.spans_m();
        let d = 1e-6 * l;
        let pull = |x, z| {
            let c = Catenary::from_spans(ln, x, z).unwrap();
            [c.horizontal_tension_n(), c.top_vertical_tension_n()]
        };
        let (xp, xm, zp, zm) = (
            pull(x + d, z),
            pull(x - d, z),
            pull(x, z + d),
            pull(x, z - d),
        );
        let scale = k[0][0].abs().max(k[1][1].abs());
        for i in 0..2 {
            let by_x = (xp[i] - xm[i]) / (2.0 * d);
            let by_z = (zp[i] - zm[i]) / (2.0 * d);
            assert!(
                (k[i][0] - by_x).abs() < 1e-5 * scale,
                "K[{i}][0] {} vs {by_x}",
                k[i][0]
            );
            assert!(
                (k[i][1] - by_z).abs() < 1e-5 * scale,
                "K[{i}][1] {} vs {by_z}",
                k[i][1]
            );
        }
        assert!((k[0][1] - k[1][0]).abs() < 1e-12 * scale);
    }
}

#[test]
fn a_vertical_line_is_a_bar_hanging_under_its_weight() {
    // x = 0: H = 0, and Hooke's law for a bar loaded by its own weight and a
    // pull V_b at its foot: z(s) = s + (V_b s + w s²/2)/EA.
    let (l, w, ea) = (1000.0, 4.9, 5e6);
    let z_top = 1001.5;
    let c = Catenary::from_spans(line(l, w, ea), 0.0, z_top).unwrap();
    assert_eq!(c.horizontal_tension_n(), 0.0);
    let vb = c.bottom_vertical_tension_n();
    assert!((vb - (ea * (z_top / l - 1.0) - 0.5 * w * l)).abs() < 1e-9 * c.top_tension_n());
    for i in 0..=10 {
        let s = l * i as f64 / 10.0;
        let [x, z] = c.position_m(s).unwrap();
        assert_eq!(x, 0.0);
        assert!((z - (s + (vb * s + 0.5 * w * s * s) / ea)).abs() < 1e-12 * l);
    }
    // A hair off the vertical the solve finds the same line (continuity).
    let near = Catenary::from_spans(line(l, w, ea), 1e-7, z_top).unwrap();
    assert!(near.horizontal_tension_n() < 1e-3);
    assert!((near.top_vertical_tension_n() / c.top_vertical_tension_n() - 1.0).abs() < 1e-9);
    // Lower, it would fold: the bottom would be in compression.
    assert!(matches!(
        Catenary::from_spans(line(l, w, ea), 0.0, 1000.0),
        Err(TetherError::VerticalSlack { .. })
    ));
}

#[test]
fn the_limits_converge() {
    // Nearly taut and inextensible: L − x = 1e-8 L between level supports.
    // The catenary's length 2a sinh(x/2a) is L to the solve's 4e-15, which
    // is 4e-7 of L − x and fixes H to 2e-7; the limit H → √(w² x³ / 24(L − x))
    // is itself off by order (wx/H)² = 2.4e-7; 1e-5 covers both.
    let (l, w) = (100.0, 10.0);
    let x = l * (1.0 - 1e-8);
    let c = Catenary::from_spans(TetherLine::inextensible(l, w).unwrap(), x, 0.0).unwrap();
    let a = c.horizontal_tension_n() / w;
    assert!((2.0 * a * (x / (2.0 * a)).sinh() / l - 1.0).abs() < 1e-12);
    let h_limit = (w * w * x.powi(3) / (24.0 * (l - x))).sqrt();
    assert!((c.horizontal_tension_n() / h_limit - 1.0).abs() < 1e-5);
    // Deeply slack: the ends 1 m apart on a 100 m line hang in a U of two
    // nearly vertical halves, each carrying half the weight.
    let c = Catenary::from_spans(TetherLine::new(l, w, 1e9).unwrap(), 1.0, 0.0).unwrap();
    assert!((c.top_vertical_tension_n() / (0.5 * w * l) - 1.0).abs() < 1e-10);
    assert!(c.horizontal_tension_n() < 1e-2 * w * l);
    assert!((c.lowest_point_m()[2] + 0.5 * l).abs() < 0.05 * l);
}

#[test]
fn bad_input_is_explained() {
    let good = line(100.0, 5.0, 1e6);
    for (built, field) in [
        (TetherLine::new(0.0, 5.0, 1e6), "length_m"),
        (TetherLine::new(f64::INFINITY, 5.0, 1e6), "length_m"),
        (TetherLine::new(100.0, -1.0, 1e6), "weight_n_per_m"),
        (TetherLine::new(100.0, f64::NAN, 1e6), "weight_n_per_m"),
        (TetherLine::new(100.0, 5.0, 0.0), "ea_n"),
        (TetherLine::new(100.0, 5.0, f64::NAN), "ea_n"),
    ] {
        match built {
            Err(TetherError::InvalidLine { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    // A line built field by field is checked by the solvers too.
    let bad = TetherLine { ea_n: -1.0, ..good };
    assert!(matches!(
        Catenary::from_spans(bad, 50.0, 50.0),
        Err(TetherError::InvalidLine { .. })
    ));
    assert!(matches!(
        Catenary::from_spans(good, f64::NAN, 1.0),
        Err(TetherError::NonFinite { .. })
    ));
    assert!(matches!(
        Catenary::from_spans(good, -1.0, 1.0),
        Err(TetherError::NegativeHorizontalSpan { .. })
    ));
    assert!(matches!(
        Catenary::from_spans(TetherLine::inextensible(100.0, 5.0).unwrap(), 80.0, 60.0),
        Err(TetherError::SpanBeyondLength { .. })
    ));
    assert!(matches!(
        Catenary::from_end_tensions(good, -1.0, 100.0),
        Err(TetherError::NegativeHorizontalTension { .. })
    ));
    assert!(matches!(
        Catenary::from_end_tensions(good, 0.0, 499.0),
        Err(TetherError::FoldedVertical { .. })
    ));
    let c = Catenary::from_end_tensions(good, 100.0, 100.0).unwrap();
    assert!(matches!(
        c.position_m(100.1),
        Err(TetherError::ArcLengthOutside { .. })
    ));
    assert!(matches!(
        c.tension_n(-0.1),
        Err(TetherError::ArcLengthOutside { .. })
    ));
    assert!(matches!(
        c.inclination_rad(f64::NAN),
        Err(TetherError::NonFinite { .. })
    ));
    // The messages name the field and what is allowed.
    let msg = TetherLine::new(100.0, 5.0, 0.0).unwrap_err().to_string();
    assert!(msg.contains("ea_n") && msg.contains("infinite"), "{msg}");
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e3..1e3,
        any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn no_input_panics(
        l in any_f64(), w in any_f64(), ea in any_f64(), x in any_f64(), z in any_f64()
    ) {
        // Whatever the numbers: an error or a line with finite tensions.
        let line = TetherLine { length_m: l, weight_n_per_m: w, ea_n: ea };
        if let Ok(c) = Catenary::from_spans(line, x, z) {
            prop_assert!(c.horizontal_tension_n().is_finite() && c.horizontal_tension_n() >= 0.0);
            prop_assert!(c.top_vertical_tension_n().is_finite());
        }
        if let Ok(c) = Catenary::from_end_tensions(line, x, z) {
            let _ = c.spans_m();
            let _ = c.position_m(0.5 * l);
        }
    }

    #[test]
    fn every_reachable_span_is_solved(
        l in 1.0..5000.0f64,
        w in 0.01..2000.0f64,
        log_ea in 2.0..13.0f64,
        inextensible in proptest::bool::weighted(0.2),
        log_h in -4.0..4.0f64,
        v_share in -1.0..3.0f64,
    ) {
        // Spans made from tensions (so they are reachable) are solved, the
        // spans reproduced to 1e-11 of L and the tensions to what that allows:
        // the stiffness times the span error, plus 1e-9 of the tension.
        let ea = if inextensible { f64::INFINITY } else { 10f64.powf(log_ea) * w * l };
        let line = TetherLine::new(l, w, ea).unwrap();
        let (h, v) = (10f64.powf(log_h) * w * l, v_share * w * l);
        let c = Catenary::from_end_tensions(line, h, v).unwrap();
        let [x, z] = c.spans_m();
        prop_assume!(!(inextensible && x.hypot(z) >= l * (1.0 - 1e-12)));
        let back = Catenary::from_spans(line, x, z).unwrap();
        let [xb, zb] = back.spans_m();
        prop_assert!((xb - x).abs() < 1e-11 * l && (zb - z).abs() < 1e-11 * l,
            "spans ({xb}, {zb}) vs ({x}, {z})");
        let k = c.stiffness_n_per_m();
        let allow = |row: [f64; 2]| (row[0].abs() + row[1].abs()) * 1e-11 * l + 1e-9 * c.top_tension_n();
        prop_assert!((back.horizontal_tension_n() - h).abs() < allow(k[0]),
            "H {} vs {h}", back.horizontal_tension_n());
        prop_assert!((back.top_vertical_tension_n() - v).abs() < allow(k[1]),
            "V {} vs {v}", back.top_vertical_tension_n());
    }
}
