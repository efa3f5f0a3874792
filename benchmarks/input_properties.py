"""Property-based input testing from a fresh random seed: the properties of
tests/input_properties.py (generated study files, vehicle files, sweep descriptions and
`mdo` command lines, each accepted with finite, in-range values or refused in one line
naming the field, exit status 2), on more inputs than CI's fixed 1 250. Prints, per
property and in all, the count of inputs and of tracebacks (0), hangs (0) and other
defects (0: a RuntimeWarning, a message of several lines or naming no field, an accepted
value out of range), with the first few failing inputs.

    python -m benchmarks.input_properties [INPUTS_PER_PROPERTY [SEED]]

About two minutes for the default 1 500 inputs per property on an idle two-core machine.
"""

import random
import sys
import time
from collections import Counter

from tests.input_properties import HARD_LIMIT, OK, PROPERTIES, run

EXAMPLES = 1500  # inputs per property


def main(examples=EXAMPLES, seed=None):
    seed = random.SystemRandom().randrange(2**32) if seed is None else seed
    print(f"input properties: {examples} inputs per property, hypothesis seed {seed} "
          f"(hard limit {HARD_LIMIT:g} s per input)")
    totals = Counter()
    for kind in PROPERTIES:
        started = time.perf_counter()
        tally = run(kind, examples, derandomize=False, random_seed=seed, fail=False)
        wall = time.perf_counter() - started
        totals.update(tally.outcomes)
        outcomes = tally.outcomes
        accepted = sum(outcomes[k] for k in OK if k != "refused")
        print(f"  {kind:11} {tally.inputs:6d} inputs in {wall:5.1f} s: {accepted} accepted, "
              f"{outcomes['refused']} refused in one line; tracebacks {outcomes['traceback']}, "
              f"hangs {outcomes['hang']}, other defects "
              f"{tally.bad - outcomes['traceback'] - outcomes['hang']}")
        for case, outcome in tally.failures[:3]:
            print(f"    {outcome.kind}: {outcome.detail[:400]}\n      input: {case!r:.400}")
    bad = sum(n for kind, n in totals.items() if kind not in OK)
    print(f"  {'total':11} {sum(totals.values()):6d} inputs: tracebacks {totals['traceback']}, "
          f"hangs {totals['hang']}, other defects "
          f"{bad - totals['traceback'] - totals['hang']}")
    return bad


if __name__ == "__main__":
    arguments = [int(arg) for arg in sys.argv[1:3]]
    sys.exit(1 if main(*arguments) else 0)
