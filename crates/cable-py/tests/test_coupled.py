"""cable.Coupled: the coupling stepper from Python."""

import numpy as np
import pytest

import cable
from conftest import same_bits


@pytest.fixture()
def moored():
    """paper-fixed, 10 links, from its static shape to an anchor 150 m out and down."""
    return cable.Scenario.preset("paper-fixed").set(
        {"cable.links": 10, "initial.shape": "static", "initial.anchor": [150.0, -150.0]}
    )


def test_the_force_at_rest_is_the_static_hang_off_force(moored):
    c = cable.Coupled(moored)
    assert c.dimensions == 2 and c.time == 0.0
    expected = cable.static(moored)["info"]["hang_off_force"]
    # Two solves of the same equilibrium, each to the static solver's tolerance.
    assert np.allclose(c.force, expected, rtol=1e-6, atol=0)


def test_steps_repeat_and_states_round_trip(moored):
    c = cable.Coupled(moored)
    q0 = c.q
    y0 = -q0[0]  # the hang-off's z at rest
    pos = lambda t: np.array([0.0, y0 + 0.5 * np.sin(0.8 * t)])
    vel = lambda t: np.array([0.0, 0.4 * np.cos(0.8 * t)])
    acc = lambda t: np.array([0.0, -0.32 * np.sin(0.8 * t)])
    dt = 0.05
    f1 = c.step(0.0, dt, pos(dt), vel(dt), acc(dt))
    # A correction step with a new guess, then the first guess again: identical.
    c.step(0.0, dt, pos(dt) + [0.0, 0.01], vel(dt), acc(dt))
    assert same_bits(c.step(0.0, dt, pos(dt), vel(dt), acc(dt)), f1)
    saved = c.state()
    forces = [c.step(k * dt, dt, pos((k + 1) * dt), vel((k + 1) * dt), acc((k + 1) * dt)) for k in range(1, 6)]
    end = c.state()
    c.set_state(saved)
    again = [c.step(k * dt, dt, pos((k + 1) * dt), vel((k + 1) * dt), acc((k + 1) * dt)) for k in range(1, 6)]
    assert same_bits(np.array(forces), np.array(again))
    assert same_bits(c.state(), end)
    # The heave moves the tension.
    assert not np.allclose(forces[-1], f1)


def test_stiffness_and_damping_are_matrices(moored):
    c = cable.Coupled(moored)
    k = c.stiffness()
    assert k.shape == (2, 2)
    # A taut mooring line resists being pulled away: K positive definite, symmetric.
    assert np.allclose(k, k.T, rtol=1e-6) and np.all(np.linalg.eigvalsh(0.5 * (k + k.T)) > 0)
    assert c.damping().shape == (2, 2)


def test_bad_calls_raise_value_errors(moored):
    c = cable.Coupled(moored)
    z = np.zeros(2)
    with pytest.raises(ValueError, match="pos has 3 components, expected 2"):
        c.step(0.0, 0.1, np.zeros(3), z, z)
    with pytest.raises(ValueError, match="dt"):
        c.step(0.0, -0.1, z, z, z)
    with pytest.raises(ValueError, match="state"):
        c.set_state(np.zeros(3))
    with pytest.raises(ValueError):
        c.step(5.0, 0.1, z, z, z)
    # A wrong type names its argument (PyO3's message named none).
    with pytest.raises(TypeError, match="^t must be a real number, not NoneType$"):
        c.step(None, 0.1, z, z, z)
    with pytest.raises(TypeError, match="^dt must be a real number, not ndarray$"):
        c.step(0.0, np.array([0.1]), z, z, z)
    assert c.step(np.float64(0.0), np.float32(0.1), z, z, z).shape == (2,)
    with pytest.raises(ValueError, match="count must be at least 1, not -1"):
        cable.modes(moored, -1)


def test_a_loop_clock_k_dt_is_the_cables_time_to_rounding():
    """`c.step(k * dt, dt, ...)`: 6 * 0.05 is 0.30000000000000004, the cable's
    0.25 + 0.05 is 0.3; a few ulps apart is the same time. Far off is refused."""
    c = cable.Coupled(cable.Scenario.preset("paper-free").set("cable.links", 10))
    z = np.zeros(2)
    dt = 0.05
    for k in range(40):
        c.step(k * dt, dt, z, z, z)
    assert c.time == 39 * dt + dt
    # A repeat of the last step from its start to rounding.
    t = 39 * dt
    c.step(np.nextafter(t, 1.0), dt, z, z, z)
    with pytest.raises(ValueError, match="a step from t"):
        c.step(c.time + 1e-9, dt, z, z, z)
    with pytest.raises(ValueError, match="a step from t"):
        c.step(c.time - 1e-9, dt, z, z, z)
