"""Packaging contracts users rely on."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_plugin_distribution_name_is_its_import_name():
    """LeRobot imports plugins by distribution name: it must be an importable package of the project."""
    project = tomllib.loads((ROOT / "lerobot_duocore" / "pyproject.toml").read_text())["project"]
    assert project["name"] == "lerobot_policy_duocore"
    assert (ROOT / "lerobot_duocore" / project["name"] / "__init__.py").is_file()
    lerobot = [d for d in project["dependencies"] if d.startswith("lerobot")]
    assert len(lerobot) == 1 and re.search(r"~=0\.6\.\d+$", lerobot[0]), lerobot
    assert project["requires-python"] == ">=3.12"


def test_env_suite_does_not_depend_on_torch_or_lerobot():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    names = [re.split(r"[\[<>=~ ]", d)[0] for d in project["dependencies"]]
    assert not {"torch", "lerobot"} & set(names)
