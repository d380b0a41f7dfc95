"""Shared helpers: the CLI's binary (to compare against) and exact CSV reading."""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def cli_path():
    """The `cable` binary: $CABLE_BIN (set by `cargo xtask test`), else target/debug."""
    path = pathlib.Path(os.environ.get("CABLE_BIN", ROOT / "target" / "debug" / "cable"))
    if not path.exists():
        pytest.fail(f"the CLI binary {path} is missing: build it (cargo build -p cable-cli) or set CABLE_BIN")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs `cable ARGS...`; returns the CompletedProcess (check=False)."""
    path = cli_path()

    def run(*args, check=True, cwd=None):
        done = subprocess.run(
            [str(path), *map(str, args)], capture_output=True, text=True, cwd=cwd
        )
        if check and done.returncode != 0:
            raise AssertionError(f"cable {' '.join(map(str, args))} failed: {done.stderr}")
        return done

    return run


def read_csv(path):
    """header, rows: every number parsed by Python's float (correctly rounded)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def numeric(path):
    """header and a float64 array of a numeric CSV file."""
    header, rows = read_csv(path)
    return header, np.array([[float(v) for v in row] for row in rows], dtype=np.float64)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def same_bits(a, b):
    """Identical float64 arrays, bit for bit (so -0 != 0 and NaN == NaN of the same bits)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and a.view(np.uint64).tobytes() == b.view(np.uint64).tobytes()


def ticks_during(call, settle=0.0):
    """Runs `call()` while another thread ticks every 1 ms, and gives the
    ticks that fell within the call (an array of `time.monotonic()` stamps)
    and the call's length in seconds. `settle` s of ticking come first. With
    the GIL held through the call the ticker stalls; released, it ticks on.
    """
    import threading
    import time

    stamps, done = [], threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        time.sleep(settle)
        start = time.monotonic()
        call()
        end = time.monotonic()
    finally:
        done.set()
        ticker.join()
    return np.array([s for s in stamps if start <= s <= end]), end - start
