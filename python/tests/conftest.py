"""Shared fixtures: the repository's scenarios and the aancf-run program the Python runs are compared with."""
import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "examples" / "scenarios"


@pytest.fixture(scope="session")
def aancf_run():
    """The aancf-run of the build the tests belong to: $AANCF_RUN (scripts/build-and-test.sh sets it), else
    build/examples/aancf-run, else on the PATH."""
    candidates = [os.environ.get("AANCF_RUN"), str(ROOT / "build" / "examples" / "aancf-run"), shutil.which("aancf-run")]
    for candidate in candidates:
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    pytest.fail("aancf-run not found: set AANCF_RUN to the program of the build under test")


@pytest.fixture(scope="session")
def falling_cable_text():
    return (SCENARIOS / "falling_cable.toml").read_text()


def short_falling_cable(**extra):
    """falling_cable.toml on a uniform mesh of 6 elements for 0.05 s: a run of a fraction of a second."""
    import aancf

    overrides = {"analysis.t_end": 0.05, "analysis.output_every": 0.01, "output.snapshots": [0.02, 0.05]}
    overrides.update(extra)
    text = (SCENARIOS / "falling_cable.toml").read_text()
    return aancf.Scenario.from_text(text, "falling_cable.toml").with_overrides(overrides)
