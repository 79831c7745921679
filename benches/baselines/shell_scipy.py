"""SciPy baseline for benches/shell.rs: the same shell-2dof case through scipy's solve_ivp.

Usage: python3 benches/baselines/shell_scipy.py

Bingman's thesis shell (R = 24 in, h = 0.040 in, E = 10.5e6 psi, W = 30 lb, V0 = 20 ft/s,
water 62.5 lb/ft^3, eq. 2.34 stiffness, no damping, chi = 1, M_s = 0), over t_end = 15 ms,
with the formulation Splash integrates (crates/models/src/shell/rhs.rs): state
[y1, j, delta, y_rigid] (j the water's impulse on the body, so v1 = V0 - j/M), in s = sqrt(t),
where the start is regular. RK45, rtol 1e-8, as issue 3 asks. Only the integration is timed:
Splash additionally locates peaks and zero crossings on its dense output, so the comparison
favours SciPy.
"""
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

FT, IN, LB, PSI = 0.3048, 0.0254, 0.45359237, 6894.757293168361
R = 24 * IN
H = 0.040 * IN
E = 10.5e6 * PSI
M = 30 * LB
V0 = 20 * FT
RHO = 62.5 * LB / FT**3
K_RHO = math.pi / 2 * RHO
MEMBRANE = math.pi * E * H / R**2  # K = pi E h c^2 / R^2 (eq. 2.33-2.34)
S_END = math.sqrt(0.015)


def rhs(s, x):
    y1, j, delta, yr = x
    if s == 0.0:
        return np.zeros(4)
    v1 = V0 - j / M
    r2 = max(2 * R * y1 - y1 * y1, 0.0)
    if r2 > 0.0:
        r = math.sqrt(r2)
        dd = v1 - j / (K_RHO * r2 * r)  # delta' = y1' - j / m*  (massless shell, chi = 1)
    else:
        dd = V0
    force = MEMBRANE * r2 * delta
    rr2 = max(2 * R * yr - yr * yr, 0.0)
    vr = V0 / (1 + K_RHO * rr2 * math.sqrt(rr2) / M)
    return np.array([2 * s * v1, 2 * s * force, 2 * s * dd, 2 * s * vr])


def main():
    runs = 20
    sol = None
    start = time.perf_counter()
    for _ in range(runs):
        sol = solve_ivp(rhs, (0.0, S_END), [0.0, 0.0, 0.0, 0.0], method="RK45", rtol=1e-8, atol=1e-14)
    dt = (time.perf_counter() - start) / runs
    y1, j, delta, _ = sol.y[:, -1]
    print(f"scipy solve_ivp RK45 rtol 1e-8: {1 / dt:.1f} runs/s ({dt * 1e3:.2f} ms/run), "
          f"{sol.nfev} RHS evaluations/run, {sol.t.size - 1} steps; status {sol.status}; "
          f"y1(15 ms) = {y1:.6e} m, delta = {delta:.6e} m")


if __name__ == "__main__":
    main()
