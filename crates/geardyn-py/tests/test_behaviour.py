"""Behaving well in Python: the GIL is released during a run, Ctrl-C stops a
long run with KeyboardInterrupt. (No wall-time assertions: only the order
of events.)"""
from __future__ import annotations

import _thread
import threading
import time

import pytest

import geardyn

# A spur-pair run of about a second of work (fixed-step RK4, 0.5 s simulated).
LONG = {"solver.method": "rk4", "solver.step": 2e-6, "run.duration": 0.5, "run.steady_state_from": 0.1}


def test_another_thread_runs_python_while_a_simulation_is_in_flight():
    s = geardyn.example("spur-pair").with_overrides(LONG)
    window = {}
    ticks = []
    done = threading.Event()

    def simulate():
        window["start"] = time.perf_counter()
        geardyn.spur_pair.time(s)
        window["end"] = time.perf_counter()
        done.set()

    worker = threading.Thread(target=simulate)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())  # pure Python: needs the GIL
        time.sleep(0.001)
    worker.join()
    start, end = window["start"], window["end"]
    mid = [t for t in ticks if start + 0.25 * (end - start) < t < start + 0.75 * (end - start)]
    # With the GIL held for the whole run this thread could not run a single
    # bytecode in the middle half of it.
    assert mid, f"no tick of the main thread inside the run ({len(ticks)} ticks in all)"


def test_ctrl_c_interrupts_a_long_run():
    # 20 s of simulated time at 2 µs: minutes of work if not stopped.
    s = geardyn.example("spur-pair").with_overrides(
        {"solver.method": "rk4", "solver.step": 2e-6, "run.duration": 20.0, "run.steady_state_from": 0.1,
         "run.sample_rate_hz": 1000.0}
    )
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            geardyn.spur_pair.time(s)
    finally:
        timer.cancel()
    cause = e.value.__cause__
    # the run was stopped, not finished: a cancelled RunError at t < 20 s
    assert isinstance(cause, geardyn.RunError), repr(cause)
    assert cause.status == "cancelled"
    assert 0.0 < cause.t < 20.0
    # and the library still works afterwards
    geardyn.spur_pair.time(overrides={"run.duration": 0.004, "run.steady_state_from": 0.001})
