//! The case list of a study, computed from a case index rather than stored.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::{Axis, SweepError};

/// How the axes combine into cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Every combination; the last axis varies fastest (mixed radix).
    #[default]
    Grid,
    /// Case i takes the i-th value of every axis; all axes have the same length.
    Zip,
}

impl fmt::Display for Combine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Combine::Grid => "grid",
            Combine::Zip => "zip",
        })
    }
}

impl FromStr for Combine {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "grid" => Ok(Combine::Grid),
            "zip" => Ok(Combine::Zip),
            other => Err(SweepError::Plan(format!(
                "unknown combine mode `{other}`; expected `grid` or `zip`"
            ))),
        }
    }
}

/// The cases of a study: axes and how they combine. Cases are numbered
/// `0..len()` and computed on demand by [`Plan::values`].
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    axes: Vec<Axis>,
    combine: Combine,
    len: usize,
    /// Grid: how many cases one step of each axis spans (last axis: 1).
    strides: Vec<usize>,
}

impl Plan {
    /// Builds a plan. Errors when there is no axis, a key is varied twice,
    /// `zip` axes differ in length, or a grid has more than `usize::MAX` cases.
    pub fn new(axes: Vec<Axis>, combine: Combine) -> Result<Plan, SweepError> {
        if axes.is_empty() {
            return Err(SweepError::Plan(
                "no axis; give at least one `--vary KEY=SPEC`".to_string(),
            ));
        }
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key() == a.key()) {
                return Err(SweepError::Plan(format!(
                    "key `{}` is varied more than once",
                    a.key()
                )));
            }
        }
        let (len, strides) = match combine {
            Combine::Zip => {
                let n = axes[0].len();
                if axes.iter().any(|a| a.len() != n) {
                    let lengths = axes
                        .iter()
                        .map(|a| format!("{}: {}", a.key(), a.len()))
                        .collect::<Vec<_>>()
                        .join(", ");
                    return Err(SweepError::Plan(format!(
                        "zip needs all axes to have the same number of values, got {lengths}"
                    )));
                }
                (n, vec![0; axes.len()])
            }
            Combine::Grid => {
                let mut strides = vec![1usize; axes.len()];
                let mut len = 1usize;
                for (k, a) in axes.iter().enumerate().rev() {
                    strides[k] = len;
                    len = len.checked_mul(a.len()).ok_or_else(|| {
                        SweepError::Plan("the grid has too many cases to count".to_string())
                    })?;
                }
                (len, strides)
            }
        };
        Ok(Plan {
            axes,
            combine,
            len,
            strides,
        })
    }

    /// Parses `--vary` arguments (`KEY=SPEC` each) and builds the plan.
    pub fn from_args<S: AsRef<str>>(args: &[S], combine: Combine) -> Result<Plan, SweepError> {
        let axes = args
            .iter()
            .map(|a| Axis::parse(a.as_ref()))
            .collect::<Result<Vec<_>, _>>()?;
        Plan::new(axes, combine)
    }

    /// The number of cases.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a plan has at least one case.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The axes, in the order given.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The varied keys, in axis order.
    pub fn keys(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.key().to_string()).collect()
    }

    /// How the axes combine.
    pub fn combine(&self) -> Combine {
        self.combine
    }

    /// The values of the varied keys for case `index`, in axis order.
    ///
    /// # Panics
    /// When `index >= self.len()`.
    pub fn values(&self, index: usize) -> Vec<f64> {
        assert!(
            index < self.len,
            "case {index} out of range: the plan has {} cases",
            self.len
        );
        match self.combine {
            Combine::Zip => self.axes.iter().map(|a| a.values()[index]).collect(),
            Combine::Grid => self
                .axes
                .iter()
                .zip(&self.strides)
                .map(|(a, &stride)| a.values()[(index / stride) % a.len()])
                .collect(),
        }
    }
}
