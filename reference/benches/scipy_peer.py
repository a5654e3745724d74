"""The peer of the `crossing` benchmark: the same modal equations (one sprung mass on the 25 m beam,
n modes, thesis D.29-D.30 generalised) integrated by SciPy's DOP853 between the entry and exit events,
at the same tolerances and output grid. Prints one line: `<median ms> <peak midspan deflection>`.

Usage: python scipy_peer.py MODES RTOL ATOL REPEATS
"""
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def crossing(modes):
    length, ei, mb = 25.0, 2.87e9 * 2.90, 2303.0
    mass, stiffness, speed, g = 5750.0, 1.595e6, 27.78, 9.81
    beta = np.arange(1, modes + 1) * np.pi / length
    omega2 = beta**4 * ei / mb
    modal_mass = mb * length / 2.0

    def rhs(on_span):
        def f(t, y):
            q, qd, u, ud = y[:modes], y[modes:2 * modes], y[2 * modes], y[2 * modes + 1]
            dy = np.empty_like(y)
            dy[:modes] = qd
            if on_span:
                shape = np.sin(beta * speed * t)
                spring = stiffness * (u - shape @ q)
                dy[modes:2 * modes] = (-mass * g + spring) * shape / modal_mass - omega2 * q
            else:
                spring = stiffness * u
                dy[modes:2 * modes] = -omega2 * q
            dy[2 * modes] = ud
            dy[2 * modes + 1] = -spring / mass
            return dy
        return f

    return rhs, length / speed


def solve(modes, rtol, atol):
    rhs, exit_time = crossing(modes)
    times = np.arange(1801) * 1e-3
    y = np.zeros(2 * modes + 2)
    midspan = np.sin(np.arange(1, modes + 1) * np.pi / 2)
    peak = 0.0
    for t0, t1, on in [(0.0, exit_time, True), (exit_time, 1.8, False)]:
        inside = times[(times > t0) & (times <= t1)]
        sol = solve_ivp(rhs(on), (t0, t1), y, method="DOP853", rtol=rtol, atol=atol, t_eval=inside)
        y = sol.y[:, -1]
        peak = max(peak, np.abs(midspan @ sol.y[:modes]).max())
    return peak


def main():
    modes, rtol, atol, repeats = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
    elapsed = []
    for _ in range(repeats):
        start = time.perf_counter()
        peak = solve(modes, rtol, atol)
        elapsed.append((time.perf_counter() - start) * 1e3)
    print(f"{sorted(elapsed)[len(elapsed) // 2]:.3f} {peak:.9e}")


if __name__ == "__main__":
    main()
