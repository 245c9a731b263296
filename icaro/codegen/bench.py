r"""The generated C timed: a small C harness compiled in the benchmark's run, and the Python binding.

Figures (keys of ``icaro bench --json``, beside the numpy model's; µs per sample):

- ``codegen_single_us``: one call of ``icaro_inverse_dynamics`` per sample, the states of the
  harmonic trajectory one after the other (the calls are independent: the processor may overlap
  one call's end with the next one's start, as a loop of calls does);
- ``codegen_single_latency_us``: the same with each call's input depending on the previous call's
  output (``qdda + 0 * tau``, which the compiler must keep), the time of one call start to finish;
- ``codegen_batch_us``: ``icaro_inverse_dynamics_batch`` over all the samples;
- ``codegen_binding_single_us``: :meth:`icaro.codegen.CModel.inverse_dynamics` from Python on one
  state per call (ndarrays of shape (3,), the control loop's call; ``codegen_binding``: the cffi
  mode it runs in, ``"api"`` with the binding module, else ``"abi"``); ``codegen_numpy_single_us``
  the numpy model's single call timed the same way, ``codegen_binding_speedup`` their ratio;
- ``codegen_flops``: the floating-point operations of ``icaro_inverse_dynamics`` as generated
  (:mod:`icaro.codegen.emit`; ``codegen_flops_by_kind`` splits them);
- ``codegen_compute_limit_us``: the time of those operations at two per clock cycle, every
  operation counted alike, at the clock ``/proc/cpuinfo`` reports: the speed of the arithmetic
  alone, no memory, no call, no dependency (a reference rate, not a hard bound: a core with four
  floating-point pipes or a boost clock can beat it); ``codegen_ratio_to_limit``:
  ``codegen_single_us`` over it.

The harness reads the states from a binary file and, after one untimed pass, runs ``repeats``
passes over them, each timed block by block (:data:`C_BLOCK` samples a block,
``clock_gettime(CLOCK_MONOTONIC)``); it prints the median, min and max over all blocks of the
time per sample as JSON, and a checksum of the forces (so no call can be optimised away). It is
compiled with the flags of the library :func:`icaro.codegen.load` builds on this machine
(:func:`icaro.codegen.compiler.library_flags` without ``-fPIC``: ``codegen_cflags``) into a temporary folder. The binding is timed the same way, :data:`PY_BLOCK` calls a block, and so is
the numpy model's single call beside it (``codegen_numpy_single_us``), for a like-for-like ratio
(``codegen_binding_speedup``). Short blocks keep the median what the processor does when it is
running this code: on a machine shared with other work, a pass of 100 000 calls is preempted
many times, a block of 1000 seldom. Nothing here asserts a time.
"""

from __future__ import annotations

import functools
import json
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..paper.dynamics import inverse_dynamics as paper_inverse_dynamics
from ..params import Params
from .._machine import clock_hz
from .._timing import put_timing, range_cell, timing_stats
from .build import write_sources
from .compiler import BuildError, compile_shared, library_flags
from .model import load

HARNESS = r"""/* icaro bench: timing harness of the generated inverse dynamics. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "icaro_model.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void stats(const char *name, double *t, int r, int last)
{
    qsort(t, (size_t)r, sizeof(double), cmp);
    printf("\"%s\": [%.6g, %.6g, %.6g]%s", name, t[r / 2], t[0], t[r - 1], last ? "" : ", ");
}

int main(int argc, char **argv)
{
    size_t n, k, b, block, nb, m;
    int r, passes, code = 0;
    double *x, *tau, *t, sum = 0.0;
    FILE *f;
    if (argc != 5) return 2;
    n = (size_t)atol(argv[2]);
    passes = atoi(argv[3]);
    block = (size_t)atol(argv[4]);
    nb = n / block;                    /* timed blocks per pass */
    x = malloc(9 * n * sizeof(double));
    tau = malloc(3 * n * sizeof(double));
    t = malloc((size_t)passes * nb * sizeof(double));
    f = fopen(argv[1], "rb");
    if (!x || !tau || !t || !f || nb == 0 || fread(x, sizeof(double), 9 * n, f) != 9 * n) return 2;
    fclose(f);
    const double *qa = x, *qda = x + 3 * n, *qdda = x + 6 * n;
    printf("{");
    m = 0;
    for (r = -1; r < passes; ++r)      /* independent calls, one per sample */
        for (b = 0; b < nb; ++b) {
            const double t0 = now();
            for (k = b * block; k < (b + 1) * block; ++k)
                code |= icaro_inverse_dynamics(qa + 3 * k, qda + 3 * k, qdda + 3 * k, tau + 3 * k);
            if (r >= 0) t[m++] = (now() - t0) / (double)block * 1e6;
        }
    stats("single_us", t, (int)m, 0);
    m = 0;
    for (r = -1; r < passes; ++r)      /* each call waits for the previous one's forces */
        for (b = 0; b < nb; ++b) {
            double prev = 0.0;
            const double t0 = now();
            for (k = b * block; k < (b + 1) * block; ++k) {
                double acc[3];
                acc[0] = qdda[3 * k] + 0.0 * prev;
                acc[1] = qdda[3 * k + 1];
                acc[2] = qdda[3 * k + 2];
                code |= icaro_inverse_dynamics(qa + 3 * k, qda + 3 * k, acc, tau + 3 * k);
                prev = tau[3 * k + 2];
            }
            if (r >= 0) t[m++] = (now() - t0) / (double)block * 1e6;
        }
    stats("single_latency_us", t, (int)m, 0);
    m = 0;
    for (r = -1; r < passes; ++r)      /* the batch entry point, one call per block */
        for (b = 0; b < nb; ++b) {
            const double t0 = now();
            code |= icaro_inverse_dynamics_batch(block, qa + 3 * b * block, qda + 3 * b * block,
                                                 qdda + 3 * b * block, tau + 3 * b * block, NULL);
            if (r >= 0) t[m++] = (now() - t0) / (double)block * 1e6;
        }
    stats("batch_us", t, (int)m, 0);
    for (k = 0; k < 3 * n; ++k) sum += tau[k];
    printf("\"checksum\": %.17g, \"code\": %d}\n", sum, code);
    free(x); free(tau); free(t);
    return 0;
}
"""


C_BLOCK = 1000
"""Samples per timed block of the C harness (some 0.1 ms of work)."""

PY_BLOCK = 50
"""Calls per timed block of the Python binding and of the numpy model (some 0.1-0.5 ms)."""


def _blocks(fn, rows: list, repeats: int) -> dict[str, float]:
    """Median, min, max over blocks of :data:`PY_BLOCK` calls of ``fn(*row)`` of µs per call."""
    for row in rows[:PY_BLOCK]:
        fn(*row)  # warm-up
    times = []
    for _ in range(repeats):
        for start in range(0, len(rows) - PY_BLOCK + 1, PY_BLOCK):
            block = rows[start:start + PY_BLOCK]
            t0 = time.perf_counter()
            for row in block:
                fn(*row)
            times.append((time.perf_counter() - t0) / PY_BLOCK * 1e6)
    return timing_stats(times)


def run(params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray, *, repeats: int = 7,
        single_calls: int = 2000) -> dict[str, Any]:
    """The ``codegen_*`` figures of the module docstring on the states (N, 3) given (checked states).

    Raises:
        BuildError: no C compiler, or it fails (the caller reports and skips).
    """
    model = load(params)  # built (or found) in the cache: the C it was generated from is timed here too
    lib = model.library
    n = qa.shape[0]
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="icaro-bench-") as tmp:
        folder = Path(tmp)
        write_sources(folder, lib)
        (folder / "harness.c").write_text(HARNESS, encoding="utf-8")
        exe = folder / "harness"
        flags = tuple(f for f in library_flags()[0] if f != "-fPIC")
        compile_shared(folder / "harness.c", exe, flags=flags, extra=(str(folder / lib.source_name),), shared=False)
        states = np.ascontiguousarray(np.concatenate([qa, qda, qdda]), dtype="<f8")
        states.tofile(folder / "states.bin")
        proc = subprocess.run([str(exe), str(folder / "states.bin"), str(n), str(repeats), str(min(C_BLOCK, n))],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise BuildError(f"codegen bench: the harness failed (exit {proc.returncode}): {proc.stderr.strip()}")
        figures = json.loads(proc.stdout)
    if figures["code"] != 0:
        raise BuildError(f"codegen bench: the generated code returned {figures['code']} on the trajectory")
    for key in ("single_us", "single_latency_us", "batch_us"):
        median, lo, hi = figures[key]
        out[f"codegen_{key}"] = median
        out[f"codegen_{key}_range"] = [lo, hi]
    out["codegen_samples"] = n
    out["codegen_cflags"] = " ".join(flags)

    k = max(min(single_calls, n), PY_BLOCK)
    rows = [(qa[j % n].copy(), qda[j % n].copy(), qdda[j % n].copy()) for j in range(k)]
    s = _blocks(model.inverse_dynamics, rows, repeats)
    out["codegen_binding"] = "abi" if model.binding is None else "api"
    put_timing(out, "codegen_binding_single_us", s)
    put_timing(out, "codegen_numpy_single_us", _blocks(lambda a, ad, add: paper_inverse_dynamics(params, a, ad, add),
                                                       rows, repeats))
    out["codegen_binding_speedup"] = out["codegen_numpy_single_us"] / out["codegen_binding_single_us"]

    ops = lib.flops["inverse_dynamics"]
    out["codegen_flops"] = ops["total"]
    out["codegen_flops_by_kind"] = {kind: ops[kind] for kind in ops if kind != "total"}
    hz = clock_hz()
    out["codegen_clock_hz"] = hz
    if hz:
        out["codegen_compute_limit_us"] = ops["total"] / (2.0 * hz) * 1e6
        out["codegen_ratio_to_limit"] = out["codegen_single_us"] / out["codegen_compute_limit_us"]
    return out


def format_rows(r: dict[str, Any]) -> list[str]:
    """Rows for the benchmark's Markdown table (empty when the figures are absent)."""
    if "codegen_single_us" not in r:
        return [f"| generated C | skipped: {r['codegen_skipped']} | |"] if "codegen_skipped" in r else []

    rng = functools.partial(range_cell, r)
    rows = [
        f"| generated C, inverse dynamics, one call per sample, {r['codegen_samples']} samples (µs/call) | "
        f"{r['codegen_single_us']:.3g} | {rng('codegen_single_us')} |",
        f"| generated C, the same, each call waiting for the previous one's output (µs/call) | "
        f"{r['codegen_single_latency_us']:.3g} | {rng('codegen_single_latency_us')} |",
        f"| generated C, batch entry point (µs/sample) | {r['codegen_batch_us']:.3g} | {rng('codegen_batch_us')} |",
        f"| generated C through the Python binding (cffi {r.get('codegen_binding', '?').upper()} mode), one state per call (µs/call) | "
        f"{r['codegen_binding_single_us']:.3g} | {rng('codegen_binding_single_us')} |",
        f"| numpy model, one state per call, timed as the binding (µs/call); binding speed-up | "
        f"{r['codegen_numpy_single_us']:.3g}; {r['codegen_binding_speedup']:.1f} | {rng('codegen_numpy_single_us')} |",
    ]
    if r.get("codegen_cflags"):
        rows.append(f"| the timed C compiled with | `{r['codegen_cflags']}` | |")
    kinds = ", ".join(f"{v} {k}" for k, v in r["codegen_flops_by_kind"].items() if v)
    rows.append(f"| floating-point operations of the generated inverse dynamics ({kinds}) | {r['codegen_flops']} | |")
    if r.get("codegen_compute_limit_us"):
        rows.append(f"| compute limit: those operations at 2 per cycle, {r['codegen_clock_hz'] / 1e9:.3g} GHz (µs); "
                    f"one call over it | {r['codegen_compute_limit_us']:.3g}; {r['codegen_ratio_to_limit']:.2g} | |")
    return rows
