"""Shared fixtures: the compiled S1 scene, and a tiny demonstration dataset (both once per session)."""

from __future__ import annotations

import os
from pathlib import Path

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



#: The tiny dataset: 2 ThrowToy demonstrations, 48x48 videos of the three cameras.
TINY_REPO = "astribot/ThrowToy"
TINY_RESOLUTION = 48
os.environ["HF_HUB_OFFLINE"] = "1"  # nothing may download


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory) -> Path:
    pytest.importorskip("lerobot")
    from lerobot_policy_duocore.data import collect

    root = tmp_path_factory.mktemp("datasets") / "ThrowToy"
    collect.main(["--task", "ThrowToy", "--episodes", "2", "--resolution", str(TINY_RESOLUTION),
                  "--root", str(root), "--workers", "2"])
    return root
