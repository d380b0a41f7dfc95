"""Nothing panics across the FFI boundary."""

import pytest

import cable


def test_a_rust_panic_is_a_python_exception():
    with pytest.raises(cable.InternalError, match="internal error.*boom") as e:
        cable._cable._panic("boom")
    assert isinstance(e.value, RuntimeError)
    # The interpreter goes on.
    assert cable.Scenario.preset("paper-free").links == 60
