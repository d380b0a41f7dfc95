"""Lumped-mass dynamic models of underwater cables, from Python.

The compiled core (``cable._cable``) does the work; this module adds the
parts that are plain Python (plotting, sweeps over executors).

>>> import cable
>>> s = cable.Scenario.preset("paper-free").set("simulation.duration", 2)
>>> run = cable.run(s)
>>> run.nodes.shape          # frames x (n + 1) x 2
"""

from ._cable import (
    Coupled,
    InternalError,
    Model,
    Run,
    Scenario,
    ScenarioError,
    __version__,
    modes,
    presets,
    run,
)
from ._cable import static  # noqa: F401  (a keyword-like name, exported as is)
from ._sweep import sweep

__all__ = [
    "Coupled",
    "InternalError",
    "Model",
    "Run",
    "Scenario",
    "ScenarioError",
    "__version__",
    "modes",
    "presets",
    "run",
    "static",
    "sweep",
]
