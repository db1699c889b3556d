"""Shared fixtures for the validation tests: reference tables and cached solver runs."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

REFERENCE = Path(__file__).resolve().parent / "reference"


def read_reference(name: str) -> dict[str, np.ndarray]:
    """Read a reference CSV (first line a '#' comment with the source), missing entries as NaN."""
    with open(REFERENCE / name, newline="") as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    out = {}
    for k, col in enumerate(header):
        vals = [r[k] if k < len(r) else "" for r in body]
        try:
            out[col] = np.array([float(v) if v.strip() else np.nan for v in vals])
        except ValueError:
            out[col] = np.array(vals)
    return out


@pytest.fixture(scope="session")
def reference_table():
    """The reader of the CSV tables in ``tests/validation/reference``."""
    return read_reference


@pytest.fixture(scope="session")
def hulme_heave():
    return read_reference("hulme1982_hemisphere_heave.csv")


@pytest.fixture(scope="session")
def hulme_surge():
    return read_reference("hulme1982_hemisphere_surge.csv")


def _load_oracle():
    """Make the semi-analytical oracle importable as ``tests_oracle_import`` (tests/ is no package)."""
    import importlib.util
    import sys

    if "tests_oracle_import" in sys.modules:
        return
    path = Path(__file__).resolve().parents[1] / "oracles" / "truncated_cylinder.py"
    spec = importlib.util.spec_from_file_location("tests_oracle_import", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["tests_oracle_import"] = module
    spec.loader.exec_module(module)


_load_oracle()
