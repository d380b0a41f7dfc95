"""Scenarios: presets, files, TOML text, `set`, and errors that carry the CLI's message."""

import pickle

import pytest

import cable


def test_presets_are_the_clis(cli):
    listed = [line.split()[0] for line in cli("presets").stdout.splitlines() if line.strip()]
    assert [name for name, _ in cable.presets()] == listed


def test_every_preset_reads_back_from_its_toml():
    for name, _ in cable.presets():
        s = cable.Scenario.preset(name)
        assert cable.Scenario.from_toml(s.to_toml()) == s, name


def test_set_returns_a_new_validated_scenario():
    s = cable.Scenario.preset("paper-free")
    t = s.set("cable.links", 40)
    assert (s.links, t.links) == (60, 40)
    assert t != s
    # Fields that must change together, at once.
    fixed = cable.Scenario.preset("paper-fixed")
    with pytest.raises(cable.ScenarioError, match="initial.anchor"):
        fixed.set("initial.shape", "static")
    both = fixed.set({"initial.shape": "static", "initial.anchor": [150.0, -150.0]})
    assert 'anchor = [150.0, -150.0]' in both.to_toml()
    # An int for a float field is taken as a float.
    assert "duration = 2.0" in s.set("simulation.duration", 2).to_toml()


def test_a_bad_value_names_the_field():
    s = cable.Scenario.preset("paper-free")
    with pytest.raises(cable.ScenarioError) as e:
        s.set("cable.length", -5.0)
    assert e.value.field == "cable.length"
    assert e.value.file.startswith("paper-free with cable.length")
    assert e.value.line is None
    assert "cable.length" in str(e.value)
    with pytest.raises(cable.ScenarioError) as e:
        s.set("cable.linkz", 3)
    assert e.value.field == "cable.linkz"
    assert "unknown field" in str(e.value)
    # A ScenarioError is a ValueError.
    with pytest.raises(ValueError):
        s.set("cable.links", "many")


def test_a_bad_file_gives_file_line_field_and_the_clis_message(cli, tmp_path):
    text = cable.Scenario.preset("paper-free").to_toml()
    lines = text.splitlines()
    at = next(i for i, l in enumerate(lines) if l.startswith("length ="))
    lines[at] = "length = -240.0"
    path = tmp_path / "bad.toml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(cable.ScenarioError) as e:
        cable.Scenario.load(path)
    assert e.value.file == str(path)
    assert e.value.line == at + 1
    assert e.value.field == "cable.length"
    done = cli("check", path, check=False)
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {e.value}"
    assert [d[:2] for d in e.value.diagnostics] == [(at + 1, "cable.length")]


def test_malformed_toml_and_unknown_presets():
    with pytest.raises(cable.ScenarioError) as e:
        cable.Scenario.from_toml('name = "x"\n[cable]\nlinks = [\n', file="x.toml")
    assert e.value.file == "x.toml" and e.value.line is not None
    with pytest.raises(cable.ScenarioError, match="no preset named `nope`"):
        cable.Scenario.preset("nope")
    with pytest.raises(cable.ScenarioError, match="cannot read"):
        cable.Scenario.load("/nonexistent/scenario.toml")


def test_scenarios_pickle_as_their_toml(tmp_path):
    s = cable.Scenario.preset("tether-current").set("simulation.duration", 3)
    assert pickle.loads(pickle.dumps(s)) == s
    # A file's directory goes along: its relative paths (platform.track) still resolve.
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "s.toml"
    path.write_text(s.to_toml())
    loaded = cable.Scenario.load(path)
    assert loaded.source_dir == str(tmp_path / "sub") and s.source_dir is None
    again = pickle.loads(pickle.dumps(loaded))
    assert again == loaded and again.source_dir == loaded.source_dir


def test_a_file_loaded_by_a_relative_path_keeps_its_directory_absolute(tmp_path, monkeypatch):
    """`Scenario.load("../trk/s.toml")`, then `os.chdir`: its track is still
    found (the directory was kept as written, and lost with the chdir)."""
    (tmp_path / "trk").mkdir()
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "trk" / "ship.csv").write_text("t,x,y,z\n0,0,0,0\n1,0,0,0.1\n")
    monkeypatch.chdir(tmp_path / "trk")  # where `set` reads the track
    s = cable.Scenario.preset("tether-crossflow").set({
        "simulation.duration": 0.2, "cable.links": 4, "platform.surge": None, "platform.heave": None,
        "platform.track": "ship.csv"})
    (tmp_path / "trk" / "s.toml").write_text(s.to_toml())
    monkeypatch.chdir(tmp_path / "elsewhere")
    loaded = cable.Scenario.load("../trk/s.toml")
    assert loaded.source_dir == str(tmp_path / "trk")
    monkeypatch.chdir(tmp_path)
    assert cable.run(loaded, progress=False).t.shape[0] > 1


def test_none_removes_a_field():
    tomllib = pytest.importorskip("tomllib")
    s = cable.Scenario.preset("mooring-seabed")
    assert "angles" in tomllib.loads(s.to_toml())["initial"]
    # A static start from an angles one: the angles must go, with the shape.
    static = s.set({"initial.shape": "static", "initial.anchor": [200.0, -100.0], "initial.angles": None})
    initial = tomllib.loads(static.to_toml())["initial"]
    assert initial["shape"] == "static" and "angles" not in initial
    # One field at a time; removing what is absent is nothing.
    assert static.set("initial.angles", None).to_toml() == static.to_toml()
    assert static.set("no_such_table.x", None).to_toml() == static.to_toml()
    with pytest.raises(TypeError):
        s.set("initial.angles")


def test_a_numpy_array_is_a_list():
    import numpy as np

    s = cable.Scenario.preset("paper-free")
    n = s.set("cable.links", 6)
    a = n.set({"initial.shape": "angles", "initial.angles": np.full(6, 0.5)})
    b = n.set({"initial.shape": "angles", "initial.angles": [0.5] * 6})
    assert a.to_toml() == b.to_toml()
