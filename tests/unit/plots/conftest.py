"""Fixtures of the figure tests: the synthetic dataset of :mod:`figure_helpers`."""

from __future__ import annotations

import pytest
from figure_helpers import make_dataset


@pytest.fixture
def results():
    """The synthetic dataset (1.5 rad/s flagged)."""
    return make_dataset()


@pytest.fixture
def results_unflagged():
    """The synthetic dataset with nothing flagged."""
    return make_dataset(flagged=False)
