"""cable.static and cable.modes give the CLI's `cable static` / `cable modes` data."""

import numpy as np
import pytest

import cable
from conftest import numeric, read_csv, read_json, same_bits


@pytest.mark.parametrize(
    "preset", ["paper-fixed", "mooring-seabed", "tether-crossflow", "mooring-seabed-3d"]
)
def test_static_is_the_clis(cli, tmp_path, preset):
    s = cable.Scenario.preset(preset)
    got = cable.static(s)
    out = tmp_path / "static"
    cli("static", preset, "--out", out)
    header, shape = numeric(out / "shape.csv")
    assert same_bits(got["nodes"], shape[:, 1:])
    header, tensions = numeric(out / "tensions.csv")
    assert list(got["tensions"]) == header
    for j, name in enumerate(header):
        assert same_bits(got["tensions"][name], tensions[:, j]), name
    expected = read_json(out / "static.json")
    assert got["info"] == expected
    assert same_bits(got["q"], expected["q"])
    if preset == "mooring-seabed-3d":
        # The nodes are in the world frame: the prescribed heave starts the
        # hang-off 0.42 m down, and the end is at the anchor on the bed.
        assert -0.43 < got["nodes"][0, 2] < -0.4
        assert np.allclose(got["nodes"][-1], [200.0, 0.0, -100.0], atol=1e-9)


@pytest.mark.parametrize("preset", ["paper-free", "paper-free-3d"])
def test_modes_are_the_clis(cli, tmp_path, preset):
    s = cable.Scenario.preset(preset).set("cable.links", 12)
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    got = cable.modes(s, 4)
    out = tmp_path / "modes"
    cli("modes", path, "-k", 4, "--out", out)
    header, rows = read_csv(out / "modes.csv")
    assert list(got["modes"]) == header
    for j, name in enumerate(header):
        column = [r[j] for r in rows]
        if name == "main_dof":
            assert got["modes"][name] == column
        else:
            assert same_bits(got["modes"][name], [float(v) for v in column]), name
    header, shapes = read_csv(out / "mode_shapes.csv")
    assert got["dofs"] == [r[0] for r in shapes]
    values = np.array([[float(v) for v in r[1:]] for r in shapes])
    assert same_bits(got["q"], values[:, 0])
    assert same_bits(got["shapes"], values[:, 1:])
    _, nodes = numeric(out / "mode_nodes.csv")
    d = s.dimensions
    assert same_bits(got["nodes"], nodes[:, 1 : 1 + d])
    for k in range(4):
        assert same_bits(got["node_shapes"][k], nodes[:, 1 + d * (k + 1) : 1 + d * (k + 2)]), k
    # The lowest mode of a hanging chain is slow and stable.
    assert got["stable"] and 0 < got["modes"]["omega"][0] < got["modes"]["omega"][1]


def test_no_equilibrium_is_an_error():
    s = cable.Scenario.preset("paper-fixed")
    text = s.to_toml().replace('shape = "l"', 'shape = "static"\nanchor = [250.0, -10.0]')
    with pytest.raises(ValueError, match="no static equilibrium"):
        cable.static(cable.Scenario.from_toml(text))


def test_a_line_pushed_down_a_slope_is_unstable_out_of_its_plane(cli, tmp_path):
    # The grounded stretch runs down the bed to its anchor in compression:
    # stable in its plane, it buckles sideways on the frictionless bed of the
    # static solve, and cable.static says so as `cable static` does.
    s = cable.Scenario.preset("mooring-seabed-3d").set(
        {
            "initial.shape": "static",
            "initial.anchor": [150.0, -130.0],
            "initial.angles": None,
            "cable.links": 40,
            "seabed.slope": [-0.2, 0.0],
            "seabed.friction": 0.0,
            "platform.motion": "fixed",
            "platform.sway": None,
            "platform.heave": None,
        }
    )
    got = cable.static(s)
    assert got["info"]["stable"] is False
    assert got["info"]["anchor_axial"] < -100.0
    path = tmp_path / "pushed.toml"
    path.write_text(s.to_toml())
    out = tmp_path / "static"
    cli("static", path, "--out", out)
    assert got["info"] == read_json(out / "static.json")


def test_a_mooring_in_a_cross_current_is_solved_in_space(cli, tmp_path):
    """Anchored along +x, the current along +y: cable.static solves it in
    space as `cable static` does, bit for bit, and the coupling stepper
    starts from that shape, its force at rest the static hang-off force."""
    s = cable.Scenario.preset("mooring-seabed-3d").set(
        {
            "cable.links": 30,
            "platform.motion": "fixed",
            "platform.heave": None,
            "platform.sway": None,
            "initial.shape": "static",
            "initial.angles": None,
            "initial.heading": 0.0,
            "initial.anchor": [200.0, -100.0],
            "drag": {"model": "morison"},
            "water.current": 0.6,
            "water.current_heading": 90.0,
        }
    )
    got = cable.static(s)
    assert got["info"]["solved_in_space"] and got["info"]["stable"]
    nodes = got["nodes"]
    assert nodes.shape == (31, 3)
    # Downstream of the anchor's plane, the end held at the anchor.
    assert nodes[:, 1].max() > 2.0
    assert np.allclose(nodes[-1], [200.0, 0.0, -100.0], atol=1e-9)
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    out = tmp_path / "static"
    cli("static", path, "--out", out)
    header, shape = numeric(out / "shape.csv")
    assert same_bits(nodes, shape[:, 1:])
    header, tensions = numeric(out / "tensions.csv")
    for j, name in enumerate(header):
        assert same_bits(got["tensions"][name], tensions[:, j]), name
    assert got["info"] == read_json(out / "static.json")
    c = cable.Coupled(s)
    assert c.dimensions == 3
    # Two solves of the same equilibrium, each to the static solver's tolerance.
    assert np.allclose(c.force, got["info"]["hang_off_force"], rtol=1e-6, atol=0)
    # Its stiffness is solved in space too: the current couples the axes.
    k = np.asarray(c.stiffness())
    assert k.shape == (3, 3) and np.all(np.isfinite(k)) and abs(k[0, 1]) > 1e-2
