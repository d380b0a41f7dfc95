"""cable.sweep: the product of values set on a base scenario, one case per
task on any concurrent.futures.Executor, each row as `cable sweep` writes it."""

import itertools

from . import _cable


def run_case(task):
    """One task: (base TOML, source, case index, [(key, TOML text), ...], source dir).

    A module-level function of plain strings, so that it pickles to other
    processes and machines (dask.distributed, Ray, ProcessPoolExecutor).
    """
    return _cable._run_case(*task)


def sweep(base, settings, executor=None):
    """Runs `base` (a Scenario) with every combination of `settings`.

    settings: {dotted key: iterable of values}; the product is taken in
    the dict's order, the last key changing fastest (as `cable sweep`).
    executor: any concurrent.futures.Executor (a dask.distributed
    ``Client.get_executor()``, ``ProcessPoolExecutor``, ...); None runs the
    cases here, one after the other (each with the GIL released).

    Returns a list of dicts, one per case in case order, with summary.csv's
    columns: ``case``, each key with its value as given, ``status``
    (completed, failed, invalid), ``max_top_tension``, ``min_top_tension``,
    ``max_anchor_tension``, ``max_tip_excursion`` (None where there is none),
    ``frames``, ``t_end``, ``wall_time_s``, ``error``. A bad case is a row,
    never an exception; a bad sweep is a ValueError before anything runs,
    as ``cable sweep``'s usage errors (a key the base has not, a key set
    twice or beside its own table, a problem of the base that every case
    keeps). ``pandas.DataFrame(rows)`` makes a table of it.
    """
    keys = list(settings)
    axes = [list(settings[k]) for k in keys]
    text, source, where = base.to_toml(), base.name, base.source_dir
    texts = [[_cable._toml_text(v) for v in values] for values in axes]
    _cable._check_sweep(text, source, list(zip(keys, texts)), where)
    cases = list(itertools.product(*axes))
    tasks = [
        (text, source, i, [(k, t) for k, t in zip(keys, case_texts)], where)
        for i, case_texts in enumerate(itertools.product(*texts))
    ]
    if executor is None:
        results = [run_case(t) for t in tasks]
    else:
        results = list(executor.map(run_case, tasks))
    rows = []
    for values, result in zip(cases, results):
        row = {"case": result.pop("case")}
        row.update(zip(keys, values))
        row.update(result)
        rows.append(row)
    return rows
