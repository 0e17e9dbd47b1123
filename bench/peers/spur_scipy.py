"""scipy peer of `peer_dp5`: solve_ivp RK45 on the dimensionless spur pair
x'' + 2 zeta x' + (1 + kappa cos W t) g(x) = Fm + e W^2 sin W t, g the dead
zone of half clearance b, with the two contact switches x - b and x + b as
terminal events: the run restarts at each located switch (the way a
non-smooth system is integrated in scipy), as geardyn's DP5 restarts on the
far side of the surface.

    python spur_scipy.py PARAMS_JSON T_END RTOL ATOL MAX_STEP

Prints one JSON document: wall time [s] (best of 3), RHS evaluations, steps
(scipy does not count rejected ones separately), events and the final state.
Run by bench/peers/run in its own venv; never imported by the tests.
"""
import json
import math
import sys
import time

from scipy.integrate import solve_ivp


def main():
    p = json.loads(sys.argv[1])
    t_end, rtol, atol, max_step = (float(v) for v in sys.argv[2:6])
    zeta, kappa, W, Fm, e, b = (p[k] for k in ("zeta", "kappa", "W", "Fm", "e", "b"))
    eW2 = e * W * W
    counter = [0]

    def rhs(t, x):
        counter[0] += 1
        q = x[0]
        g = q - b if q > b else (q + b if q < -b else 0.0)
        return [x[1], Fm + eW2 * math.sin(W * t) - 2.0 * zeta * x[1] - (1.0 + kappa * math.cos(W * t)) * g]

    def upper(t, x):
        return x[0] - b

    def lower(t, x):
        return x[0] + b

    upper.terminal = True
    lower.terminal = True

    def once():
        counter[0] = 0
        t, x = 0.0, [p["x0"], 0.0]
        steps = events = 0
        # Each surface is watched only for the crossing away from the side the
        # state is on, so a restart on (or within root tolerance of) the
        # surface does not find the same switch again.
        upper.direction = -1.0 if x[0] - b > 0 else 1.0
        lower.direction = -1.0 if x[0] + b > 0 else 1.0
        while t < t_end:
            sol = solve_ivp(rhs, (t, t_end), x, method="RK45", rtol=rtol, atol=atol,
                            max_step=max_step, events=[upper, lower])
            steps += len(sol.t) - 1
            if sol.status == 1:
                i = 0 if len(sol.t_events[0]) else 1
                t, x = float(sol.t_events[i][0]), list(sol.y_events[i][0])
                ev = (upper, lower)[i]
                ev.direction = -ev.direction
                events += 1
            elif sol.status == 0:
                t, x = t_end, list(sol.y[:, -1])
            else:
                raise SystemExit(f"scipy failed at t = {t}: {sol.message}")
        return steps, events, x

    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        steps, events, x = once()
        best = min(best, time.perf_counter() - start)
    print(json.dumps({"wall_s": best, "rhs_evaluations": counter[0], "steps": steps,
                      "events": events, "final": [float(x[0]), float(x[1])]}))


if __name__ == "__main__":
    main()
