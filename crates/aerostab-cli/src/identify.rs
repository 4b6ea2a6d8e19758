//! `aerostab identify`: configuration values estimated from a flight record
//! by bounded Levenberg–Marquardt on the attitude residual.

use aerostab_io::data_commands::{self, Identification, free_keys, read_record};
use aerostab_io::identify::Setup;
use aerostab_io::load;
use aerostab_io::output::write_atomic;

use crate::validate::{record_line, stats_table, write_comparison};
use crate::{Failure, IdentifyArgs, read_source};

pub fn identify(args: &IdentifyArgs) -> Result<(), Failure> {
    let (name, text) = read_source(&args.config)?;
    let record = read_record(&args.record, &args.map)?;
    let free = free_keys(&args.free, &args.bounds)?;
    let loaded = load(&name, &text, &args.config.sets)?;
    let setup = Setup {
        loaded: &loaded,
        text: &text,
        sets: &args.config.sets,
    };
    let identification = data_commands::identify(&setup, &free, &record.flight)?;
    for w in &identification.warnings {
        eprintln!("warning: {w}");
    }
    let record_name = args.record.display().to_string();
    let value = identification.summary(&name, &record_name, &record);
    let Identification {
        identified: result,
        names,
        ..
    } = &identification;
    let e = &result.estimate;
    if let Some(dir) = &args.out {
        write_comparison(
            dir,
            "comparison",
            &format!("{name} identified against {record_name}"),
            &record.flight,
            &result.after,
        )?;
        fn io(f: &'static str) -> impl Fn(std::io::Error) -> Failure {
            move |err| Failure::run(format!("cannot write {f}: {err}"))
        }
        write_atomic(
            &dir.join("identified.toml"),
            result.updated_config.as_bytes(),
        )
        .map_err(io("identified.toml"))?;
        write_atomic(
            &dir.join("identification.json"),
            serde_json::to_string_pretty(&value)
                .unwrap_or_default()
                .as_bytes(),
        )
        .map_err(io("identification.json"))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&value).unwrap_or_default()
        );
        return Ok(());
    }
    println!("aerostab identify — {name} against {record_name}");
    println!("{}", record_line(&record));
    println!(
        "  Levenberg–Marquardt: {} ({} model runs), {} residuals, residual σ {:.4}°",
        e.termination,
        e.evaluations,
        e.residuals,
        e.residual_variance.sqrt()
    );
    println!(
        "  {:<40} {:>13} {:>13} {:>12}   95 % interval",
        "key", "start", "estimate", "std error"
    );
    for (i, k) in names.iter().enumerate() {
        println!(
            "  {k:<40} {:>13.6e} {:>13.6e} {:>12.3e}   [{:.6e}, {:.6e}]",
            result.start[i],
            e.values[i],
            e.standard_errors[i],
            e.intervals_95[i].0,
            e.intervals_95[i].1
        );
    }
    if names.len() > 1 {
        println!("  correlation");
        for (i, row) in e.correlation.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|r| format!("{r:>8.4}")).collect();
            println!("    {:<38} {}", names[i], cells.join(" "));
        }
    }
    println!("before (start values)");
    print!("{}", stats_table(&result.before));
    println!("after");
    print!("{}", stats_table(&result.after));
    if let Some(dir) = &args.out {
        println!(
            "wrote {}/identified.toml, identification.json, comparison.csv, comparison.svg, comparison.png",
            dir.display()
        );
    }
    Ok(())
}
