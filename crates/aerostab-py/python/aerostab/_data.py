"""fit, validate and identify: coefficients from data, and the model against
flight records.

The three data commands of the CLI (``aerostab fit``, ``aerostab validate``,
``aerostab identify``) as functions. They run the same code as the CLI, with
the GIL released, and return what its ``--json`` prints as a dict, with the
series as numpy arrays. Refusals carry the CLI's messages, which name its
flags (``--order``, ``--map``, ``--free``, ``--bounds``): each flag is the
keyword argument of the same name here.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from typing import Any

from . import _core
from ._core import Config

__all__ = ["fit", "identify", "validate"]

PathLike = str | os.PathLike


def _items(value: str | Iterable[str] | None) -> list[str]:
    """A string or sequence of strings as a list (None: empty)."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    return [str(v) for v in value]


def _map_items(map: Mapping[str, str] | str | Iterable[str] | None) -> list[str]:
    """The ``--map`` items: ``{"yaw": "heading:rad"}`` is ``yaw=heading:rad``."""
    if isinstance(map, Mapping):
        return [f"{field}={column}" for field, column in map.items()]
    return _items(map)


def _number(v: Any) -> str:
    """A bound as the CLI would be given it: an int as written, any other
    number by repr(float), the shortest text that reads back as it."""
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    return repr(float(v))


def _bound(key: str, bound: Any) -> str:
    """``KEY=MIN:MAX`` from ``(lo, hi)`` or a ``"MIN:MAX"`` string."""
    if isinstance(bound, str):
        return f"{key}={bound}"
    try:
        lo, hi = bound
    except (TypeError, ValueError):
        raise TypeError(
            f"bounds[{key!r}] is (lo, hi) or \"MIN:MAX\", not {bound!r}"
        ) from None
    return f"{key}={_number(lo)}:{_number(hi)}"


def _bounds_items(bounds: Mapping[str, Any] | Iterable[str] | None) -> list[str]:
    if isinstance(bounds, Mapping):
        return [_bound(k, b) for k, b in bounds.items()]
    return _items(bounds)


def _config(config: Config) -> Config:
    if not isinstance(config, Config):
        raise TypeError(
            f"config is an aerostab.Config (aerostab.preset(), Config.from_toml()), "
            f"not {type(config).__name__}"
        )
    return config


def fit(
    data: PathLike | None = None,
    *,
    x: str | None = None,
    y: str | None = None,
    order: int | str = 3,
    odd: bool = False,
    through_origin: bool = False,
    weights: str | None = None,
    unit: str = "deg",
    key: str = "aero.yaw_moment",
    moment: bool = False,
    dynamic_pressure_pa: float | None = None,
    volume_m3: float | None = None,
    openfoam: PathLike | None = None,
    map: PathLike | None = None,
    pattern: str | None = None,
    column: str | None = None,
    last: int | None = None,
) -> dict[str, Any]:
    """Fits a coefficient polynomial C(x) = a0 + a1 x + … to CFD data, as
    ``aerostab fit`` (paper Section 3.1, Tables 6–7).

    The data are either a CSV file `data` (a header row; ``#`` lines are
    comments) with the columns `x` (the variable: an angle or a rate) and
    `y` (the coefficient), and optionally `weights` (a column of weights > 0
    for weighted least squares); or a folder `openfoam` of OpenFOAM case
    folders, each mapped to its x by `map` (a CSV file ``case,x``) or
    `pattern` (folder names with ``{x}`` where the value is, e.g.
    ``"beta_{x}"``), its y the mean of `column` (``"CmYaw"``, or
    ``"moment:total_z"`` as FILE:COLUMN) over its `last` rows.

    `order` is the polynomial's order (a whole number ≥ 1), or ``"auto"`` to
    choose it in 1..7 by cross-validation (the smallest order whose CV RMSE
    is within one standard error of the lowest). `odd` fits odd powers only
    (an antisymmetric curve); `through_origin` leaves out a0. `unit` is the
    unit of x (``"deg"``, ``"rad"``, ``"deg_s"``, ``"rad_s"``), written as
    the snippet's ``variable_unit``; `key` is the ``[aero]`` table the
    snippet is written under (``"aero.yaw_moment"``, ``"aero.yaw_damping"``,
    ``"aero.roll_moment"``, ``"aero.roll_damping"``, ``"aero.side_force"``).
    With ``moment=True`` the y values are moments in N·m and are divided by
    q V: `dynamic_pressure_pa` (q, Pa) and `volume_m3` (the reference volume
    V, m³) are then required.

    Returns the dict ``aerostab fit --json`` prints: ``coefficients``
    (a0 first, in the unit of x; 0 for terms not fitted) and their
    ``standard_errors``, ``order``, ``fit_range`` ([min x, max x]),
    ``statistics`` (``n``, ``mae``, ``rmse``, ``r_squared``,
    ``max_abs_error``, ``max_error_at_x``, unweighted, on the data),
    ``cross_validation`` (with ``order="auto"``, else None), ``cases`` (the
    OpenFOAM cases read), ``toml`` (the snippet to paste into the
    configuration), and the options (``source``, ``x_column``, ``y_column``,
    ``variable_unit``, ``key``, ``odd_only``, ``through_origin``,
    ``weighted``); plus ``data``: the points fitted (``x``, ``y`` after any
    moment conversion, ``weights`` or None) as numpy arrays.

    Raises :class:`aerostab.ConfigError` for options that are missing,
    conflicting or out of their values, for data that cannot be read (the
    message names the file, line and column) and for data that cannot be
    fitted (too few points, a constant y, numbers that overflow);
    :class:`aerostab.RunError` for a fit the coefficient model refuses.
    """
    return _core.fit(
        None if data is None else os.fspath(data),
        x,
        y,
        str(order),
        bool(odd),
        bool(through_origin),
        weights,
        str(unit),
        str(key),
        bool(moment),
        None if dynamic_pressure_pa is None else float(dynamic_pressure_pa),
        None if volume_m3 is None else float(volume_m3),
        None if openfoam is None else os.fspath(openfoam),
        None if map is None else os.fspath(map),
        pattern,
        column,
        None if last is None else int(last),
    )


def validate(
    config: Config,
    record: PathLike,
    map: Mapping[str, str] | str | Iterable[str] | None = None,
) -> dict[str, Any]:
    """Compares the model with a flight record, as ``aerostab validate``
    (paper Figure 6): `config` is driven by the record's measured wind and
    started from its first measured attitude, and its yaw and roll are
    compared with the measured ones at every sample.

    `record` is the path of a CSV flight record with a header row. Its
    columns are by default ``time_s``, ``wind_speed_m_s``,
    ``wind_direction_deg`` (the heading the wind comes from), ``yaw_deg`` and
    ``roll_deg``; `map` renames them and gives their units, as the CLI's
    ``--map``: a dict ``{"time": "t:ms", "yaw": "heading:rad"}`` (field →
    ``COLUMN[:UNIT]``), or a list of ``"FIELD=COLUMN[:UNIT]"`` strings. The
    fields are ``time`` (units ``s``, ``ms``, ``min``), ``wind_speed``
    (``m_s``, ``km_h``, ``kn``), ``wind_direction``, ``yaw`` and ``roll``
    (``deg``, ``rad``); for a record that gives the heading the wind blows
    toward, map ``{"wind_direction": "COLUMN:UNIT:toward"}`` (or declare
    ``# wind_direction: toward`` in the file).

    Returns the dict ``aerostab validate --json`` prints: ``source``,
    ``record``, ``record_summary`` (rows, span, spacing, gaps, dropped and
    interpolated values, the wind-direction convention), and ``yaw`` and
    ``roll``, each with ``samples``, ``mae_deg``, ``rmse_deg``,
    ``rmse_over_mae`` (√(π/2) ≈ 1.25 for Gaussian deviations),
    ``max_deviation_deg`` (simulated − measured, signed) at
    ``max_deviation_t_s``, ``measured_range_deg`` and
    ``rmse_share_of_range``; plus ``series``: the columns of the CLI's
    comparison.csv as float64 numpy arrays, ``time_s`` (the record's clock),
    ``measured_yaw_deg``, ``simulated_yaw_deg``, ``yaw_deviation_deg``,
    ``measured_roll_deg``, ``simulated_roll_deg``, ``roll_deviation_deg``
    (NaN where a measurement is missing).

    Raises :class:`aerostab.ConfigError` for a record that cannot be read
    or is refused (the message names the file, line and column, or the
    ``--map`` item) and for a configuration the model refuses;
    :class:`aerostab.RunError` when the integration fails.
    """
    return _core.validate(_config(config), os.fspath(record), _map_items(map))


def identify(
    config: Config,
    record: PathLike,
    free: str | Iterable[str],
    bounds: Mapping[str, Any] | Iterable[str] | None = None,
    map: Mapping[str, str] | str | Iterable[str] | None = None,
) -> dict[str, Any]:
    """Estimates configuration values from a flight record, as
    ``aerostab identify``: bounded Levenberg–Marquardt on the attitude
    residual (simulated − measured yaw and roll, deg) of :func:`validate`.

    `free` names the numeric configuration keys to estimate
    (``["inertia.j_psi_scale", "aero.roll_damping.coefficients[1]"]``, or
    one comma-separated string); each starts from its value in `config`.
    The initial yaw and roll offsets from the first sample (deg, within
    ±10°) are estimated with them, since the first sample carries the
    sensor noise. `bounds` maps a free key to its bounds, ``(lo, hi)`` in
    the key's own unit or ``"MIN:MAX"`` (finite, MIN < MAX; a key without
    bounds is unbounded); a list of ``"KEY=MIN:MAX"`` strings also works.
    `record` and `map` are as for :func:`validate`.

    Returns the dict ``aerostab identify --json`` prints: ``estimates``
    (per parameter, the free keys then ``initial_yaw_offset_deg`` and
    ``initial_roll_offset_deg``: ``key``, ``start``, ``estimate``,
    ``standard_error``, ``interval_95`` = estimate ± 1.96 standard errors,
    ``at_bound``), ``correlation`` (the parameters' correlation matrix, a
    list of rows), ``not_identifiable`` (pairs whose |correlation| is too
    close to 1), ``residual_sigma_deg`` (the residuals' σ: the sensor noise
    when the model fits), ``residuals``, ``evaluations``, ``termination``,
    ``converged``, ``before`` and ``after`` (the yaw and roll statistics, as
    :func:`validate`'s, and ``ssr_deg2``, at the start and at the
    estimates), ``warnings``, ``source``, ``record``, ``record_summary``;
    plus ``series`` (the comparison after the fit, as :func:`validate`'s)
    and ``config``: the configuration with the estimates written in (the
    CLI's identified.toml), an :class:`aerostab.Config`.

    Each warning (parameters that cannot be told apart, an estimate on its
    bound, no convergence) is also issued as a :class:`UserWarning`.

    Raises :class:`aerostab.ConfigError` for a key that is unknown, given
    twice, not numeric or without a value in `config`, a start outside its
    bounds, malformed bounds or bounds on a key that is not free, a key the
    record's attitude does not depend on, and a record that is refused
    (all named as the CLI names them, at ``--free``, ``--bounds`` or
    ``--map``); :class:`aerostab.RunError` when an integration fails.
    """
    if isinstance(free, str):
        free = [free]
    out = _core.identify(
        _config(config),
        os.fspath(record),
        _items(free),
        _bounds_items(bounds),
        _map_items(map),
    )
    for message in out["warnings"]:
        warnings.warn(message, UserWarning, stacklevel=2)
    return out
