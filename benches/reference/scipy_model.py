"""The yaw-roll model of dp5_ref.c, for scipy's solve_ivp.

Four states (β, β̇, φ, φ̇), Table 6's cubic C_n(β) and C_dψ(ψ̇) in degrees, a
linear roll moment and roll damping, a sin φ restoring moment; the same
constants as dp5_ref.c. `case(beta0_deg)` integrates 100 s with RK45 at
rtol 1e-8, atol 1e-10, sampled every 0.05 s, and returns the peak |φ| and
the number of right-hand-side evaluations.
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

CN = (1.417e-16, -0.0214, 1.0466e-6, 1.0099e-7)
CD = (1.574e-17, -0.1798, 4.5308e-5, 3.5901e-4)
QV = 0.5 * 0.6601 * 100.0 * 3184.605
JY, JR, KR, CL, CDPHI = 7.80e4 + 3.0e5, 3.58e4 + 4.0e4, 9.0e4, -1.0e-3, -5.0e-3
DEG = 180.0 / math.pi


def poly(a, x):
    return a[0] + x * (a[1] + x * (a[2] + x * a[3]))


def rhs(_t, s):
    return (
        s[1],
        QV * (poly(CN, s[0] * DEG) + poly(CD, s[1] * DEG)) / JY,
        s[3],
        (QV * (CL * s[0] * DEG + CDPHI * s[3] * DEG) - KR * math.sin(s[2])) / JR,
    )


def case(beta0_deg, rtol=1e-8, atol=1e-10, duration_s=100.0, dt_out=0.05):
    t_eval = np.arange(0.0, duration_s + 1e-9, dt_out)
    sol = solve_ivp(rhs, (0.0, duration_s), [beta0_deg / DEG, 0.0, 0.0, 0.0],
                    method="RK45", rtol=rtol, atol=atol, t_eval=t_eval)
    return float(np.max(np.abs(sol.y[2]))), sol.nfev
