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


def test_wheel_ships_assets_and_tasks_inside_the_package(tmp_path):
    import subprocess
    import sys
    import zipfile

    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "--no-build-isolation", "-q", "-w",
         str(tmp_path)],
        check=True, capture_output=True, timeout=300,
    )
    (wheel,) = tmp_path.glob("astribot_gym-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "astribot_gym/assets/astribot_s1/s1.xml" in names
    assert "astribot_gym/assets/astribot_s1/scene.xml" in names
    assert "astribot_gym/tasks/__init__.py" in names
    assert "astribot_gym/tasks/assets/store_cat_food.xml" in names
    assert not any(n.startswith("tasks/") for n in names)
    # the installed wheel (not the source tree) serves the tasks
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                   check=True, capture_output=True, timeout=300)
    code = (
        "import gymnasium as gym, astribot_gym\n"
        "env = gym.make('Astribot/ThrowToy-v0', cameras=())\n"
        "env.reset(seed=0)\n"
        "print(astribot_gym.__file__, env.unwrapped.task.scene)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(target)}, cwd=tmp_path,
                         check=True, capture_output=True, text=True, timeout=300).stdout
    module, scene = out.split()
    assert module.startswith(str(target)) and scene.startswith(str(target))
