"""Shared helpers for the test suite."""

import numpy as np
import pytest

from components.validation_data import read_rows as read_csv  # noqa: F401  (for the tests)


def number(text):
    """A float from a CSV cell, or None when the cell is empty."""
    return float(text) if text.strip() else None


def assert_partials_ok(problem, atol=1e-6, rtol=1e-5, method="fd"):
    """Run check_partials (relative central differences, or complex step) and fail on a
    derivative that disagrees."""
    if method == "cs":
        data = problem.check_partials(out_stream=None, method="cs")
    else:
        data = problem.check_partials(out_stream=None, method="fd", form="central",
                                      step=1e-7, step_calc="rel_avg")
    bad = []
    for component, pairs in data.items():
        for pair, result in pairs.items():
            analytic = np.asarray(result["J_fwd"])
            fd = np.asarray(result["J_fd"])
            if not np.allclose(analytic, fd, rtol=rtol, atol=atol):
                bad.append(f"{component} {pair}: analytic {analytic.ravel()[:4]} fd {fd.ravel()[:4]}")
    assert not bad, "\n".join(bad)


def assert_sensitivities_match(pair, wrt_value, of_value, message, rtol=2e-3, atol=1e-5):
    """Compare a check_partials/check_totals pair as logarithmic sensitivities
    (dF/dx x/F): a derivative too small to matter is not held to a relative tolerance."""
    scale = np.abs(np.ravel(wrt_value)) / max(np.abs(of_value).max(), 1e-12)
    np.testing.assert_allclose(pair["J_fwd"] * scale, pair["J_fd"] * scale, rtol=rtol,
                               atol=atol, err_msg=message)


@pytest.fixture
def rng():
    """A seeded random generator: the same draws on every run."""
    return np.random.default_rng(20261213)
