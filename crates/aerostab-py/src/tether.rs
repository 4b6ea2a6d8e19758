//! `catenary`: the statics of one tether line (docs/model.md §22).

use aerostab::tether::{Catenary, TetherError, TetherLine};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{config_error, run_error};

fn tether_error(e: TetherError) -> PyErr {
    match e {
        TetherError::NoConvergence { .. } => run_error(e.to_string()),
        other => config_error(other.to_string()),
    }
}

/// The elastic catenary of a line of unstretched length `length_m`, weight
/// `weight_n_per_m` per unstretched metre and axial stiffness `ea_n` (N;
/// `inf` for an inextensible line) whose upper end is `x_m` across and
/// `z_m` above its lower end: the end tensions, the stretch, the stiffness
/// of the upper end, and `nodes` points of the shape at equal unstretched
/// arc lengths.
#[pyfunction]
#[pyo3(signature = (length_m, weight_n_per_m, ea_n, x_m, z_m, nodes = 21))]
#[allow(clippy::too_many_arguments)]
pub fn catenary<'py>(
    py: Python<'py>,
    length_m: f64,
    weight_n_per_m: f64,
    ea_n: f64,
    x_m: f64,
    z_m: f64,
    nodes: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if nodes < 2 {
        return Err(config_error(format!(
            "nodes {nodes}: the shape needs at least 2 points (both ends)"
        )));
    }
    let line = TetherLine::new(length_m, weight_n_per_m, ea_n).map_err(tether_error)?;
    let c = Catenary::from_spans(line, x_m, z_m).map_err(tether_error)?;
    let s: Vec<f64> = (0..nodes)
        .map(|i| length_m * i as f64 / (nodes - 1) as f64)
        .collect();
    let points = c.positions_m(&s).map_err(tether_error)?;
    let tension = s
        .iter()
        .map(|&si| c.tension_n(si))
        .collect::<Result<Vec<_>, _>>()
        .map_err(tether_error)?;
    let out = PyDict::new(py);
    out.set_item("horizontal_tension_n", c.horizontal_tension_n())?;
    out.set_item("top_vertical_tension_n", c.top_vertical_tension_n())?;
    out.set_item("bottom_vertical_tension_n", c.bottom_vertical_tension_n())?;
    out.set_item("top_tension_n", c.top_tension_n())?;
    out.set_item("bottom_tension_n", c.bottom_tension_n())?;
    out.set_item("stretch_m", c.stretch_m())?;
    out.set_item("stiffness_n_per_m", c.stiffness_n_per_m().to_vec())?;
    out.set_item("s_m", PyArray1::from_vec(py, s))?;
    out.set_item(
        "x_m",
        PyArray1::from_vec(py, points.iter().map(|p| p[0]).collect()),
    )?;
    out.set_item(
        "z_m",
        PyArray1::from_vec(py, points.iter().map(|p| p[1]).collect()),
    )?;
    out.set_item("tension_n", PyArray1::from_vec(py, tension))?;
    Ok(out)
}
