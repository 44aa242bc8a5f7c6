"""`astribot-bench --policy.path`: a trained LeRobot checkpoint through the deployment loop, with its
own cameras and processors, each execution mode, an injected latency repeating bit for bit."""

from __future__ import annotations

import pytest
from conftest import require

require("lerobot_policy_duocore")
from astribot_gym.bench import cli  # noqa: E402
from test_bench import comparable  # noqa: E402


@pytest.fixture(scope="module")
def checkpoint(tiny_dataset, tmp_path_factory):
    from test_policy import from_dataset

    policy, pre, post, _ = from_dataset(tiny_dataset)
    path = tmp_path_factory.mktemp("checkpoint") / "pretrained_model"
    for part in (policy, pre, post):
        part.save_pretrained(path)
    return path


def test_a_checkpoint_runs_through_rtg_with_an_injected_latency_repeatably(checkpoint, tmp_path):
    args = ["--policy.path", str(checkpoint), "--tasks", "ThrowToy", "--trials", "1", "--latency", "0.1",
            "--workers", "1"]
    first = cli.run(cli.parse_args([*args, "--out", str(tmp_path / "a"), "--videos", "1"]))
    (episode,) = first["episodes"]
    assert first["agent"]["execution"] == "rtg" and first["agent"]["latency"] == 0.1
    # an untrained policy: its noise may tip the robot within a second or two (1.3 s on the demonstrations
    # of 2026-12-25), so only more than the first chunk must have flowed through RTG at the injected latency
    assert episode["extra"]["chunks"] > 1 and episode["extra"]["latency_mean"] == pytest.approx(0.1, abs=0.005)
    assert episode["subtasks"]["pick_up"] in ("success", "failed") and episode["failure_reason"]
    assert (tmp_path / "a" / "videos" / f"ThrowToy_{episode['seed']}.mp4").stat().st_size > 0
    again = cli.run(cli.parse_args([*args, "--out", str(tmp_path / "b")]))
    assert comparable(again) == comparable(first)


def test_a_baseline_execution_is_another_agent_in_the_record(checkpoint, tmp_path):
    args = ["--policy.path", str(checkpoint), "--tasks", "ThrowToy", "--trials", "1", "--latency", "0.1",
            "--workers", "1", "--out", str(tmp_path)]
    sync = cli.run(cli.parse_args([*args, "--execution", "sync"]))
    assert sync["agent"]["name"].endswith("-sync") and sync["episodes"][0]["extra"]["paused_seconds"] > 0
    assert sync["agent"]["name"] != cli.run(cli.parse_args(args))["agent"]["name"]


def test_collection_refuses_evaluation_seeds(capsys):
    from lerobot_policy_duocore.sim import collect

    with pytest.raises(SystemExit):
        collect.parse_args(["--task", "ThrowToy", "--episodes", "2", "--seed", "999999"])
    assert "evaluation seeds start" in capsys.readouterr().err
