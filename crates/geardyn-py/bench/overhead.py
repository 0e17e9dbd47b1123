"""Measurements for the report (not tests; run on an idle machine if you can).

1. Python-loop overhead: N spur-pair time runs from Python against the same
   runs through the Rust API (examples/loop_overhead.rs, built in the same
   profile as the extension):
       python crates/geardyn-py/bench/overhead.py loop 1000 [path/to/loop_overhead]
2. Threads: two simulations in two Python threads against one:
       python crates/geardyn-py/bench/overhead.py threads [duration_s]
"""
from __future__ import annotations

import subprocess
import sys
import threading
import time

import geardyn

SHORT = {"run.duration": 0.01, "run.steady_state_from": 0.004}


def loop(n: int, rust_bin: str | None) -> None:
    s = geardyn.example("spur-pair").with_overrides(SHORT)
    geardyn.spur_pair.time(s)  # warm up
    check = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        r = geardyn.spur_pair.time(s)
        check += r.dynamic_factor + len(r.tables)
    wall = time.perf_counter() - t0
    print(f"python: {n} runs in {wall:.3f} s ({1e3 * wall / n:.3f} ms per run; checksum {check:.6f})")
    if rust_bin:
        out = subprocess.run([rust_bin, str(n)], capture_output=True, text=True, check=True).stdout.strip()
        print(out)
        rust = float(out.split(" in ")[1].split(" s")[0])
        print(f"ratio python/rust: {wall / rust:.3f}")


def threads(duration: float = 3.0, repeats: int = 5) -> None:
    # RK4 at 2 µs over `duration` s of simulated time (3 s: about half a
    # second of work per run on this machine); the median of `repeats` pairs.
    s = geardyn.example("spur-pair").with_overrides(
        {"solver.method": "rk4", "solver.step": 2e-6, "run.duration": duration, "run.steady_state_from": 0.1}
    )
    geardyn.spur_pair.time(s)
    ones, twos = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        geardyn.spur_pair.time(s)
        ones.append(time.perf_counter() - t0)
        ts = [threading.Thread(target=geardyn.spur_pair.time, args=(s,)) for _ in range(2)]
        t0 = time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        twos.append(time.perf_counter() - t0)
    one, two = sorted(ones)[repeats // 2], sorted(twos)[repeats // 2]
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    print(
        f"one run {one:.3f} s; two runs in two threads {two:.3f} s; ratio {two / one:.3f} "
        f"(median of {repeats}; load average after: {load})"
    )


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "threads"
    if what == "loop":
        loop(int(sys.argv[2]) if len(sys.argv) > 2 else 1000, sys.argv[3] if len(sys.argv) > 3 else None)
    else:
        threads(float(sys.argv[2]) if len(sys.argv) > 2 else 3.0)
