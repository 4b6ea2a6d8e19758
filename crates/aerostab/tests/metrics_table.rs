//! The one table of the metrics: names, symbols, units, labels, and the
//! order every consumer relies on.

use aerostab::metrics::{METRICS, MetricInfo, Metrics};

#[test]
fn the_names_are_todays_columns_in_order() {
    // The JSON and CSV columns (and so every stored study) must not change.
    assert_eq!(
        Metrics::NAMES,
        [
            "t_psi_d_s",
            "t_psi_p_s",
            "psi_o_deg",
            "t_psi_s_s",
            "phi_o_deg",
            "t_phi_p_s",
            "omega_a_rad_s",
            "phi_a_deg",
            "stage_a_s",
            "stage_b_s",
            "stage_c_s",
            "stage_d_s",
        ]
    );
    let from_table: Vec<&str> = METRICS.iter().map(|m| m.name).collect();
    assert_eq!(from_table, Metrics::NAMES);
    assert_eq!(Metrics::COUNT, 12);
    assert_eq!(Metrics::default().values().len(), Metrics::COUNT);
}

#[test]
fn the_labels_are_the_figures_and_follow_symbol_and_unit() {
    // The figure labels of the CLI's sweep panels, character for character.
    let labels: Vec<&str> = METRICS.iter().map(|m| m.label).collect();
    assert_eq!(
        labels,
        [
            "t_ψd (s)",
            "t_ψp (s)",
            "ψ_o (deg)",
            "t_ψs (s)",
            "φ_o (deg)",
            "t_φp (s)",
            "ω_a (rad/s)",
            "φ_a (deg)",
            "line A (s)",
            "line B (s)",
            "line C (s)",
            "line D (s)",
        ]
    );
    for m in &METRICS {
        assert_eq!(m.label, format!("{} ({})", m.symbol, m.unit), "{}", m.name);
    }
}

#[test]
fn each_unit_is_the_one_in_its_name() {
    for m in &METRICS {
        let expected = if m.name.ends_with("_rad_s") {
            "rad/s"
        } else if m.name.ends_with("_deg") {
            "deg"
        } else {
            assert!(m.name.ends_with("_s"), "{}", m.name);
            "s"
        };
        assert_eq!(m.unit, expected, "{}", m.name);
    }
}

#[test]
fn every_metric_says_what_it_is_and_why_it_can_be_absent() {
    let mut names: Vec<&str> = METRICS.iter().map(|m| m.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), Metrics::COUNT, "names are unique");
    for m in &METRICS {
        assert!(m.description.len() > 20, "{}: {:?}", m.name, m.description);
        assert!(m.absent_when.len() > 10, "{}: {:?}", m.name, m.absent_when);
    }
    assert!(METRICS[0].description.contains("first time β crosses 0"));
    assert!(METRICS[2].absent_when.starts_with("no overshoot"));
}

#[test]
fn a_metric_is_found_by_name_with_its_value() {
    let m = Metrics {
        psi_o_deg: Some(1.5),
        stage_d_s: Some(21.0),
        ..Metrics::default()
    };
    let info: &MetricInfo = Metrics::info("psi_o_deg").unwrap();
    assert_eq!((info.symbol, info.unit), ("ψ_o", "deg"));
    assert_eq!(Metrics::info("nope"), None);
    // The values follow the table's order.
    for (i, (info, value)) in METRICS.iter().zip(m.values()).enumerate() {
        assert_eq!(m.get(info.name), Some(value), "{i}");
    }
    assert_eq!(m.values()[2], Some(1.5));
    assert_eq!(m.values()[Metrics::COUNT - 1], Some(21.0));
}
