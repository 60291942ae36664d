"""Shared fixtures: the real grippers and meshes of the project's shared test data."""

import os
from pathlib import Path

import pytest

import graspmc

REPOSITORY = Path(__file__).resolve().parents[2]
SHARED_DATA = REPOSITORY.parent / "shared" / "data"


def shared_data() -> Path:
    """The shared data folder; CI must have it, elsewhere its tests are skipped."""
    if not SHARED_DATA.is_dir():
        if os.environ.get("CI"):
            pytest.fail(f"the shared test data is missing: {SHARED_DATA}")
        pytest.skip(f"the shared test data is not at {SHARED_DATA}")
    return SHARED_DATA


@pytest.fixture(scope="session")
def franka() -> graspmc.Gripper:
    return graspmc.Gripper.load_urdf(shared_data() / "grippers/franka_hand/franka_hand.urdf")


@pytest.fixture(scope="session")
def pitcher() -> graspmc.Object:
    return graspmc.Object.load_mesh(shared_data() / "objects/019_pitcher_base.obj")


@pytest.fixture(scope="session")
def franka_on_pitcher(franka, pitcher) -> graspmc.Evaluator:
    return graspmc.Evaluator.builtin(franka, pitcher)


@pytest.fixture(scope="session")
def pitcher_demonstrations(franka_on_pitcher, pitcher) -> graspmc.Demonstrations:
    return graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, seed=7)
