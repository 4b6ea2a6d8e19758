"""The tether line's statics (aerostab::tether, docs/model.md §22) against
an independent implementation: MoorPy's quasi-static catenary (MoorPy 1.3,
`moorpy.Catenary.catenary`), the same line, fully suspended."""

import math

import numpy as np
import pytest

import aerostab

catenary_module = pytest.importorskip("moorpy.Catenary")

# A 1 km tether of the class the issue names (a 20 mm synthetic line: about
# 3 N/m in air, EA about 5 MN) in four shapes: taut and high, slack with the
# low point inside the span, steep, and the upper end below the lower.
LINES = [
    (1000.0, 3.0, 5.0e6, 600.0, 790.0),
    (1000.0, 3.0, 5.0e6, 850.0, 300.0),
    (1000.0, 3.0, 5.0e6, 150.0, 980.0),
    (1000.0, 3.0, 5.0e6, 900.0, -200.0),
]


@pytest.mark.parametrize("length, w, ea, x, z", LINES)
def test_the_catenary_is_moorpys(length, w, ea, x, z):
    ours = aerostab.catenary(length, w, ea, x, z, nodes=21)
    # MoorPy: end A below, B above; CB < 0 is the seabed far below (no
    # contact); Tol is an absolute span tolerance in metres.
    fxa, fza, fxb, fzb, info = catenary_module.catenary(
        x, z, length, ea, w, CB=-1e6, Tol=1e-10, MaxIter=500, nNodes=21, plots=1
    )
    assert info["ProfileType"] == 1  # the fully suspended elastic catenary
    h = ours["horizontal_tension_n"]
    scale = max(h, abs(ours["top_vertical_tension_n"]))
    # The end forces on the line: at A (H, V_bottom), at B (−H, −V_top). The
    # issue asks for 1e-4; the two agree to about 1e-15 in tension and
    # 5e-13 m in shape, so 1e-9 (MoorPy solves its spans to 1e-10 m).
    assert fxa == pytest.approx(h, rel=1e-9)
    assert abs(fza - ours["bottom_vertical_tension_n"]) < 1e-9 * scale
    assert abs(-fzb - ours["top_vertical_tension_n"]) < 1e-9 * scale
    assert -fxb == pytest.approx(h, rel=1e-9)
    # The shape and tension at the same unstretched arc lengths.
    assert np.allclose(info["s"], ours["s_m"], rtol=0, atol=1e-9 * length)
    assert np.max(np.abs(info["X"] - ours["x_m"])) < 1e-9 * length
    assert np.max(np.abs(info["Z"] - ours["z_m"])) < 1e-9 * length
    assert np.max(np.abs(info["Te"] - ours["tension_n"])) < 1e-9 * scale
    # The stiffness of the upper end.
    k = np.asarray(ours["stiffness_n_per_m"])
    assert np.allclose(info["stiffnessB"], k, rtol=1e-9, atol=0)


def test_a_span_beyond_the_line_is_refused():
    with pytest.raises(aerostab.ConfigError, match="length"):
        aerostab.catenary(100.0, 3.0, math.inf, 80.0, 80.0)
    with pytest.raises(aerostab.ConfigError, match="weight_n_per_m"):
        aerostab.catenary(100.0, -3.0, 5e6, 50.0, 50.0)
