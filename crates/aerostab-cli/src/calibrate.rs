//! `aerostab calibrate`: runs the library's calibration procedure
//! ([`aerostab_io::calibration`], docs/calibration.md) and writes its report.

use std::fmt::Write as _;
use std::path::PathBuf;

use aerostab_io::calibration::{Calibration, STAGE1, calibrate as run_calibration};
use aerostab_io::output::write_atomic;

use crate::{CalibrateArgs, Failure};

/// The report of a calibration, in Markdown.
fn report(c: &Calibration) -> String {
    let mut md = String::from("# Calibration run\n\n");
    let _ = writeln!(
        md,
        "## Stage 1: mass layout against Table 8\n\nRMS relative deviation {:.2} % after {} evaluations.\n",
        100.0 * c.stage1_rms_relative,
        c.stage1_evaluations
    );
    let (stage1, stage2) = c.overrides.split_at(STAGE1.len());
    for s in stage1 {
        let _ = writeln!(md, "- `{s}`");
    }
    let _ = writeln!(
        md,
        "\n## Stage 2: dynamics against the payload study\n\n{} grid points; the best meets {} of {} payload-study statements (peak-time misfit {:.3}).\n",
        c.stage2_grid_points, c.statements_met, c.statements, c.peak_time_misfit
    );
    for s in stage2 {
        let _ = writeln!(md, "- `{s}`");
    }
    let _ = writeln!(
        md,
        "\n## Resulting overrides of the uncalibrated preset\n\n```sh\naerostab reproduce  # after setting these in presets/paper.toml:\n{}\n```",
        c.overrides
            .iter()
            .map(|s| format!("--set {s}"))
            .collect::<Vec<_>>()
            .join(" \\\n  ")
    );
    md
}

pub fn calibrate(args: &CalibrateArgs) -> Result<(), Failure> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/calibrate"));
    std::fs::create_dir_all(&out)
        .map_err(|e| Failure::run(format!("cannot create {}: {e}", out.display())))?;
    let calibration = run_calibration().map_err(|e| Failure::run(e.to_string()))?;
    let md = report(&calibration);
    write_atomic(&out.join("calibration.md"), md.as_bytes())
        .map_err(|e| Failure::run(e.to_string()))?;
    print!("{md}");
    Ok(())
}
