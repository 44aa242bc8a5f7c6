"""Shared fixtures: the compiled S1 scene (compiled once per session)."""

from __future__ import annotations

import mujoco
import pytest

from astribot_gym.robot import SCENE_XML, S1


@pytest.fixture(scope="session")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE_XML))


@pytest.fixture
def data(model: mujoco.MjModel) -> mujoco.MjData:
    return mujoco.MjData(model)


@pytest.fixture(scope="session")
def robot(model: mujoco.MjModel) -> S1:
    return S1(model)

