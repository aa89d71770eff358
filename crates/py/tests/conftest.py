"""Shared fixtures: where the real recordings and the shipped example are."""
from __future__ import annotations

import pathlib

import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]  # the repository: crates/py/tests -> crates/py -> crates -> root
DATA = ROOT.parent / "shared" / "data"
SM = DATA / "schreiber_moissenet_2019"
TRIALS = sorted(SM.glob("*_C?_??.c3d")) if SM.is_dir() else []


@pytest.fixture
def trial():
    """One Schreiber & Moissenet walking trial (ISB markers, 100 Hz)."""
    if not TRIALS:
        pytest.skip(f"SKIPPED: no recordings under {DATA}")
    return TRIALS[0]


@pytest.fixture
def trials():
    if len(TRIALS) < 3:
        pytest.skip(f"SKIPPED: recordings under {DATA} not found")
    return TRIALS[:4]
