//! `aerostab fit` and `aerostab fit compare`: a coefficient polynomial from
//! CFD data, as a TOML snippet for `[aero]`, and the difference of two
//! coefficient curves (paper Section 3.1, Tables 6–7, Figure 5).

use std::path::Path;

use aerostab::coefficients::{Coefficient, VariableUnit};
use aerostab::fitting::{self, Comparison, Fit, MAX_COMPARE_POINTS, NEAR_ZERO_FRACTION};
use aerostab_io::aero_data::{AeroData, FoamCase};
use aerostab_io::coefficient_toml::read_reference;
use aerostab_io::data_commands::{self, CV_RULE, CommandError, FitRequest, Fitted};
use aerostab_io::output::write_atomic;
use serde_json::json;

use crate::plot::write_figure;
use crate::plot::{comparison_svg, fit_svg};
use crate::{CompareArgs, Failure, FitArgs};

/// Points of the fitted curve in the figure.
const CURVE_POINTS: usize = 201;
/// Rows of the comparison table printed (the JSON has every grid point).
const TABLE_ROWS: usize = 11;

/// The paper's caveat to Figure 5.
const CAVEAT: &str = "where the baseline is near zero the relative difference is not the \
measure (it grows without bound as the baseline crosses zero); judge those x by the absolute \
difference";

/// The data commands' refusals keep their exit codes: 2 for input, 1 for a run.
impl From<CommandError> for Failure {
    fn from(e: CommandError) -> Self {
        match e {
            CommandError::Run(m) => Failure::run(m),
            other => Failure::input(other.to_string()),
        }
    }
}

/// `aerostab fit`.
pub fn fit(args: &FitArgs) -> Result<(), Failure> {
    let request = FitRequest {
        data: args.data.as_deref(),
        x: args.x.as_deref(),
        y: args.y.as_deref(),
        weights: args.weights.as_deref(),
        order: &args.order,
        odd: args.odd,
        through_origin: args.through_origin,
        unit: &args.unit,
        key: &args.key,
        moment: args.moment,
        dynamic_pressure_pa: args.dynamic_pressure_pa,
        volume_m3: args.volume_m3,
        openfoam: args.openfoam.as_deref(),
        map: args.map.as_deref(),
        pattern: args.pattern.as_deref(),
        column: args.column.as_deref(),
        last: args.last,
    };
    let fitted = data_commands::fit(&request)?;
    let Fitted {
        source,
        data,
        cases,
        fit: f,
        unit,
        x_name,
        y_name,
        terms,
        snippet,
        summary,
    } = &fitted;
    if let Some(dir) = &args.out {
        write_fit_outputs(dir, snippet, f, data, x_name, y_name, *unit)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(summary).unwrap_or_default()
        );
    } else {
        print_fit(source, x_name, y_name, *unit, terms, f, cases, snippet);
        if let Some(dir) = &args.out {
            println!("wrote {}/fit.toml, fit.svg, fit.png", dir.display());
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn print_fit(
    source: &str,
    x_name: &str,
    y_name: &str,
    unit: VariableUnit,
    terms: &str,
    f: &Fit,
    cases: &[FoamCase],
    snippet: &str,
) {
    let s = &f.statistics;
    let u = unit.symbol();
    println!(
        "aerostab fit — {y_name} against {x_name} ({u}) from {source}, {} points",
        s.n
    );
    for c in cases {
        let file = c.file.strip_prefix(&c.case).unwrap_or(&c.file);
        let name = c.case.file_name().map_or(c.case.as_os_str(), |n| n);
        println!(
            "  case {}: x = {} {u}, {y_name} = {:.6e} ({})",
            name.to_string_lossy(),
            c.x,
            c.y,
            file.display()
        );
    }
    println!(
        "  order {} ({terms}), fit range [{}, {}] {u}",
        f.order, f.fit_range.0, f.fit_range.1
    );
    if let Some(cv) = &f.cross_validation {
        println!(
            "order by {}-fold cross-validation: {CV_RULE} (lowest at order {})",
            cv.folds, cv.best_order
        );
        println!("  order   CV RMSE      ± SE         training RMSE");
        for r in &cv.rows {
            let mark = if r.order == cv.chosen_order {
                "  ← chosen"
            } else {
                ""
            };
            println!(
                "  {:>5}   {:<11.4e}  {:<11.4e}  {:.4e}{mark}",
                r.order, r.cv_rmse, r.cv_rmse_se, r.training_rmse
            );
        }
    }
    println!("coefficients (x in {u}) ± standard error");
    for (k, (a, se)) in f.coefficients.iter().zip(&f.standard_errors).enumerate() {
        if *a == 0.0 && *se == 0.0 {
            println!("  a{k}   0 (not fitted)");
        } else {
            println!("  a{k}  {a:>12.5e} ± {se:.2e}");
        }
    }
    println!("fit (unweighted, on the data)");
    println!("  MAE            {:.4e}", s.mae);
    println!("  RMSE           {:.4e}", s.rmse);
    println!("  R²             {:.6}", s.r_squared);
    println!(
        "  largest error  {:.4e} at {x_name} = {} {u}",
        s.max_abs_error, s.max_error_x
    );
    println!("paste into the configuration:\n");
    print!("{snippet}");
    println!();
}

fn write_fit_outputs(
    dir: &Path,
    snippet: &str,
    f: &Fit,
    data: &AeroData,
    x_name: &str,
    y_name: &str,
    unit: VariableUnit,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::run(format!("cannot create {}: {e}", dir.display())))?;
    write_atomic(&dir.join("fit.toml"), snippet.as_bytes())
        .map_err(|e| Failure::run(format!("cannot write fit.toml: {e}")))?;
    let (lo, hi) = f.fit_range;
    let curve: Vec<(f64, f64)> = (0..CURVE_POINTS)
        .map(|i| {
            let x = lo + (hi - lo) * i as f64 / (CURVE_POINTS - 1) as f64;
            (x, f.eval(x))
        })
        .collect();
    let points: Vec<(f64, f64)> = data.x.iter().copied().zip(data.y.iter().copied()).collect();
    let residuals: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x, f.eval(x) - y)).collect();
    let title = format!(
        "{y_name}: order-{} fit, RMSE {:.3e}, R² {:.5}",
        f.order, f.statistics.rmse, f.statistics.r_squared
    );
    let x_label = format!("{x_name} ({})", unit.symbol());
    let svg = fit_svg(&title, &x_label, y_name, &points, &curve, &residuals)
        .map_err(|e| Failure::run(e.to_string()))?;
    write_figure(dir, "fit", &svg)
}

/// `aerostab fit compare A B`.
///
/// `--points` takes 2 ..= [`MAX_COMPARE_POINTS`] (100 000): a comparison drawn
/// on a figure or tabulated needs no more, and a grid of 10⁹ points would ask
/// for tens of GB and abort instead of answering.
pub fn compare(args: &CompareArgs) -> Result<(), Failure> {
    if !(2..=MAX_COMPARE_POINTS).contains(&args.points) {
        return Err(Failure::input(format!(
            "--points {}: expected 2 to {MAX_COMPARE_POINTS} grid points (a curve comparison drawn on a figure or tabulated needs no more)",
            args.points
        )));
    }
    let read = |r: &str| read_reference(r).map_err(|e| Failure::input(e.to_string()));
    let (key_a, a) = read(&args.a)?;
    let (key_b, b) = read(&args.b)?;
    let (a_lo, a_hi) = a.fit_range();
    let (b_lo, b_hi) = b.fit_range();
    let lo = args.from.unwrap_or(a_lo.max(b_lo));
    let hi = args.to.unwrap_or(a_hi.min(b_hi));
    if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
        return Err(Failure::input(format!(
            "no range to compare over: [{lo}, {hi}] (the fit ranges are [{a_lo}, {a_hi}] and [{b_lo}, {b_hi}]; give --from and --to)"
        )));
    }
    for (name, c) in [(&args.a, &a), (&args.b, &b)] {
        if c.excursion(lo) > 0.0 || c.excursion(hi) > 0.0 {
            let (l, h) = c.fit_range();
            eprintln!(
                "warning: {name} is evaluated outside its fit range [{l}, {h}] (the comparison extrapolates it)"
            );
        }
    }
    let c =
        fitting::compare(&a, &b, lo, hi, args.points).map_err(|e| Failure::input(e.to_string()))?;
    let u = a.unit().symbol();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::run(format!("cannot create {}: {e}", dir.display())))?;
        let pts: Vec<(f64, f64, f64, bool)> = c
            .points
            .iter()
            .map(|p| (p.x, p.absolute, p.relative, p.relative_reliable))
            .collect();
        let svg = comparison_svg(
            &format!("{} against baseline {}", args.b, args.a),
            &format!("x ({u})"),
            &pts,
        )
        .map_err(|e| Failure::run(e.to_string()))?;
        write_figure(dir, "compare", &svg)?;
    }
    if args.json {
        let value = json!({
            "baseline": {"reference": args.a, "key": key_a},
            "other": {"reference": args.b, "key": key_b},
            "variable_unit": u,
            "range": [lo, hi],
            "near_zero_fraction": NEAR_ZERO_FRACTION,
            "near_zero_threshold": c.near_zero_threshold,
            "max_abs_difference": c.max_absolute.0,
            "max_abs_difference_at_x": c.max_absolute.1,
            "rms_abs_difference": c.rms_absolute,
            "max_rel_difference": c.max_relative.map(|m| m.0),
            "max_rel_difference_at_x": c.max_relative.map(|m| m.1),
            "caveat": CAVEAT,
            "points": c.points.iter().map(|p| json!({
                "x": p.x,
                "baseline": p.baseline,
                "other": p.other,
                "abs_difference": p.absolute,
                "rel_difference": if p.relative_reliable { Some(p.relative) } else { None },
                "rel_reliable": p.relative_reliable,
            })).collect::<Vec<_>>(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&value).unwrap_or_default()
        );
    } else {
        print_comparison(args, &a, &c, lo, hi);
        if let Some(dir) = &args.out {
            println!("wrote {}/compare.svg, compare.png", dir.display());
        }
    }
    Ok(())
}

fn print_comparison(args: &CompareArgs, a: &Coefficient, c: &Comparison, lo: f64, hi: f64) {
    let u = a.unit().symbol();
    println!(
        "aerostab fit compare — C_b = {} against the baseline C_a = {}",
        args.b, args.a
    );
    println!("  over [{lo}, {hi}] {u}, {} points", c.points.len());
    println!("  x ({u})     C_a           C_b           C_b − C_a     relative");
    let n = c.points.len();
    let rows = TABLE_ROWS.min(n);
    for i in 0..rows {
        let p = &c.points[i * (n - 1) / (rows - 1).max(1)];
        let rel = if p.relative_reliable {
            format!("{:+.2} %", 100.0 * p.relative)
        } else {
            "— (baseline near 0)".to_owned()
        };
        println!(
            "  {:<9}  {:<+12.5e}  {:<+12.5e}  {:<+12.4e}  {rel}",
            format!("{}", p.x),
            p.baseline,
            p.other,
            p.absolute
        );
    }
    println!(
        "largest |C_b − C_a|   {:.4e} at x = {} {u} (RMS {:.4e})",
        c.max_absolute.0, c.max_absolute.1, c.rms_absolute
    );
    match c.max_relative {
        Some((r, x)) => println!(
            "largest |relative|    {:.2} % at x = {x} {u}, where |C_a| ≥ {:.3e} ({} % of its largest)",
            100.0 * r,
            c.near_zero_threshold,
            100.0 * NEAR_ZERO_FRACTION
        ),
        None => println!("largest |relative|    none: the baseline is near zero everywhere"),
    }
    let marked = c.points.iter().filter(|p| !p.relative_reliable).count();
    println!(
        "note: {CAVEAT}. {marked} of {n} points have |C_a| < {:.3e} and no relative value.",
        c.near_zero_threshold
    );
}
