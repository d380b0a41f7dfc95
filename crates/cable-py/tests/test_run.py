"""cable.run: the CLI's run, bit for bit, in NumPy arrays."""

import json
import os
import signal
import threading
import time
import warnings

import numpy as np
import pytest

import cable
from conftest import numeric, read_json, same_bits, ticks_during


def short(preset, duration=2.0):
    return cable.Scenario.preset(preset).set("simulation.duration", duration)


def cli_run(cli, tmp_path, scenario, *flags):
    path = tmp_path / "scenario.toml"
    path.write_text(scenario.to_toml())
    out = tmp_path / "cli"
    cli("run", path, "--no-pictures", "--quiet", "--out", out, *flags)
    return out


def without_wall_times_and_model(info):
    info = dict(info)
    info.pop("wall_time_s")
    info.pop("model")
    return info


@pytest.mark.parametrize("preset", ["paper-free", "mooring-seabed-3d"])
def test_a_run_is_the_clis_frames_and_series_bit_for_bit(cli, tmp_path, preset):
    s = short(preset)
    run = cable.run(s, progress=False)
    out = cli_run(cli, tmp_path, s)
    header, frames = numeric(out / "frames.csv")
    d = s.dimensions
    assert run.nodes.shape == (len(frames), s.links + 1, d)
    assert same_bits(run.t, frames[:, 0])
    assert same_bits(run.nodes.reshape(len(frames), -1), frames[:, 1:])
    header, series = numeric(out / "series.csv")
    assert list(run.series) == header
    for j, name in enumerate(header):
        assert same_bits(run.series[name], series[:, j]), name
    cli_info = read_json(out / "run.json")
    assert without_wall_times_and_model(run.info) == without_wall_times_and_model(cli_info)
    assert run.status == "completed" and run.frames == len(frames)
    # Read-only arrays over Rust's own buffer (rust-numpy's container), not copies.
    for array in [run.t, run.nodes, *run.series.values()]:
        assert not array.flags.writeable
        assert type(array.base).__name__ == "PySliceContainer"


def test_tensions_when_asked(cli, tmp_path):
    s = short("paper-fixed", 1.0)
    run = cable.run(s, progress=False, tensions=True)
    assert cable.run(s, progress=False).tensions is None
    out = cli_run(cli, tmp_path, s, "--tensions")
    _, tensions = numeric(out / "tensions.csv")
    assert run.tensions.shape == (len(run.t), s.links + 1)
    assert same_bits(run.tensions, tensions[:, 1:])


def test_save_writes_the_clis_files(cli, tmp_path):
    s = short("tether-current", 1.0)
    run = cable.run(s, progress=False)
    mine = tmp_path / "mine"
    run.save(mine)
    out = cli_run(cli, tmp_path, s)
    names = sorted(p.name for p in out.iterdir())
    assert sorted(p.name for p in mine.iterdir()) == names
    for name in names:
        if name == "run.json":
            a, b = read_json(mine / name), read_json(out / name)
            assert without_wall_times_and_model(a) == without_wall_times_and_model(b)
        else:
            assert (mine / name).read_bytes() == (out / name).read_bytes(), name
    # Saved again over its own output: allowed; over anything else: refused.
    run.save(mine)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(OSError, match="cable"):
        run.save(foreign)
    assert (foreign / "notes.txt").read_text() == "mine"


def test_progress_goes_to_stderr(capsys):
    cable.run(short("paper-free", 0.5), progress=True)
    err = capsys.readouterr().err
    assert "paper-free: t = 0.50 s of 0.5 s (100%)" in err


def test_a_bad_scenario_raises_before_running():
    s = cable.Scenario.preset("paper-free")
    with pytest.raises(cable.ScenarioError) as e:
        s.set("simulation.frame_dt", -1.0)
    assert e.value.field == "simulation.frame_dt"


def test_ctrl_c_interrupts_a_long_run(tmp_path):
    """SIGINT during a run: KeyboardInterrupt, well before the run would end,
    also after a save (the CLI's output code, which in `cable` exits on SIGINT)."""
    cable.run(short("paper-free", 0.2), progress=False).save(tmp_path / "saved")
    # Minutes of work: the seabed's contact is stiff.
    s = cable.Scenario.preset("mooring-seabed").set("simulation.duration", 2000)
    # Python's own handler, also where the suite was started with SIGINT ignored
    # (a background job); the run must leave it in charge.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    try:
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            cable.run(s, progress=False)
        assert time.monotonic() - start < 10
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


def test_plot_without_matplotlib_says_how_to_get_it():
    run = cable.run(short("paper-free", 0.2), progress=False)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install matplotlib"):
            run.plot()
    else:
        import matplotlib

        matplotlib.use("Agg")
        fig = run.plot()
        assert len(fig.axes) == 2


def test_the_gil_is_released_while_rust_works():
    """Another Python thread keeps running during a run: its 1 ms sleeps are
    not held up (were the GIL held, each would wait for the run to let go of
    it, at best at its 50 ms signal polls)."""
    during, seconds = ticks_during(
        lambda: cable.run(
            cable.Scenario.preset("mooring-seabed").set("simulation.duration", 4), progress=False
        )
    )
    assert seconds > 0.1 and len(during) > 10
    assert np.median(np.diff(during)) < 0.02


def test_save_writes_the_run_as_recorded_whatever_is_done_to_series(tmp_path):
    """`series` is a read-only mapping of read-only arrays; `save` writes the
    recorded series, never a replacement (a wrong-length one used to be a
    Rust panic surfacing as OSError)."""
    run = cable.run(short("paper-free", 0.2), progress=False)
    run.save(tmp_path / "before")
    recorded = run.series["top_tension"].copy()
    with pytest.raises(TypeError):
        run.series["top_tension"] = np.zeros(run.frames)
    with pytest.raises(TypeError):
        run.series["y"] = np.zeros(3)
    with pytest.raises(TypeError):
        del run.series["top_tension"]
    with pytest.raises(ValueError):
        run.series["top_tension"][0] = 0.0
    assert same_bits(run.series["top_tension"], recorded)
    # Even an array made writeable again and edited is not what is saved.
    array = run.series["top_tension"]
    try:
        array.flags.writeable = True
    except ValueError:
        pass
    else:
        array[:] = 0.0
    run.save(tmp_path / "after")
    for name in ["series.csv", "frames.csv"]:
        assert (tmp_path / "after" / name).read_bytes() == (tmp_path / "before" / name).read_bytes()


def test_a_panic_in_save_stays_internal_error_and_a_write_failure_is_oserror(tmp_path):
    run = cable.run(short("paper-free", 0.2), progress=False)
    (tmp_path / "file").write_text("not a directory")
    with pytest.raises(OSError) as e:
        run.save(tmp_path / "file" / "out")
    assert not isinstance(e.value, cable.InternalError)


def test_ctrl_c_stays_python_s_when_a_thread_imports_cable_first():
    """A dask worker imports `cable` off the main thread: Ctrl-C must still
    be KeyboardInterrupt, not the CLI's exit of the whole process."""
    import subprocess
    import sys
    script = (
        "import os, signal, threading, time\n"
        "t = threading.Thread(target=lambda: __import__('cable')); t.start(); t.join()\n"
        "import cable, tempfile\n"
        "cable.run(cable.Scenario.preset('paper-free').set({'simulation.duration': 0.05, 'cable.links': 4}),"
        " progress=False).save(tempfile.mkdtemp() + '/o')\n"
        "try:\n"
        "    os.kill(os.getpid(), signal.SIGINT); time.sleep(2)\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt')\n"
        "print('alive')\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["KeyboardInterrupt", "alive"], (done.stdout, done.stderr)
