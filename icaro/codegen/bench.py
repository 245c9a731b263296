r"""The generated C timed: a small C harness compiled in the benchmark's run, and the Python binding.

Figures (keys of ``icaro bench --json``, beside the numpy model's; µs per sample):

- ``codegen_single_us``: one call of ``icaro_inverse_dynamics`` per sample, the states of the
  harmonic trajectory one after the other (the calls are independent: the processor may overlap
  one call's end with the next one's start, as a loop of calls does);
- ``codegen_single_latency_us``: the same with each call's input depending on the previous call's
  output (``qdda + 0 * tau``, which the compiler must keep), the time of one call start to finish;
- ``codegen_batch_us``: ``icaro_inverse_dynamics_batch`` over all the samples;
- ``codegen_binding_single_us``: :meth:`icaro.codegen.CModel.inverse_dynamics` from Python on one
  state per call (ndarrays of shape (3,), the control loop's call);
- ``codegen_flops``: the floating-point operations of ``icaro_inverse_dynamics`` as generated
  (:mod:`icaro.codegen.emit`; ``codegen_flops_by_kind`` splits them);
- ``codegen_compute_limit_us``: those operations at two per clock cycle (two scalar
  floating-point pipes, every operation counted alike, though a division or a square root takes
  several cycles: a bound no code can beat), the clock from ``/proc/cpuinfo``;
  ``codegen_ratio_to_limit``: ``codegen_single_us`` over it.

The harness reads the states from a binary file, runs ``repeats`` timed passes per figure
(``clock_gettime(CLOCK_MONOTONIC)``) after one untimed pass, and prints the median, min and max
per sample as JSON, and a checksum of the forces (so no call can be optimised away). It is
compiled with the library's flags (:data:`icaro.codegen.build.CFLAGS`, without ``-fPIC``) into
a temporary folder. Nothing here asserts a time.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..params import Params
from .build import CFLAGS, BuildError, compiler, load, write_sources
from .emit import generate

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
    size_t n, k;
    int r, repeats, code = 0;
    double *x, *tau, *t, sum = 0.0;
    FILE *f;
    if (argc != 4) return 2;
    n = (size_t)atol(argv[2]);
    repeats = atoi(argv[3]);
    x = malloc(9 * n * sizeof(double));
    tau = malloc(3 * n * sizeof(double));
    t = malloc((size_t)repeats * sizeof(double));
    f = fopen(argv[1], "rb");
    if (!x || !tau || !t || !f || fread(x, sizeof(double), 9 * n, f) != 9 * n) return 2;
    fclose(f);
    const double *qa = x, *qda = x + 3 * n, *qdda = x + 6 * n;
    printf("{");
    for (r = -1; r < repeats; ++r) {   /* independent calls, one per sample */
        const double t0 = now();
        for (k = 0; k < n; ++k) code |= icaro_inverse_dynamics(qa + 3 * k, qda + 3 * k, qdda + 3 * k, tau + 3 * k);
        if (r >= 0) t[r] = (now() - t0) / (double)n * 1e6;
    }
    stats("single_us", t, repeats, 0);
    for (r = -1; r < repeats; ++r) {   /* each call waits for the previous one's forces */
        double prev = 0.0;
        const double t0 = now();
        for (k = 0; k < n; ++k) {
            double acc[3];
            acc[0] = qdda[3 * k] + 0.0 * prev;
            acc[1] = qdda[3 * k + 1];
            acc[2] = qdda[3 * k + 2];
            code |= icaro_inverse_dynamics(qa + 3 * k, qda + 3 * k, acc, tau + 3 * k);
            prev = tau[3 * k + 2];
        }
        if (r >= 0) t[r] = (now() - t0) / (double)n * 1e6;
    }
    stats("single_latency_us", t, repeats, 0);
    for (r = -1; r < repeats; ++r) {
        const double t0 = now();
        code |= icaro_inverse_dynamics_batch(n, qa, qda, qdda, tau, NULL);
        if (r >= 0) t[r] = (now() - t0) / (double)n * 1e6;
    }
    stats("batch_us", t, repeats, 0);
    for (k = 0; k < 3 * n; ++k) sum += tau[k];
    printf("\"checksum\": %.17g, \"code\": %d}\n", sum, code);
    free(x); free(tau); free(t);
    return 0;
}
"""


def clock_hz() -> float | None:
    """The processor's clock as ``/proc/cpuinfo`` reports it (Hz), or None where it does not."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("cpu mhz"):
                return float(line.split(":")[1]) * 1e6
    except (OSError, ValueError, IndexError):
        pass
    return None


def run(params: Params, qa: np.ndarray, qda: np.ndarray, qdda: np.ndarray, *, repeats: int = 7,
        single_calls: int = 2000) -> dict[str, Any]:
    """The ``codegen_*`` figures of the module docstring on the states (N, 3) given (checked states).

    Raises:
        BuildError: no C compiler, or it fails (the caller reports and skips).
    """
    lib = generate(params)
    n = qa.shape[0]
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="icaro-bench-") as tmp:
        folder = Path(tmp)
        write_sources(folder, lib)
        (folder / "harness.c").write_text(HARNESS, encoding="utf-8")
        exe = folder / "harness"
        flags = [f for f in CFLAGS if f != "-fPIC"]
        cmd = [*compiler(), *flags, "-o", str(exe), str(folder / "harness.c"), str(folder / lib.source_name), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=folder)
        if proc.returncode != 0:
            raise BuildError(f"codegen bench: {' '.join(cmd)} failed: {proc.stderr.strip()}")
        states = np.ascontiguousarray(np.concatenate([qa, qda, qdda]), dtype="<f8")
        states.tofile(folder / "states.bin")
        proc = subprocess.run([str(exe), str(folder / "states.bin"), str(n), str(repeats)],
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

    model = load(params)
    k = min(single_calls, n)
    rows = [(qa[j].copy(), qda[j].copy(), qdda[j].copy()) for j in range(k)]
    model.inverse_dynamics(*rows[0])
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for a, ad, add in rows:
            model.inverse_dynamics(a, ad, add)
        runs.append((time.perf_counter() - t0) / k * 1e6)
    out["codegen_binding_single_us"] = statistics.median(runs)
    out["codegen_binding_single_us_range"] = [min(runs), max(runs)]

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

    def rng(key: str) -> str:
        lo, hi = r[key + "_range"]
        return f"{lo:.3g} – {hi:.3g}"

    rows = [
        f"| generated C, inverse dynamics, one call per sample, {r['codegen_samples']} samples (µs/call) | "
        f"{r['codegen_single_us']:.3g} | {rng('codegen_single_us')} |",
        f"| generated C, the same, each call waiting for the previous one's output (µs/call) | "
        f"{r['codegen_single_latency_us']:.3g} | {rng('codegen_single_latency_us')} |",
        f"| generated C, batch entry point (µs/sample) | {r['codegen_batch_us']:.3g} | {rng('codegen_batch_us')} |",
        f"| generated C through the Python binding, one state per call (µs/call) | "
        f"{r['codegen_binding_single_us']:.3g} | {rng('codegen_binding_single_us')} |",
    ]
    kinds = ", ".join(f"{v} {k}" for k, v in r["codegen_flops_by_kind"].items() if v)
    rows.append(f"| floating-point operations of the generated inverse dynamics ({kinds}) | {r['codegen_flops']} | |")
    if r.get("codegen_compute_limit_us"):
        rows.append(f"| compute limit: those at 2 per cycle, {r['codegen_clock_hz'] / 1e9:.3g} GHz (µs); "
                    f"one call over it | {r['codegen_compute_limit_us']:.3g}; {r['codegen_ratio_to_limit']:.1f} | |")
    return rows
