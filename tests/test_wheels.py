"""The wheels work after a plain install: both built, installed into fresh venvs without the source tree."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Run inside the fresh venv (cwd outside the source tree): every registered task, its expert for a few
#: steps, every module served from the venv and no editable finder anywhere.
CHECK_ENV = r"""
import importlib.util, sys
import gymnasium as gym
import astribot_gym
from astribot_gym.tasks import TASKS
assert not [f for f in sys.meta_path if "editable" in type(f).__module__.lower()], sys.meta_path
for name in TASKS:
    env = gym.make(f"Astribot/{name}-v0", cameras=("head",), image_size=32)
    obs, info = env.reset(seed=0)
    expert = env.unwrapped.task.expert()
    expert.reset(env, seed=0)
    for _ in range(3):
        obs, *_ = env.step(expert.act(obs))
    assert obs["pixels"]["head"].shape == (32, 32, 3)
    env.close()
for module in [m for m in list(sys.modules) if m.startswith("astribot_gym")]:
    path = getattr(sys.modules[module], "__file__", None) or ""
    assert path.startswith(sys.prefix), (module, path)
print("ok", len(TASKS))
"""

CHECK_PLUGIN = r"""
import sys
import lerobot_policy_duocore
from lerobot.policies.factory import get_policy_class, make_policy_config
from lerobot_policy_duocore.rtg.processor_rtg import RTGProcessorStep  # noqa: F401
from lerobot_policy_duocore.sim.bench_runner import PolicyRunner  # noqa: F401
assert lerobot_policy_duocore.__file__.startswith(sys.prefix), lerobot_policy_duocore.__file__
assert get_policy_class("duocore").__name__ == "DuoCorePolicy"
assert type(make_policy_config("duocore")).__name__ == "DuoCoreConfig"
print("ok")
"""


def build_wheel(project: Path, out: Path) -> Path:
    """Build from a clean copy of the project's sources (an in-place build would reuse, and ship,
    whatever a previous build left in its build/ folder)."""
    source = out / "source"
    shutil.copytree(project, source, ignore=shutil.ignore_patterns(
        ".venv", ".git", "build", "dist", "outputs", "*.egg-info", "__pycache__", "lerobot_duocore", "tests",
        "benchmarks", "scripts"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", str(source), "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(out)], check=True, capture_output=True, timeout=600)
    (wheel,) = out.glob("*.whl")
    return wheel


def run_in(python: Path, code: str, cwd: Path) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    result = subprocess.run([str(python), "-c", code], cwd=cwd, env=env, capture_output=True, text=True,
                            timeout=900)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


@pytest.fixture(scope="module")
def wheels(tmp_path_factory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("wheels")
    return {"env": build_wheel(ROOT, out / "env"), "plugin": build_wheel(ROOT / "lerobot_duocore", out / "plugin")}


def test_env_wheel_ships_every_package_and_asset(wheels):
    names = set(zipfile.ZipFile(wheels["env"]).namelist())
    sources = {p.relative_to(ROOT).as_posix() for p in (ROOT / "astribot_gym").rglob("*")
               if p.suffix in (".py", ".xml", ".html", ".js") and "__pycache__" not in p.parts}
    assert sources <= names, sorted(sources - names)
    assert not any(n.startswith(("tasks/", "tests/", "benchmarks/")) for n in names)


def test_env_wheel_installs_and_runs_without_torch_or_lerobot(wheels, tmp_path):
    """A plain `pip install` of the env wheel into a new venv (its dependencies from the index); its
    `astribot-bench` console script runs a trial."""
    venv.create(tmp_path / "venv", with_pip=True)
    python = tmp_path / "venv" / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", str(wheels["env"])], check=True,
                   capture_output=True, timeout=900)
    assert run_in(python, CHECK_ENV, tmp_path).startswith("ok")
    bench = subprocess.run([str(tmp_path / "venv" / "bin" / "astribot-bench"), "--tasks", "ThrowToy", "--trials", "1",
                            "--workers", "1", "--out", str(tmp_path / "bench")], cwd=tmp_path, capture_output=True,
                           text=True, timeout=600)
    assert bench.returncode == 0 and "throw the toy far away" in bench.stdout, bench.stdout + bench.stderr
    assert (tmp_path / "bench" / "results.json").is_file()
    probe = "import importlib.util as u; print(u.find_spec('torch'), u.find_spec('lerobot'))"
    assert run_in(python, probe, tmp_path).split() == ["None", "None"]


def test_plugin_wheel_installs_next_to_the_env_wheel(wheels, tmp_path):
    """Both wheels installed (--no-deps) into a new venv that sees this venv's third-party packages
    but none of its project installs; then `pip check` and LeRobot finds the policy by name."""
    venv.create(tmp_path / "venv", with_pip=True)
    python = tmp_path / "venv" / "bin" / "python"
    site = Path(run_in(python, "import sysconfig; print(sysconfig.get_paths()['purelib'])", tmp_path).strip())
    ours = Path(sysconfig.get_paths()["purelib"])
    # this venv's packages after the new venv's own; its .pth hooks, but not the editable installs'
    (site / "00_third_party.pth").write_text(f"{ours}\n")
    for pth in ours.glob("*.pth"):
        if not pth.name.startswith("__editable__") and pth.name != "distutils-precedence.pth":
            (site / pth.name).write_text(pth.read_text())
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheels["env"]), str(wheels["plugin"])],
                   check=True, capture_output=True, timeout=600)
    check = subprocess.run([str(python), "-m", "pip", "check"], capture_output=True, text=True, timeout=300)
    assert "astribot" not in check.stdout and "duocore" not in check.stdout, check.stdout
    assert "ok" in run_in(python, CHECK_PLUGIN, tmp_path)
    assert "ok" in run_in(python, CHECK_ENV, tmp_path)
