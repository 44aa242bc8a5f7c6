"""Shared fixtures: the compiled S1 scene, and a tiny demonstration dataset (both once per session);
`require`, for tests of the LeRobot plugin."""

from __future__ import annotations

import importlib
import importlib.metadata
import os
from pathlib import Path
from types import ModuleType

import mujoco
import pytest

from astribot_gym.robot import SCENE_XML, S1

#: The plugin's distribution: once it is installed, its tests must run.
PLUGIN = "lerobot_policy_duocore"


def may_skip_missing() -> bool:
    """Whether a test may skip for a missing dependency: only outside CI (no `CI` variable) in an
    env-only checkout (the plugin distribution not installed)."""
    if os.environ.get("CI", "").lower() not in ("", "0", "false"):
        return False
    try:
        importlib.metadata.distribution(PLUGIN)
    except importlib.metadata.PackageNotFoundError:
        return True
    return False


def require(module: str) -> ModuleType:
    """Import `module` for the calling test module (or fixture); if it cannot be imported, skip with
    the reason where `may_skip_missing()`, else fail: under CI or with the plugin installed, a
    missing dependency is a broken install, never a silent skip."""
    try:
        return importlib.import_module(module)
    except ImportError as error:
        reason = f"{module} cannot be imported ({error})"
        if may_skip_missing():
            pytest.skip(f"{reason}: an env-only checkout (install lerobot_duocore/ to run these tests)",
                        allow_module_level=True)
        pytest.fail(f"{reason}, but CI is set or {PLUGIN} is installed", pytrace=False)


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
    collect = require("lerobot_policy_duocore.sim.collect")

    root = tmp_path_factory.mktemp("datasets") / "ThrowToy"
    collect.main(["--task", "ThrowToy", "--episodes", "2", "--resolution", str(TINY_RESOLUTION),
                  "--root", str(root), "--workers", "2"])
    return root
