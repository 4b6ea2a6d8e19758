"""fit, validate and identify: coefficients from data, and the model against
flight records."""

from __future__ import annotations

__all__: list[str] = []
