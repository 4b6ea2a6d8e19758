//! `aerostab validate`: the model against a flight record (Figure 6).

use std::path::Path;

use aerostab::validation::{MeasuredFlight, Validation};
use aerostab_io::data_commands::{
    self, COMPARISON_COLUMNS, comparison_columns, validation_summary,
};
use aerostab_io::load;
use aerostab_io::output::write_atomic;
use aerostab_io::record::{ConventionSource, Record, WindConvention};

use crate::plot::write_figure;
use crate::plot::{ValidationFigure, validation_svg};
use crate::{Failure, ValidateArgs, read_source};

/// The record's summary: its rows and gaps, then how it gives the wind direction.
pub(crate) fn record_line(r: &Record) -> String {
    let s = &r.summary;
    let declared = match s.wind_direction_declared_by {
        ConventionSource::File => "declared in the file",
        ConventionSource::Map => "given by --map",
        ConventionSource::FileAndMap => "declared in the file and by --map",
        ConventionSource::Default => "the default: not declared",
    };
    let direction = match s.wind_direction {
        WindConvention::From => "the heading it comes from",
        WindConvention::Toward => "the heading it blows toward",
    };
    let converted = if s.wind_direction_converted {
        "; turned by 180° to the heading it comes from"
    } else {
        ""
    };
    format!(
        "  record: {} rows, {:.2} … {:.2} s, spacing {:.3}–{:.3} s; {} leading rows dropped; \
         yaw missing in {}, roll in {}; {} wind values interpolated; longest gap {:.3} s\n  \
         wind direction: {} ({direction}; {declared}){converted}",
        s.rows,
        s.start_s,
        s.end_s,
        s.min_spacing_s,
        s.max_spacing_s,
        s.leading_rows_dropped,
        s.rows_without_yaw,
        s.rows_without_roll,
        s.wind_values_interpolated,
        s.longest_gap_s,
        s.wind_direction,
    )
}

pub(crate) fn stats_table(v: &Validation) -> String {
    let mut out = String::from(
        "  channel     MAE      RMSE  RMSE/MAE   largest deviation (sim − meas)   range  RMSE/range\n",
    );
    for (name, c) in [("yaw", &v.yaw), ("roll", &v.roll)] {
        out.push_str(&format!(
            "  {name:<6} {:>7.3}°  {:>7.3}°  {:>7.2}   {:>+8.3}° at {:>8.2} s           {:>6.2}°  {:>6.1} %\n",
            c.mae_deg,
            c.rmse_deg,
            c.rmse_over_mae,
            c.max_deviation_deg,
            c.max_deviation_t_s,
            c.measured_range_deg,
            100.0 * c.rmse_share_of_range
        ));
    }
    out
}

/// Writes comparison.csv and the figure into `dir`.
pub(crate) fn write_comparison(
    dir: &Path,
    stem: &str,
    title: &str,
    flight: &MeasuredFlight,
    v: &Validation,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::run(format!("cannot create {}: {e}", dir.display())))?;
    let columns = comparison_columns(flight, v);
    let mut csv = COMPARISON_COLUMNS.join(",");
    csv.push('\n');
    for i in 0..columns[0].len() {
        let row: Vec<String> = columns.iter().map(|c| c[i].to_string()).collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    write_atomic(&dir.join(format!("{stem}.csv")), csv.as_bytes())
        .map_err(|e| Failure::run(format!("cannot write {stem}.csv: {e}")))?;
    let [t, my, sy, _, mr, sr, _] = &columns;
    let svg = validation_svg(&ValidationFigure {
        title,
        t_s: t,
        measured_yaw_deg: my,
        simulated_yaw_deg: sy,
        measured_roll_deg: mr,
        simulated_roll_deg: sr,
    })
    .map_err(|e| Failure::run(e.to_string()))?;
    write_figure(dir, stem, &svg)
}

pub fn validate(args: &ValidateArgs) -> Result<(), Failure> {
    let (name, text) = read_source(&args.config)?;
    let record = data_commands::read_record(&args.record, &args.map)?;
    let config =
        load(&name, &text, &args.config.sets).map_err(|e| Failure::input(e.to_string()))?;
    let v = data_commands::validate(&config, &record)?;
    let record_name = args.record.display().to_string();
    let value = validation_summary(&name, &record_name, &record, &v);
    if let Some(dir) = &args.out {
        write_comparison(
            dir,
            "comparison",
            &format!("{name} against {record_name}"),
            &record.flight,
            &v,
        )?;
        write_atomic(
            &dir.join("validation.json"),
            serde_json::to_string_pretty(&value)
                .unwrap_or_default()
                .as_bytes(),
        )
        .map_err(|e| Failure::run(format!("cannot write validation.json: {e}")))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&value).unwrap_or_default()
        );
    } else {
        println!("aerostab validate — {name} against {record_name}");
        println!("{}", record_line(&record));
        print!("{}", stats_table(&v));
        if let Some(dir) = &args.out {
            println!(
                "wrote {}/comparison.csv, comparison.svg, comparison.png, validation.json",
                dir.display()
            );
        }
    }
    Ok(())
}
