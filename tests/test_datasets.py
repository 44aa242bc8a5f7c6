"""Demonstrations as LeRobotDatasets: the collector, crash safety, validity, replay."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import TINY_REPO as REPO
from conftest import require

require("lerobot_policy_duocore")
from lerobot.datasets.lerobot_dataset import LeRobotDataset  # noqa: E402

from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym.recording import ACTION_COLUMNS, dataset_features, record_episode  # noqa: E402
from astribot_gym.tasks import get_task  # noqa: E402
from lerobot_policy_duocore.data import write_journal  # noqa: E402
from astribot_gym.tasks.environment_state import state_names  # noqa: E402
from lerobot_policy_duocore.data.episode_writer import EpisodeWriter  # noqa: E402
from lerobot_policy_duocore.sim import collect, replay  # noqa: E402


def test_dataset_loads_offline_with_the_schema(tiny_dataset):
    ds = LeRobotDataset(REPO, root=tiny_dataset)
    assert ds.num_episodes == 2 and ds.fps == cv.CONTROL_HZ
    expected = dataset_features(image_size=(48, 48))
    for key, spec in expected.items():
        assert ds.meta.features[key]["dtype"] == spec["dtype"], key
        assert tuple(ds.meta.features[key]["shape"]) == tuple(spec["shape"]), key
    assert ds.meta.features["observation.state"]["names"] == list(cv.STATE_NAMES)
    assert ds.meta.features["action"]["names"] == list(cv.EE_ACTION_NAMES)
    assert ds.meta.features["action.joint"]["names"] == list(cv.JOINT_ACTION_NAMES)
    assert list(ds.meta.tasks.index) == [get_task("ThrowToy").instruction]
    item = ds[10]
    assert item["observation.images.head"].shape == (3, 48, 48)  # decoded from the MP4
    assert item["task"] == get_task("ThrowToy").instruction
    seeds = ds.hf_dataset.select_columns(["episode_seed"]).unique("episode_seed")
    assert sorted(seeds) == [0, 1]


def test_dataset_stats_match_the_data(tiny_dataset):
    ds = LeRobotDataset(REPO, root=tiny_dataset)
    table = ds.hf_dataset.with_format("numpy")
    for key in ("observation.state", "action", "action.ee_abs", "action.joint"):
        values = np.stack(table[key])
        np.testing.assert_allclose(ds.meta.stats[key]["mean"], values.mean(axis=0), rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(ds.meta.stats[key]["max"], values.max(axis=0), rtol=1e-5, atol=1e-6)
    for camera in cv.CAMERAS:
        assert np.shape(ds.meta.stats[f"observation.images.{camera}"]["mean"]) == (3, 1, 1)
    # the subtask index walks through the task's subtasks in order
    index = np.stack(table["subtask_index"]).ravel()
    episodes = np.stack(table["episode_index"]).ravel()
    for e in (0, 1):
        assert np.all(np.diff(index[episodes == e]) >= 0) and index[episodes == e][-1] == 1


def test_every_action_column_replays_to_success(tiny_dataset):
    for representation in ACTION_COLUMNS:
        out = tiny_dataset / f"replay_{representation}.json"
        replay.main(["--root", str(tiny_dataset), "--representation", representation, "--output", str(out),
                     "--plot", str(tiny_dataset / f"{representation}.png")])
        summary = json.loads(out.read_text())
        assert summary["successes"] == 2, (representation, summary)
        assert summary["tracking_error_rad"]["arm_right"]["rms"] < 0.01
        assert (tiny_dataset / f"{representation}.png").stat().st_size > 10_000


def test_lerobot_dataset_viz_opens_an_episode(tiny_dataset, tmp_path):
    exe = Path(sys.executable).with_name("lerobot-dataset-viz")
    result = subprocess.run(
        [str(exe), "--repo-id", REPO, "--root", str(tiny_dataset), "--episode-index", "1", "--save", "1",
         "--output-dir", str(tmp_path), "--num-workers", "0"],
        capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    (rrd,) = tmp_path.glob("*.rrd")
    assert rrd.stat().st_size > 10_000


def _committed_episodes(root: Path) -> int:
    """Episodes on disk whose write has completed (none is in progress when the journal is absent)."""
    info = root / "meta" / "info.json"
    if not info.exists() or (root / write_journal.JOURNAL).exists():
        return 0
    return json.loads(info.read_text())["total_episodes"]


def test_killed_collector_keeps_saved_episodes_and_resumes(tmp_path):
    root = tmp_path / "ThrowToy"
    exe = Path(sys.executable).with_name("astribot-collect")
    cmd = [str(exe), "--task", "ThrowToy", "--episodes", "3", "--resolution", "32", "--root", str(root),
           "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 240
    while _committed_episodes(root) < 1 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)  # kill at some later point, possibly in the middle of the next write
    os.killpg(proc.pid, signal.SIGKILL)  # the collector and its worker, mid-run
    proc.wait()
    write_journal.recover(root)  # what --resume does first: undo a write the kill interrupted
    saved = LeRobotDataset(REPO, root=root).num_episodes
    assert 1 <= saved < 3
    with pytest.raises(FileExistsError, match="--resume"):
        collect.collect(collect.parse_args(cmd[1:]))
    collect.main(cmd[1:] + ["--resume"])
    ds = LeRobotDataset(REPO, root=root)
    assert ds.num_episodes == 3
    assert len(ds.hf_dataset.select_columns(["episode_seed"]).unique("episode_seed")) == 3
    ds[len(ds) - 1]  # the last frame decodes


def test_a_write_interrupted_anywhere_is_undone(tmp_path, monkeypatch):
    """A crash inside LeRobot's save/finalize (after info.json already counts the episode) loses only
    that episode: recovery brings back a dataset that loads with the earlier ones."""
    root = tmp_path / "ThrowToy"
    records = [record_episode("ThrowToy", seed=s, image_size=(32, 32)) for s in (0, 1)]
    names = state_names(get_task("ThrowToy").environment_state)
    writer = EpisodeWriter(REPO, root, (32, 32), environment_state_names=names)
    writer.write(records[0])

    def crash(self):
        raise KeyboardInterrupt

    monkeypatch.setattr(LeRobotDataset, "finalize", crash)
    with pytest.raises(KeyboardInterrupt):
        writer.write(records[1])
    assert json.loads((root / "meta" / "info.json").read_text())["total_episodes"] == 2  # the claim
    monkeypatch.undo()
    assert write_journal.recover(root)
    ds = LeRobotDataset(REPO, root=root)
    assert ds.num_episodes == 1 and ds[len(ds) - 1]["episode_index"] == 0
    writer = EpisodeWriter(REPO, root, (32, 32), resume=True, environment_state_names=names)
    writer.write(records[1])
    writer.close()
    assert LeRobotDataset(REPO, root=root).num_episodes == 2


def test_collect_rejects_bad_arguments(tmp_path):
    with pytest.raises(SystemExit):
        collect.parse_args(["--task", "MakeCoffee"])
    with pytest.raises(SystemExit):
        collect.parse_args(["--task", "ThrowToy", "--episodes", "0"])
    with pytest.raises(SystemExit):
        collect.parse_args(["--task", "StoreCatFood", "--dart", "0.04", "-0.01", "0"])
    args = collect.parse_args(["--task", "StoreCatFood"])
    assert args.episodes == 50 and args.root == Path("outputs/datasets/StoreCatFood")
    assert args.dart is None  # (the expert's own DART_SIGMA)
    with pytest.raises(SystemExit):
        replay.parse_args(["--root", str(tmp_path)])
