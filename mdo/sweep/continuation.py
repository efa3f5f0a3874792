"""Continuation: each sweep point also starts from its neighbours' optima, so that a point
stuck at a poorer local optimum (or infeasible) is pulled onto the curve its neighbours
trace.

It runs in passes. Pass 0 runs every point from the study's own start. Pass k restarts
every point from the result kept after pass k-1 by each of its neighbours (`neighbours`)
that has a design and changed in pass k-1; a point keeps a restart only when it beats
the kept result by more than IMPROVEMENT (`improves`: feasible first, then a lower
objective), the best such restart if several (ties to the lower neighbour index). The
sweep stops when a pass changed no point, or after MAX_PASSES continuation passes.

A pass reads only the results of the passes before it, and what a point keeps is chosen
from the set of its results, never from their order: so the numbers do not depend on the
executor, the number of workers, the completion order or an interruption and resume.
A run is a dict with at least pass, index, start (OWN or the neighbour's index),
status, objective, max_violation and design (see mdo.sweep.sweep_file.read_runs).
"""

import numpy as np

OWN = -1  # the start of a run from the study's own start
MAX_PASSES = 3  # continuation passes after pass 0
IMPROVEMENT = 1e-5  # relative: a smaller gain is numerical noise, not a better optimum
_FEASIBLE = ("optimal", "feasible")


def neighbours(plan):
    """Per point, its neighbours' indices (ascending): on a grid, the adjacent points along
    each swept key; for a Latin hypercube, the 2 x (number of keys) nearest points with
    each key scaled to the range of the plan (ties to the lower index)."""
    if plan.grid is not None:
        where = {position: index for index, position in enumerate(plan.grid)}
        result = []
        for position in plan.grid:
            steps = [position[:axis] + (position[axis] + step,) + position[axis + 1:]
                     for axis in range(len(position)) for step in (-1, 1)]
            result.append(sorted(where[near] for near in steps if near in where))
        return result
    values = np.array([[point[key] for key in plan.keys] for point in plan.points], float)
    span = np.ptp(values, axis=0)
    unit = (values - values.min(axis=0)) / np.where(span > 0.0, span, 1.0)
    count = min(2 * len(plan.keys), len(plan.points) - 1)
    result = []
    for index, x in enumerate(unit):
        distance = np.linalg.norm(unit - x, axis=1)
        nearest = sorted((d, other) for other, d in enumerate(distance) if other != index)
        result.append(sorted(other for _, other in nearest[:count]))
    return result


def _score(run):
    """(class, value), lower is better: feasible by objective, infeasible by violation,
    failed last."""
    if run["status"] in _FEASIBLE:
        return 0, run["objective"]
    if run["status"] == "failed":
        return 2, 0.0
    return 1, run["max_violation"]


def improves(new, old):
    """Whether run new beats run old: feasible before infeasible before failed, then a
    value (objective, or violation when infeasible) lower by more than IMPROVEMENT
    relative."""
    (new_class, new_value), (old_class, old_value) = _score(new), _score(old)
    if new_class != old_class:
        return new_class < old_class
    return new_class != 2 and old_value - new_value > IMPROVEMENT * abs(old_value)


def choose(kept, runs):
    """The run a point keeps after a pass: of its runs in that pass, the best that improves
    on kept (its run kept before the pass; None in pass 0), else kept."""
    better = [run for run in runs if kept is None or improves(run, kept)]
    return min(better, key=lambda run: (_score(run), run["start"]), default=kept)


def kept_after(runs, number):
    """{point index: the run it keeps} after passes 0 to number (empty before pass 0)."""
    kept = {}
    for pass_number in range(number + 1):
        by_point = {}
        for run in runs:
            if run["pass"] == pass_number:
                by_point.setdefault(run["index"], []).append(run)
        for index, candidates in by_point.items():
            kept[index] = choose(kept.get(index), candidates)
    return kept


def restarts(near, kept, number):
    """The (point, neighbour) runs of continuation pass number: each point from each
    neighbour whose kept run has a design and is new in the pass before."""
    return [(index, other) for index, others in enumerate(near) for other in others
            if kept[other]["pass"] == number - 1 and kept[other]["status"] != "failed"]
