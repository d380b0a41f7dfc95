"""Run.plot(): the nodes at a few frames and the series, with matplotlib."""


def plot(run, frames=6, show=False):
    """Draws `frames` snapshots of the cable and its series; returns the figure.

    Needs matplotlib (``pip install matplotlib``, or ``pip install
    ./crates/cable-py[plot]``); without it, says so in an ImportError.
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "Run.plot() draws with matplotlib, which is not installed: "
            "`pip install matplotlib` (or install cable with the `plot` extra), "
            "or save the run with Run.save(dir) and draw it with `cable plot dir`"
        ) from e
    import numpy as np

    nodes = run.nodes
    fig, (shape, series) = plt.subplots(1, 2, figsize=(12, 5))
    picks = np.unique(np.linspace(0, len(run.t) - 1, max(frames, 1)).round().astype(int))
    for k in picks:
        # x and the last coordinate (z up), planar or 3D.
        shape.plot(nodes[k, :, 0], nodes[k, :, -1], label=f"t = {run.t[k]:g} s")
    shape.set_xlabel("x (m)")
    shape.set_ylabel("z (m)")
    shape.set_aspect("equal", adjustable="datalim")
    shape.legend(fontsize="small")
    for name in ("top_tension", "anchor_tension"):
        if name in run.series:
            series.plot(run.t, run.series[name], label=name)
    series.set_xlabel("t (s)")
    series.set_ylabel("N")
    series.legend(fontsize="small")
    fig.suptitle(run.info.get("name", ""))
    if show:
        plt.show()
    return fig
