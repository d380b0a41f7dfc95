"""cable.sweep: `cable sweep`'s rows, here or on any Executor (dask.distributed)."""

import csv

import pytest

import cable

KEYS = {"cable.links": [6, 8, 0], "simulation.duration": [0.3, 0.5]}


@pytest.fixture(scope="module")
def base():
    return cable.Scenario.preset("paper-free").set("simulation.duration", 0.5)


def comparable(rows):
    """Rows without the wall time, as summary.csv's text (numbers shortest round-trip)."""
    out = []
    for row in rows:
        row = dict(row)
        row.pop("wall_time_s")
        out.append({k: ("" if v is None else repr(v) if isinstance(v, float) else str(v)) for k, v in row.items()})
    return out


def test_rows_are_the_clis_and_a_bad_case_is_a_row(cli, tmp_path, base):
    rows = cable.sweep(base, KEYS)
    assert [r["case"] for r in rows] == list(range(6))
    assert [(r["cable.links"], r["simulation.duration"]) for r in rows][:3] == [(6, 0.3), (6, 0.5), (8, 0.3)]
    bad = [r for r in rows if r["cable.links"] == 0]
    assert [r["status"] for r in bad] == ["invalid", "invalid"]
    assert all("cable.links" in r["error"] for r in bad)
    good = [r for r in rows if r["cable.links"] != 0]
    assert all(r["status"] == "completed" and r["max_top_tension"] > r["min_top_tension"] > 0 for r in good)
    path = tmp_path / "base.toml"
    path.write_text(base.to_toml())
    out = tmp_path / "sweep"
    done = cli("sweep", path, "--set", "cable.links=6,8,0", "--set", "simulation.duration=0.3,0.5",
               "--jobs", 1, "--out", out, check=False)
    assert done.returncode == 4, done.stderr  # some cases invalid
    with open(out / "summary.csv", newline="") as f:
        expected = list(csv.DictReader(f))
    for row in expected:
        row.pop("wall_time_s")
    mine = comparable(rows)
    for a, b in zip(mine, expected):
        # The CLI's error names its own file; the rest is the same text.
        a.pop("error"), b.pop("error")
    assert mine == expected


def test_a_dask_cluster_gives_the_same_rows(base):
    import distributed
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        rows = cable.sweep(base, KEYS, executor=client.get_executor())
    assert comparable(rows) == comparable(cable.sweep(base, KEYS))


def test_cases_pickle(base):
    import pickle

    from cable import _sweep

    task = (base.to_toml(), base.name, 0, [("cable.links", cable._cable._toml_text(6))])
    again = pickle.loads(pickle.dumps((_sweep.run_case, task)))
    assert again[0](again[1])["status"] == "completed"


def test_a_bad_sweep_is_refused_before_anything_runs_as_by_the_cli(cli, tmp_path, base):
    """A key the base has not, or one beside its own table: a ValueError
    with `cable sweep`'s message, not a row of `invalid` per case."""
    with pytest.raises(ValueError, match="end.masss") as bad:
        cable.sweep(base, {"end.masss": [1, 2]})
    done = cli("sweep", "paper-free", "--set", "end.masss=1,2", "--out", tmp_path / "o", check=False)
    assert done.returncode == 2
    assert str(bad.value) in done.stderr
    with pytest.raises(ValueError, match="overlaps"):
        cable.sweep(base, {"end.mass": [1.0], "end": [{"kind": "free", "mass": 5.0}]})


def test_numpy_bools_are_bools(base):
    """`np.True_` is TOML's true, not 1.0 (which made every row invalid)."""
    np = pytest.importorskip("numpy")
    assert cable._cable._toml_text(np.True_) == "true"
    rows = cable.sweep(base.set("cable.links", 4), {"output.tensions": np.array([True, False])})
    assert [r["status"] for r in rows] == ["completed", "completed"]
    assert "tensions = true" in base.set("output.tensions", np.True_).to_toml()
