#!/usr/bin/env python3
"""The same housing eigenproblem with scipy's ARPACK (shift-invert Lanczos), for the
benchmark of issue 17. Never part of the test path.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install scipy
    geardyn housing modes --set mesh=/tmp/bench/housing_bench.msh --set modes=20 \
      --set threads=2 --export-matrices -o /tmp/bench/out
    /tmp/venv/bin/python tools/fem/eigsh_compare.py /tmp/bench/out --modes 20

Given the output folder of `geardyn housing modes --export-matrices`, reads housing_K.mtx,
housing_M.mtx (Matrix Market) and summary.json (the shift sigma [rad^2/s^2] and our
frequencies). Given a stem instead (the `bench_housing` test with GEARDYN_EXPORT), reads
<stem>_K.mtx, <stem>_M.mtx, <stem>_shift.txt and <stem>_geardyn_hz.txt. Solves
K phi = lambda M phi with eigsh(K, k, M, sigma=sigma, which='LM') and prints the times
and the largest relative frequency difference over the elastic modes.
"""
import argparse
import json
import math
import os
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg as sla


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("stem")
    ap.add_argument("--modes", type=int, default=20)
    a = ap.parse_args()
    folder = os.path.isdir(a.stem)
    stem = os.path.join(a.stem, "housing") if folder else a.stem
    t0 = time.perf_counter()
    K = scipy.io.mmread(stem + "_K.mtx").tocsc()
    M = scipy.io.mmread(stem + "_M.mtx").tocsc()
    t_read = time.perf_counter() - t0
    if folder:
        summary = json.load(open(os.path.join(a.stem, "summary.json")))
        sigma = float(summary["shift"])
        ours = np.array(summary["frequencies_hz"])
    else:
        sigma = float(open(stem + "_shift.txt").read())
        ours = np.loadtxt(stem + "_geardyn_hz.txt")
    t1 = time.perf_counter()
    lam, _ = sla.eigsh(K, k=a.modes, M=M, sigma=sigma, which="LM")
    t_solve = time.perf_counter() - t1
    lam = np.sort(lam)
    hz = np.sqrt(np.clip(lam, 0, None)) / (2 * math.pi)
    print(f"{K.shape[0]} DOF, nnz(K) = {K.nnz}; read {t_read:.1f} s; eigsh (SuperLU shift-invert, ARPACK) {t_solve:.2f} s")
    elastic = hz > 1.0
    rel = np.abs(hz[elastic] - ours[: len(hz)][elastic]) / hz[elastic]
    for j, (f, g) in enumerate(zip(hz, ours)):
        print(f"mode {j + 1:2d}: scipy {f:10.3f} Hz  geardyn {g:10.3f} Hz")
    print(f"largest relative difference over the elastic modes: {rel.max():.2e}")


if __name__ == "__main__":
    main()
