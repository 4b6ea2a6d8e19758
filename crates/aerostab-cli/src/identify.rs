//! `aerostab identify`: configuration values estimated from a flight record
//! by bounded Levenberg–Marquardt on the attitude residual.

use aerostab::identification::Settings;
use aerostab_io::identify::{FreeKey, IdentifyError, Setup, identify as run_identify};
use aerostab_io::output::write_atomic;
use aerostab_io::sweep::Bounds;
use aerostab_io::{KeyPathError, load};
use serde_json::json;

use crate::validate::{read_record, record_line, stats_json, stats_table, write_comparison};
use crate::{Failure, IdentifyArgs, read_source};

pub fn identify(args: &IdentifyArgs) -> Result<(), Failure> {
    let (name, text) = read_source(&args.config)?;
    let record = read_record(&args.record, &args.map)?;
    let bounds: Vec<Bounds> = args
        .bounds
        .iter()
        .map(|b| Bounds::parse("--bounds", b).map_err(|e| Failure::input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let keys: Vec<String> = args
        .free
        .iter()
        .map(|k| k.trim().to_owned())
        .filter(|k| !k.is_empty())
        .collect();
    for Bounds { key, .. } in &bounds {
        if !keys.contains(key) {
            return Err(Failure::input(format!(
                "--bounds {key}: not a --free key (the free keys are {})",
                keys.join(", ")
            )));
        }
    }
    let free: Vec<FreeKey> = keys
        .iter()
        .map(|k| {
            let (lo, hi) = bounds
                .iter()
                .find(|b| &b.key == k)
                .map_or((f64::NEG_INFINITY, f64::INFINITY), |b| (b.lo, b.hi));
            Ok(FreeKey {
                key: k
                    .parse()
                    .map_err(|e: KeyPathError| Failure::input(format!("--free {k}: {e}")))?,
                lo,
                hi,
            })
        })
        .collect::<Result<_, Failure>>()?;
    let loaded = load(&name, &text, &args.config.sets)?;
    let setup = Setup {
        loaded: &loaded,
        text: &text,
        sets: &args.config.sets,
    };
    let settings = Settings::default();
    let result = run_identify(&setup, &free, &record.flight, &settings).map_err(|e| match e {
        IdentifyError::Case(c) => Failure::from(c),
        other => Failure::input(other.to_string()),
    })?;
    let e = &result.estimate;
    // The initial attitude is estimated with the keys (the first sample is noisy).
    let names: Vec<String> = result
        .keys
        .iter()
        .map(ToString::to_string)
        .chain([
            "initial_yaw_offset_deg".to_owned(),
            "initial_roll_offset_deg".to_owned(),
        ])
        .collect();
    let warnings: Vec<String> = e
        .not_identifiable
        .iter()
        .map(|&(i, j, r)| {
            format!(
                "`{}` and `{}` are not separately identifiable from this record (correlation {r:.4}); \
                 their standard errors and intervals do not mean much — free one of them only",
                names[i], names[j]
            )
        })
        .chain(
            e.at_bound
                .iter()
                .enumerate()
                .filter(|(i, b)| **b && *i < keys.len())
                .map(|(i, _)| format!("`{}` ended on its bound", names[i])),
        )
        .chain((!e.converged).then(|| {
            format!("Levenberg–Marquardt stopped without converging: {}", e.termination)
        }))
        .collect();
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let record_name = args.record.display().to_string();
    let estimates: Vec<serde_json::Value> = names
        .iter()
        .enumerate()
        .map(|(i, k)| {
            json!({
                "key": k,
                "start": result.start[i],
                "estimate": e.values[i],
                "standard_error": e.standard_errors[i],
                "interval_95": [e.intervals_95[i].0, e.intervals_95[i].1],
                "at_bound": e.at_bound[i],
            })
        })
        .collect();
    let fit = |v: &aerostab::validation::Validation, ssr: f64| json!({"yaw": stats_json(&v.yaw), "roll": stats_json(&v.roll), "ssr_deg2": ssr});
    let value = json!({
        "source": name,
        "record": record_name,
        "record_summary": record.summary,
        "estimates": estimates,
        "correlation": e.correlation,
        "not_identifiable": e.not_identifiable.iter().map(|&(i, j, r)| json!({"a": names[i], "b": names[j], "correlation": r})).collect::<Vec<_>>(),
        "residual_sigma_deg": e.residual_variance.sqrt(),
        "residuals": e.residuals,
        "evaluations": e.evaluations,
        "termination": e.termination,
        "converged": e.converged,
        "before": fit(&result.before, e.ssr_start),
        "after": fit(&result.after, e.ssr_end),
        "warnings": warnings,
    });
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
