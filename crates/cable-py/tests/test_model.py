"""Model: the terms of Eq. 9 against the CLI and against each other."""

import numpy as np
import pytest

import cable
from conftest import numeric, same_bits, ticks_during


@pytest.fixture(scope="module")
def paper_free():
    return cable.Model(cable.Scenario.preset("paper-free"))


def states(model, k, seed=7):
    """k states of small random angles and rates (y near 0)."""
    rng = np.random.default_rng(seed)
    q = rng.normal(0.0, 0.3, size=(k, model.dof))
    qd = rng.normal(0.0, 0.5, size=(k, model.dof))
    return q, qd


def test_accelerations_are_the_clis_accel(cli, tmp_path, paper_free):
    m = paper_free
    n = m.links
    q, qd = states(m, 5)
    header = ["y"] + [f"th{i}" for i in range(1, n + 1)] + ["yd"] + [f"thd{i}" for i in range(1, n + 1)]
    rows = [",".join(repr(float(v)) for v in np.concatenate([a, b])) for a, b in zip(q, qd)]
    path = tmp_path / "states.csv"
    path.write_text(",".join(header) + "\n" + "\n".join(rows) + "\n")
    out = tmp_path / "qdd.csv"
    cli("accel", "--links", n, "--end", "free", "--states", path, "--out", out)
    _, expected = numeric(out)
    assert same_bits(m.accelerations(q, qd, 0.0), expected)


def test_a_batch_is_the_states_one_by_one(paper_free):
    m = paper_free
    q, qd = states(m, 16)
    batch = m.accelerations(q, qd, 0.5)
    assert batch.shape == (16, m.dof)
    one = np.array([m.accelerations(a, b, 0.5) for a, b in zip(q, qd)])
    assert same_bits(batch, one)
    times = np.linspace(0.0, 3.0, 16)
    per = m.accelerations(q, qd, times)
    assert same_bits(per[3], m.accelerations(q[3], qd[3], times[3]))
    # Lists and non-contiguous arrays are read as well.
    assert same_bits(m.accelerations(list(q[0]), list(qd[0])), m.accelerations(q[0], qd[0]))
    wide = np.zeros((4, 2 * m.dof))
    wide[:, ::2] = q[:4]
    assert same_bits(m.accelerations(wide[:, ::2], qd[:4]), m.accelerations(q[:4], qd[:4]))


def test_wrong_shapes_name_the_expected_shape(paper_free):
    m = paper_free
    d = m.dof
    with pytest.raises(ValueError, match=rf"q has shape \(3,\); expected \({d},\) for one state or \(k, {d}\)"):
        m.accelerations(np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match=rf"qd has shape \(2, {d}\); expected q's shape \(3, {d}\)"):
        m.accelerations(np.zeros((3, d)), np.zeros((2, d)))
    with pytest.raises(ValueError, match=r"t has shape \(2,\); expected a number or \(3,\)"):
        m.accelerations(np.zeros((3, d)), np.zeros((3, d)), np.zeros(2))
    with pytest.raises(ValueError, match=rf"expected \({d},\), one state"):
        m.mass_matrix(np.zeros((2, d)))
    with pytest.raises(ValueError, match="q has shape"):
        m.node_positions(np.zeros((2, 2, d)))
    with pytest.raises(ValueError, match="not an array of numbers"):
        m.energy(["a"] * d, np.zeros(d))


def test_kinetic_energy_is_half_qd_mass_qd(paper_free):
    m = paper_free
    q, qd = states(m, 3, seed=3)
    for a, b in zip(q, qd):
        mass = m.mass_matrix(a)
        assert np.allclose(mass, mass.T, rtol=0, atol=1e-12 * np.abs(mass).max())
        assert np.all(np.linalg.eigvalsh(mass) > 0)
        kinetic = 0.5 * b @ mass @ b
        assert m.energy(a, b)["kinetic"] == pytest.approx(kinetic, rel=1e-12)


def test_the_start_is_the_clis_first_frame(cli, tmp_path):
    """Nodes and energy at q(0), q̇(0) against frames.csv and series.csv's first row."""
    for preset in ["paper-free", "tether-crossflow"]:
        s = cable.Scenario.preset(preset)
        m = cable.Model(s)
        q0, qd0 = s.initial_state()
        out = tmp_path / preset
        cli("run", preset, "--duration", 0.2, "--no-pictures", "--quiet", "--out", out)
        _, frames = numeric(out / "frames.csv")
        header, series = numeric(out / "series.csv")
        nodes = m.node_positions(q0)
        assert nodes.shape == (m.links + 1, m.dimensions)
        assert same_bits(nodes.ravel(), frames[0, 1:])
        e = m.energy(q0, qd0)
        assert e["kinetic"] == series[0, header.index("kinetic")]
        assert e["potential"] == series[0, header.index("potential")]
        batch = m.node_positions(np.stack([q0, q0]))
        assert batch.shape == (2, m.links + 1, m.dimensions)


def test_the_3d_mass_matrix_gives_the_kinetic_energy():
    """In 3D, ½ q̇ᵀ M q̇ is the kinetic energy for rates normal to the links."""
    m = cable.Model(cable.Scenario.preset("paper-free-3d"))
    assert m.dimensions == 3 and m.dof == 3 * (m.links + 1)
    rng = np.random.default_rng(5)
    q = np.zeros(m.dof)
    q[:3] = rng.normal(size=3)
    e = rng.normal(size=(m.links, 3))
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    q[3:] = e.ravel()
    mass = m.mass_matrix(q)
    assert np.allclose(mass, mass.T, rtol=0, atol=1e-12 * np.abs(mass).max())
    for _ in range(3):
        ed = rng.normal(size=(m.links, 3))
        ed -= np.sum(ed * e, axis=1, keepdims=True) * e
        qd = np.concatenate([rng.normal(size=3), ed.ravel()])
        kinetic = 0.5 * qd @ mass @ qd
        assert m.energy(q, qd)["kinetic"] == pytest.approx(kinetic, rel=1e-10)


def test_the_3d_mass_matrix_reduces_to_the_planar_one():
    """In the x–z plane, Gᵀ M₃ G is the planar I(q), G mapping (ẏ, θ̇) to the 3D rates."""
    planar = cable.Model(cable.Scenario.preset("paper-free"))
    space = cable.Model(cable.Scenario.preset("paper-free").set("dimensions", 3))
    n = planar.links
    rng = np.random.default_rng(11)
    q = np.concatenate([[rng.normal()], rng.uniform(-1.2, 1.2, n)])
    q3 = np.zeros(space.dof)
    q3[2] = -q[0]
    g = np.zeros((space.dof, planar.dof))
    g[2, 0] = -1.0
    for i in range(1, n + 1):
        s, c = np.sin(q[i]), np.cos(q[i])
        q3[3 * i : 3 * i + 3] = [s, 0.0, -c]
        g[3 * i : 3 * i + 3, i] = [c, 0.0, s]
    want = planar.mass_matrix(q)
    got = g.T @ space.mass_matrix(q3) @ g
    assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max()


@pytest.mark.parametrize("method", ["accelerations", "energy", "node_positions"])
def test_a_batch_runs_with_the_gil_released(paper_free, method):
    """Another Python thread keeps ticking while a batch is computed: its
    1 ms sleeps are not held up for the length of the batch. Holding the
    GIL, the batch lets it tick at most once; released, every millisecond.
    The batch grows until it lasts 30 ms, whatever the machine's speed."""
    m = paper_free
    k = 5000
    while True:
        Q = np.zeros((k, m.dof))
        call = {
            "accelerations": lambda: m.accelerations(Q, Q),
            "energy": lambda: m.energy(Q, Q),
            "node_positions": lambda: m.node_positions(Q),
        }[method]
        during, seconds = ticks_during(call, settle=0.005)
        if seconds >= 0.03 or k >= 400000:
            break
        k *= 2
    assert len(during) >= 3, f"{len(during)} ticks in a {seconds:.3f} s batch of {k}"
    assert np.max(np.diff(during)) < 0.5 * seconds
