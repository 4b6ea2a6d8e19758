//! `aerostab montecarlo`: many runs per design point in turbulence and with
//! uncertain parameters, summarised with intervals.

use std::path::{Path, PathBuf};

use aerostab::excursions::Excursions;
use aerostab::statistics::{Bootstrap, Estimate};
use aerostab_io::case::{CaseSetup, fingerprint_of, key_paths};
use aerostab_io::montecarlo::{
    McReport, McRunner, RunStatistics, Sensitivity, sampling_name, write_report,
};
use aerostab_io::output::write_atomic;
use aerostab_io::study::{McOptions, StudySpec};
use aerostab_io::sweep::{
    CaseStatus, CsvTable, Plan, Progress, SweepOptions, SweepSummary, read_study, run_sweep,
};
use serde_json::json;

use crate::plot::{IndexBar, Sample, exceedance_svg, histogram_svg, indices_svg, write_figure};
use crate::sweep::{progress_bar, setup};
use crate::{Failure, MonteCarloArgs, SensitivityArgs, StudyArgs, read_source};

/// The most design points drawn in one figure.
const FIGURE_POINTS: usize = 8;

/// The Monte Carlo options of the shared study flags, `runs` per point.
fn mc_options(g: &StudyArgs, runs: usize, dists: &[String]) -> McOptions {
    McOptions {
        runs,
        dists: dists.to_vec(),
        seed: g.seed,
        sampling: g.sampling.clone(),
        after_s: g.after,
        beta_limit_deg: g.beta_limit,
        roll_limit_deg: g.roll_limit,
        bootstrap: g.bootstrap,
        level: g.level,
    }
}

/// A run's values of output `name`, by design point.
fn by_point(table: &CsvTable, runs: usize, name: &str) -> Vec<Vec<f64>> {
    let Some(c) = table.columns.iter().position(|n| n == name) else {
        return Vec::new();
    };
    table
        .rows
        .chunks(runs)
        .map(|rows| {
            rows.iter()
                .filter(|r| r.status == CaseStatus::Ok)
                .filter_map(|r| r.values[c])
                .collect()
        })
        .collect()
}

/// A design point's label: its keys and values, or "the configuration".
fn point_label(report: &McReport, p: usize) -> String {
    let design = &report.points[p].design;
    if design.is_empty() {
        "the configuration".to_owned()
    } else {
        design
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn figures(
    dir: &Path,
    table: &CsvTable,
    report: &McReport,
    limits: &[(String, f64)],
) -> Result<(), Failure> {
    for (name, label) in [
        ("max_abs_roll_deg", "max |φ| over the run, deg"),
        ("max_abs_beta_deg", "max |β| over the run, deg"),
    ] {
        let values = by_point(table, report.runs_per_point, name);
        let samples: Vec<Sample> = values
            .iter()
            .take(FIGURE_POINTS)
            .enumerate()
            .map(|(p, v)| Sample {
                label: point_label(report, p),
                values: v,
            })
            .collect();
        let limit = limits.iter().find(|(n, _)| n == name).map(|(_, l)| *l);
        let svg = histogram_svg(&format!("Distribution of {label}"), label, &samples, limit)
            .map_err(|e| Failure::run(e.to_string()))?;
        write_figure(dir, &format!("histogram_{name}"), &svg)?;
        let svg = exceedance_svg(&format!("Exceedance of {label}"), label, &samples, limit)
            .map_err(|e| Failure::run(e.to_string()))?;
        write_figure(dir, &format!("exceedance_{name}"), &svg)?;
    }
    Ok(())
}

fn print_report(report: &McReport) {
    let pct = report.level * 100.0;
    for (p, point) in report.points.iter().enumerate() {
        println!(
            "design point {p}: {} — {} runs, {} failed",
            point_label(report, p),
            point.completed,
            point.failed
        );
        println!(
            "  {:<26} {:>10} {:>10} {:>10} {:>10} {:>23} {:>10}",
            "output",
            "mean",
            "sd",
            "p5",
            "p50",
            format!("p95 [{pct:.0} % interval]"),
            "p99"
        );
        for o in &point.outputs {
            if !Excursions::NAMES.contains(&o.name.as_str()) {
                continue;
            }
            let Some(s) = &o.summary else { continue };
            println!(
                "  {:<26} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} [{:.4}, {:.4}] {:>10.4}",
                o.name,
                s.mean.value,
                s.sd.value,
                s.p5.value,
                s.p50.value,
                s.p95.value,
                s.p95.interval.low,
                s.p95.interval.high,
                s.p99.value
            );
        }
        for (name, e) in &point.exceedance {
            println!(
                "  P({name} > {}) = {:.4} ({} of {}); {pct:.0} % Wilson [{:.4}, {:.4}], \
                 Clopper–Pearson [{:.4}, {:.4}]",
                e.limit,
                e.probability,
                e.exceeded,
                e.runs,
                e.wilson.low,
                e.wilson.high,
                e.clopper_pearson.low,
                e.clopper_pearson.high
            );
        }
        if !point.convergence.is_empty() {
            println!("  convergence (estimate [{pct:.0} % interval] after n runs):");
            for c in &point.convergence {
                let cells: Vec<String> = c
                    .rows
                    .iter()
                    .map(|r| {
                        format!(
                            "n={}: {:.4} [{:.4}, {:.4}]",
                            r.runs, r.value, r.interval.low, r.interval.high
                        )
                    })
                    .collect();
                println!("    {:<32} {}", c.quantity, cells.join("  "));
            }
        }
    }
}

/// Where a study runs and how.
struct Place<'a> {
    out: &'a Path,
    threads: Option<usize>,
    resume: bool,
    /// The options besides the configuration that make the study (fingerprinted).
    options: String,
}

/// Runs every case of `plan` with the study runner, then reads the rows back.
fn run_study(
    setup: &CaseSetup,
    plan: &Plan,
    runs: usize,
    statistics: RunStatistics,
    place: &Place,
) -> Result<(SweepSummary, CsvTable), Failure> {
    let keys = key_paths(&plan.keys()).map_err(|e| Failure::input(e.to_string()))?;
    setup.check_keys(&keys, &plan.values(0))?;
    std::fs::create_dir_all(place.out)
        .map_err(|e| Failure::run(format!("cannot create {}: {e}", place.out.display())))?;
    let runner = McRunner {
        setup: setup.clone().with_origin("--dist/--vary"),
        keys,
        runs,
        statistics,
    };
    let bar = progress_bar(plan.len() as u64);
    let options = SweepOptions {
        out_dir: place.out,
        threads: place.threads,
        resume: place.resume,
        fingerprint: format!("{}-{}", setup.fingerprint(), fingerprint_of(&place.options)),
        cancel: None,
    };
    let summary = run_sweep(plan, &runner, &options, &|p: Progress| {
        bar.set_position(p.done as u64);
    })
    .map_err(|e| Failure::run(e.to_string()))?;
    bar.finish_and_clear();
    let table = read_study(place.out).map_err(|e| Failure::run(e.to_string()))?;
    Ok((summary, table))
}

pub fn montecarlo(args: &MonteCarloArgs) -> Result<(), Failure> {
    let (name, text) = read_source(&args.config)?;
    let spec = StudySpec {
        name,
        text,
        sets: args.config.sets.clone(),
        vary: args.vary.clone(),
        zip: args.zip,
        montecarlo: Some(mc_options(&args.study, args.runs, &args.dists)),
    };
    let study = spec.prepare()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/montecarlo"));
    let bar = progress_bar(study.plan.len() as u64);
    let summary = study.run(
        &out,
        args.study.threads,
        args.study.resume,
        None,
        &|p: Progress| bar.set_position(p.done as u64),
    )?;
    bar.finish_and_clear();
    let table = read_study(&out).map_err(|e| Failure::run(e.to_string()))?;
    let (Some(report), Some(mc)) = (study.summarise(&table)?, &study.montecarlo) else {
        return Err(Failure::run("a Monte Carlo study without its plan"));
    };
    write_report(&report, &out).map_err(|e| Failure::run(e.to_string()))?;
    figures(&out, &table, &report, &mc.limits)?;
    if args.study.json {
        let mut value = summary.to_json();
        value["report"] = report.to_json();
        println!(
            "{}",
            serde_json::to_string_pretty(&value).unwrap_or_default()
        );
    } else {
        print_report(&report);
        println!(
            "{} runs ({} design points × {}): {} run, {} already done, {} failed\n\
             wrote {}, {}, summary.csv, exceedance.csv, convergence.csv, summary.json and the \
             histogram_*/exceedance_* figures in {}",
            summary.total,
            mc.study.points(),
            args.runs,
            summary.ran,
            summary.skipped,
            summary.failed,
            summary.csv_path.display(),
            summary.parquet_path.display(),
            out.display()
        );
    }
    Ok(())
}

/// One index as JSON: value and interval.
fn estimate_json(e: &Estimate) -> serde_json::Value {
    json!({"value": e.value, "interval": [e.interval.low, e.interval.high]})
}

pub fn sensitivity(args: &SensitivityArgs) -> Result<(), Failure> {
    let setup = setup(&args.config)?;
    let c = mc_options(&args.study, 0, &args.dists).check(&setup)?;
    let study = Sensitivity {
        base_samples: args.samples,
        seed: args.study.seed,
        uncertain: c.uncertain,
        design: c.sampling,
        turbulence: c.turbulence,
    };
    let plan = study.plan().map_err(|e| Failure::input(e.to_string()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/sensitivity"));
    let place = Place {
        out: &out,
        threads: args.study.threads,
        resume: args.study.resume,
        options: format!(
            "sensitivity samples={} seed={} sampling={} after={} beta_limit={:?} \
             roll_limit={:?} dists={:?}",
            args.samples,
            args.study.seed,
            sampling_name(c.sampling),
            args.study.after,
            args.study.beta_limit,
            args.study.roll_limit,
            args.dists
        ),
    };
    let (summary, table) = run_study(&setup, &plan, plan.len(), c.statistics, &place)?;
    let bootstrap = Bootstrap {
        resamples: args.study.bootstrap,
        level: args.study.level,
        seed: args.study.seed,
    };
    let indices = study
        .indices(&table, &c.limits, &bootstrap)
        .map_err(|e| Failure::run(e.to_string()))?;
    let inputs = study.inputs();
    let wanted: Vec<String> = if args.outputs.is_empty() {
        let mut w = vec!["max_abs_roll_deg".to_owned(), "rms_roll_deg".to_owned()];
        w.extend(c.limits.iter().map(|(n, l)| format!("P({n} > {l})")));
        w
    } else {
        args.outputs.clone()
    };
    if let Some(w) = wanted
        .iter()
        .find(|w| !indices.iter().any(|(n, _)| n == *w))
    {
        let names: Vec<&str> = indices.iter().map(|(n, _)| n.as_str()).collect();
        return Err(Failure::input(format!(
            "--output {w}: no such output; the outputs are {}",
            names.join(", ")
        )));
    }
    // indices.csv: every output's indices, or why they are undefined.
    let mut csv = String::from(
        "output,input,first_order,first_order_low,first_order_high,total,total_low,total_high,\
         variance,groups_used,groups_dropped,note\n",
    );
    let mut json_outputs = serde_json::Map::new();
    for (name, result) in &indices {
        match result {
            Ok(ix) => {
                for (i, input) in inputs.iter().enumerate() {
                    let (f, t) = (&ix.first_order[i], &ix.total[i]);
                    csv.push_str(&format!(
                        "\"{name}\",{input},{},{},{},{},{},{},{},{},{},\n",
                        f.value,
                        f.interval.low,
                        f.interval.high,
                        t.value,
                        t.interval.low,
                        t.interval.high,
                        ix.variance,
                        ix.groups_used,
                        ix.dropped_groups.len()
                    ));
                }
                json_outputs.insert(
                    name.clone(),
                    json!({
                        "variance": ix.variance,
                        "groups_used": ix.groups_used,
                        "groups_dropped": ix.dropped_groups.len(),
                        "inputs": inputs.iter().enumerate().map(|(i, input)| json!({
                            "input": input,
                            "first_order": estimate_json(&ix.first_order[i]),
                            "total": estimate_json(&ix.total[i]),
                        })).collect::<Vec<_>>(),
                    }),
                );
            }
            Err(e) => {
                csv.push_str(&format!("\"{name}\",,,,,,,,,,,\"{e}\"\n"));
                json_outputs.insert(name.clone(), json!({"undefined": e.to_string()}));
            }
        }
    }
    let io = |e: std::io::Error| Failure::run(format!("cannot write in {}: {e}", out.display()));
    write_atomic(&out.join("indices.csv"), csv.as_bytes()).map_err(io)?;
    let report = json!({
        "cases": summary.total,
        "ran": summary.ran,
        "skipped_resumed": summary.skipped,
        "failed": summary.failed,
        "base_samples": args.samples,
        "inputs": inputs,
        "level": args.study.level,
        "outputs": json_outputs,
    });
    let text = serde_json::to_string_pretty(&report).unwrap_or_default() + "\n";
    write_atomic(&out.join("indices.json"), text.as_bytes()).map_err(io)?;
    for (k, w) in wanted.iter().enumerate() {
        let Some((_, Ok(ix))) = indices.iter().find(|(n, _)| n == w) else {
            continue;
        };
        let bars: Vec<IndexBar> = inputs
            .iter()
            .enumerate()
            .map(|(i, input)| {
                let (f, t) = (&ix.first_order[i], &ix.total[i]);
                IndexBar {
                    name: input.clone(),
                    first: (f.value, f.interval.low, f.interval.high),
                    total: (t.value, t.interval.low, t.interval.high),
                }
            })
            .collect();
        let svg = indices_svg(&format!("Sobol indices of {w}"), &bars)
            .map_err(|e| Failure::run(e.to_string()))?;
        write_figure(&out, &format!("indices_{k}"), &svg)?;
    }
    if args.study.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        );
        return Ok(());
    }
    let pct = args.study.level * 100.0;
    let width = inputs
        .iter()
        .map(|i| i.chars().count())
        .max()
        .unwrap_or(5)
        .max(5);
    for (k, w) in wanted.iter().enumerate() {
        let Some((_, result)) = indices.iter().find(|(n, _)| n == w) else {
            continue;
        };
        match result {
            Ok(ix) => {
                println!(
                    "{w} (variance {:.4e}, {} groups{}), figure indices_{k}.svg:",
                    ix.variance,
                    ix.groups_used,
                    if ix.dropped_groups.is_empty() {
                        String::new()
                    } else {
                        format!(", {} dropped for a failed run", ix.dropped_groups.len())
                    }
                );
                println!(
                    "  {:<width$} {:>26} {:>26}",
                    "input",
                    format!("S_i [{pct:.0} %]"),
                    format!("S_Ti [{pct:.0} %]")
                );
                for (i, input) in inputs.iter().enumerate() {
                    let (f, t) = (&ix.first_order[i], &ix.total[i]);
                    println!(
                        "  {:<width$} {:>8.4} [{:>7.4}, {:>7.4}] {:>8.4} [{:>7.4}, {:>7.4}]",
                        input,
                        f.value,
                        f.interval.low,
                        f.interval.high,
                        t.value,
                        t.interval.low,
                        t.interval.high
                    );
                }
            }
            Err(e) => println!("{w}: indices undefined: {e}"),
        }
    }
    println!(
        "{} runs (N = {} × {} points per group): {} run, {} already done, {} failed\n\
         wrote {}, {}, indices.csv and indices.json in {}",
        summary.total,
        args.samples,
        inputs.len() + 2,
        summary.ran,
        summary.skipped,
        summary.failed,
        summary.csv_path.display(),
        summary.parquet_path.display(),
        out.display()
    );
    Ok(())
}
