"""Model.accelerations from Python against the same loop in Rust, same session.

Run by hand, with the package and the Rust loop both built in release:

    maturin develop --release -m crates/cable-py/Cargo.toml
    cargo build --release -p cable-py --example accel_loop
    python crates/cable-py/bench/python_overhead.py [PRESET]

Prints the time per state of a batch of 10 000 states in one call, the Rust
loop's over the same states (crates/cable-py/examples/accel_loop.rs), their
ratio, and the time of one call with one state (the call's overhead is that
less the Rust time per state). The machine is shared: the Rust loop and the
Python batch are timed in turn, REPEATS times, and each figure is the least
of its medians (the least disturbed).
"""

import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import cable

ROOT = pathlib.Path(__file__).resolve().parents[3]
K = 10_000
ROUNDS = 7
REPEATS = 7


def median_ns(f, rounds, per):
    times = []
    for _ in range(rounds):
        start = time.perf_counter_ns()
        f()
        times.append((time.perf_counter_ns() - start) / per)
    return float(np.median(times))


def main(preset="paper-free"):
    model = cable.Model(cable.Scenario.preset(preset))
    rng = np.random.default_rng(1)
    q = rng.normal(0.0, 0.3, size=(K, model.dof))
    qd = rng.normal(0.0, 0.5, size=(K, model.dof))
    one_q, one_qd = q[0].copy(), qd[0].copy()
    calls = 2000
    rust, batch, single = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "states.f64"
        np.concatenate([q.ravel(), qd.ravel()]).astype("<f8").tofile(path)
        exe = ROOT / "target" / "release" / "examples" / "accel_loop"
        for _ in range(REPEATS):
            out = subprocess.run([str(exe), preset, str(path), str(K), str(ROUNDS)],
                                 capture_output=True, text=True, check=True).stdout.split()
            rust_name = out[0]
            rust.append(float(out[1]))
            batch.append(median_ns(lambda: model.accelerations(q, qd, 0.0), ROUNDS, K))
            single.append(median_ns(
                lambda: [model.accelerations(one_q, one_qd, 0.0) for _ in range(calls)], ROUNDS, calls))
    rust = [rust_name, min(rust)]
    batch, single = min(batch), min(single)
    rust_ns = float(rust[1])
    print(f"{preset}: model {model.model} (Rust: {rust[0]}), dof {model.dof}")
    print(f"  batch of {K} from Python: {batch:.0f} ns/state")
    print(f"  Rust loop, same states:   {rust_ns:.0f} ns/state")
    print(f"  ratio Python/Rust:        {batch / rust_ns:.3f}")
    print(f"  one call, one state:      {single:.0f} ns (overhead {single - rust_ns:.0f} ns over the Rust time per state)")


if __name__ == "__main__":
    main(*sys.argv[1:])
