//! The README's table of metrics is the library's table
//! ([`aerostab::metrics::METRICS`]), so the two cannot drift apart.

use aerostab::metrics::METRICS;

/// The Markdown table the README shows, made from the library's table.
fn metrics_table() -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let mut t =
        String::from("| key | paper | unit | definition | absent when |\n|---|---|---|---|---|\n");
    for m in &METRICS {
        t += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            m.name,
            m.symbol,
            m.unit,
            cell(m.description),
            cell(m.absent_when)
        );
    }
    t
}

#[test]
fn the_readme_metrics_table_is_the_library_table() {
    let readme = include_str!("../../../README.md");
    let table = metrics_table();
    assert!(
        readme.contains(&table),
        "README.md's metrics table differs from aerostab::metrics::METRICS; it should read:\n{table}"
    );
}
