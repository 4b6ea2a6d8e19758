//! `aerostab fit` and `aerostab fit compare`: a coefficient polynomial from
//! CFD data, as a TOML snippet for `[aero]`, and the difference of two
//! coefficient curves (paper Section 3.1, Tables 6–7, Figure 5).

use std::path::Path;

use aerostab::coefficients::{Coefficient, VariableUnit};
use aerostab::fitting::{
    self, Comparison, Fit, FitOptions, MAX_COMPARE_POINTS, NEAR_ZERO_FRACTION, Order,
};
use aerostab_io::aero_data::{self, AeroData, CaseMap, CsvColumns, FoamCase, FoamSelection};
use aerostab_io::coefficient_toml::{AERO_KEYS, polynomial_snippet, read_reference};
use aerostab_io::output::write_atomic;
use serde_json::json;

use crate::plot::write_figure;
use crate::plot::{comparison_svg, fit_svg};
use crate::{CompareArgs, Failure, FitArgs};

/// Points of the fitted curve in the figure.
const CURVE_POINTS: usize = 201;
/// Rows of the comparison table printed (the JSON has every grid point).
const TABLE_ROWS: usize = 11;

/// The rule `order auto` follows, as printed.
const CV_RULE: &str = "the smallest order whose CV RMSE is within one standard error of the lowest";
/// The paper's caveat to Figure 5.
const CAVEAT: &str = "where the baseline is near zero the relative difference is not the \
measure (it grows without bound as the baseline crosses zero); judge those x by the absolute \
difference";

fn parse_unit(s: &str) -> Result<VariableUnit, Failure> {
    match s {
        "deg" => Ok(VariableUnit::Deg),
        "rad" => Ok(VariableUnit::Rad),
        "deg_s" => Ok(VariableUnit::DegS),
        "rad_s" => Ok(VariableUnit::RadS),
        _ => Err(Failure::input(format!(
            "--unit {s}: expected deg, rad, deg_s or rad_s"
        ))),
    }
}

fn parse_order(s: &str) -> Result<Order, Failure> {
    if s == "auto" {
        return Ok(Order::Auto);
    }
    s.parse::<usize>()
        .ok()
        .filter(|&n| n >= 1)
        .map(Order::Fixed)
        .ok_or_else(|| Failure::input(format!("--order {s}: expected a whole number ≥ 1 or auto")))
}

/// The data to fit, and the OpenFOAM cases it came from (if any).
fn read_data(args: &FitArgs) -> Result<(String, AeroData, Vec<FoamCase>), Failure> {
    let input = |e: aero_data::AeroDataError| Failure::input(e.to_string());
    let (source, mut data, cases) = match (&args.data, &args.openfoam) {
        (Some(_), Some(_)) => {
            return Err(Failure::input(
                "give either a CSV file or --openfoam DIR, not both",
            ));
        }
        (None, None) => {
            return Err(Failure::input(
                "no data: give a CSV file (with --x and --y) or --openfoam DIR",
            ));
        }
        (Some(path), None) => {
            let (Some(x), Some(y)) = (&args.x, &args.y) else {
                return Err(Failure::input("a CSV file needs --x COLUMN and --y COLUMN"));
            };
            let columns = CsvColumns {
                x,
                y,
                weights: args.weights.as_deref(),
            };
            let data = aero_data::read_csv(path, &columns).map_err(input)?;
            (path.display().to_string(), data, Vec::new())
        }
        (None, Some(root)) => {
            let map = match (&args.map, &args.pattern) {
                (Some(file), None) => CaseMap::File(file.clone()),
                (None, Some(pattern)) => CaseMap::Pattern(pattern.clone()),
                _ => {
                    return Err(Failure::input(
                        "--openfoam needs one of --map FILE (case,x) or --pattern PAT (e.g. beta_{x})",
                    ));
                }
            };
            let column = args.column.as_deref().ok_or_else(|| {
                Failure::input("--openfoam needs --column NAME (e.g. CmYaw or moment:total_z)")
            })?;
            let last = args.last.ok_or_else(|| {
                Failure::input(
                    "--openfoam needs --last N: the rows averaged at the end of each case",
                )
            })?;
            if args.weights.is_some() {
                return Err(Failure::input("--weights is for CSV data"));
            }
            let selection = FoamSelection { column, last };
            let (data, cases) = aero_data::read_openfoam(root, &map, &selection).map_err(input)?;
            (root.display().to_string(), data, cases)
        }
    };
    match (args.moment, args.dynamic_pressure_pa, args.volume_m3) {
        (true, Some(q), Some(v)) => data.moments_to_coefficients(q, v).map_err(input)?,
        (true, _, _) => {
            return Err(Failure::input(
                "--moment needs --dynamic-pressure-pa Q and --volume-m3 V (C = M / (q V))",
            ));
        }
        (false, None, None) => {}
        (false, _, _) => {
            return Err(Failure::input(
                "--dynamic-pressure-pa and --volume-m3 convert moments: add --moment",
            ));
        }
    }
    Ok((source, data, cases))
}

/// `aerostab fit`.
pub fn fit(args: &FitArgs) -> Result<(), Failure> {
    let unit = parse_unit(&args.unit)?;
    let order = parse_order(&args.order)?;
    if !AERO_KEYS.contains(&args.key.as_str()) {
        return Err(Failure::input(format!(
            "--key {}: expected one of {}",
            args.key,
            AERO_KEYS.join(", ")
        )));
    }
    let (source, data, cases) = read_data(args)?;
    let options = FitOptions {
        order,
        odd_only: args.odd,
        through_origin: args.through_origin,
    };
    let f = fitting::fit(&data.x, &data.y, data.weights.as_deref(), &options)
        .map_err(|e| Failure::input(format!("{source}: {e}")))?;

    let x_name = args.x.clone().unwrap_or_else(|| "x".to_owned());
    let y_name = args
        .y
        .clone()
        .or_else(|| args.column.clone())
        .unwrap_or_else(|| "C".to_owned());
    let terms = match (args.odd, args.through_origin) {
        (true, _) => "odd terms",
        (false, true) => "no a0",
        (false, false) => "all terms",
    };
    let s = &f.statistics;
    let comment = vec![
        format!(
            "aerostab fit: {y_name} against {x_name} from {source}, {} points",
            s.n
        ),
        format!(
            "order {} ({terms}); MAE {:.4e}, RMSE {:.4e}, R² {:.6}",
            f.order, s.mae, s.rmse, s.r_squared
        ),
    ];
    let snippet = polynomial_snippet(&args.key, &f.coefficients, unit, f.fit_range, &comment);
    // A fit the coefficient model would refuse (non-finite terms) is a failed run.
    Coefficient::polynomial(f.coefficients.clone(), unit, f.fit_range)
        .map_err(|e| Failure::run(format!("the fitted coefficient is not usable: {e}")))?;

    let cv_json = f.cross_validation.as_ref().map(|cv| {
        json!({
            "folds": cv.folds,
            "rule": CV_RULE,
            "best_order": cv.best_order,
            "chosen_order": cv.chosen_order,
            "rows": cv.rows.iter().map(|r| json!({
                "order": r.order,
                "cv_rmse": r.cv_rmse,
                "cv_rmse_se": r.cv_rmse_se,
                "training_rmse": r.training_rmse,
            })).collect::<Vec<_>>(),
        })
    });
    let summary = json!({
        "source": source,
        "x_column": x_name,
        "y_column": y_name,
        "variable_unit": unit.symbol(),
        "key": args.key,
        "order": f.order,
        "odd_only": args.odd,
        "through_origin": args.through_origin,
        "weighted": data.weights.is_some(),
        "coefficients": f.coefficients,
        "standard_errors": f.standard_errors,
        "fit_range": [f.fit_range.0, f.fit_range.1],
        "statistics": {
            "n": s.n,
            "mae": s.mae,
            "rmse": s.rmse,
            "r_squared": s.r_squared,
            "max_abs_error": s.max_abs_error,
            "max_error_at_x": s.max_error_x,
        },
        "cross_validation": cv_json,
        "cases": cases.iter().map(|c| json!({
            "case": c.case.display().to_string(),
            "x": c.x,
            "y": c.y,
            "file": c.file.display().to_string(),
        })).collect::<Vec<_>>(),
        "toml": snippet,
    });

    if let Some(dir) = &args.out {
        write_fit_outputs(dir, &snippet, &f, &data, &x_name, &y_name, unit)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        );
    } else {
        print_fit(&source, &x_name, &y_name, unit, terms, &f, &cases, &snippet);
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
