"""Lumped-mass dynamic models of underwater cables, from Python.

The compiled core (``cable._cable``) does the work; this module adds the
parts that are plain Python (plotting, sweeps over executors).

>>> import cable
>>> s = cable.Scenario.preset("paper-free").set("simulation.duration", 2)
>>> run = cable.run(s)
>>> run.nodes.shape          # frames x (n + 1) x 2
"""

from ._cable import (
    InternalError,
    Model,
    Scenario,
    ScenarioError,
    __version__,
    modes,
    presets,
)
from ._cable import static  # noqa: F401  (a keyword-like name, exported as is)

__all__ = [
    "InternalError",
    "Model",
    "Scenario",
    "ScenarioError",
    "__version__",
    "modes",
    "presets",
    "static",
]
