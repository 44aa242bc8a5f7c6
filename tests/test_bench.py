"""`astribot-bench`: the paper's table from trials on evaluation seeds, per-subtask denominators,
failure reasons from the conditions, a record that survives a kill, videos, and Ray giving the same
table as local processes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import av
import pytest
from conftest import require

from astribot_gym.bench import cli
from astribot_gym.bench.outcome import EpisodeOutcome, failure_reason
from astribot_gym.bench.record import TrialRecord
from astribot_gym.bench.seeds import EVALUATION_SEED_START, check_collection_seeds, evaluation_seeds
from astribot_gym.bench.table import format_markdown, format_measures, format_table, summarize
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks.paper_table import PAPER_RESULTS

ROOT = Path(__file__).resolve().parents[1]


def outcome(task: str, seed: int, subtasks: dict[str, str], reason: str | None = None) -> EpisodeOutcome:
    failed = next((n for n, s in subtasks.items() if s == "failed"), None)
    return EpisodeOutcome(task, seed, all(s == "success" for s in subtasks.values()), subtasks, {}, failed, reason,
                          {}, 1.0, 1.0, False, 0.0)


def comparable(payload: dict) -> list[tuple]:
    """What must repeat from run to run: per trial, the verdicts, their times and reasons."""
    return [(e["task"], e["seed"], e["subtasks"], e["subtask_seconds"], e["failure_reason"], e["sim_seconds"])
            for e in payload["episodes"]]


def test_evaluation_seeds_are_disjoint_from_collection_seeds():
    assert evaluation_seeds(3) == [EVALUATION_SEED_START + i for i in range(3)]
    assert evaluation_seeds(2, offset=500) == [EVALUATION_SEED_START + 500, EVALUATION_SEED_START + 501]
    check_collection_seeds(0, EVALUATION_SEED_START)  # the whole collection range is allowed
    with pytest.raises(ValueError, match="evaluation seeds start"):
        check_collection_seeds(EVALUATION_SEED_START - 1, 2)
    with pytest.raises(ValueError, match="seed offset"):
        evaluation_seeds(3, offset=-1)


def test_every_task_takes_its_protocol_from_the_paper_table():
    for name in TASKS:
        task, paper = get_task(name), PAPER_RESULTS[name]
        assert (task.protocol.demos, task.protocol.trials) == (paper.demos, paper.trials)
        assert len(task.subtasks) == len(paper.subtasks)
    assert {name: p.trials for name, p in PAPER_RESULTS.items()} == {
        "DeliverDrink": 15, "StoreCatFood": 20, "ThrowTrash": 30, "OrganizeShoes": 20, "ThrowToy": 20, "PickUpToys": 20}


def test_subtask_denominators_count_only_the_trials_that_reached_the_subtask():
    trials = [outcome("ThrowToy", 1, {"pick_up": "success", "throw": "success"}),
              outcome("ThrowToy", 2, {"pick_up": "success", "throw": "failed"}, "landed_within"),
              outcome("ThrowToy", 3, {"pick_up": "failed", "throw": "pending"}, "timed out")]
    summary = summarize("ThrowToy", trials, demos=None)
    assert summary["overall"] == {"k": 1, "n": 3}
    assert [(r["name"], r["k"], r["n"]) for r in summary["subtasks"]] == [("pick_up", 2, 3), ("throw", 1, 2)]
    assert summary["subtasks"][1]["paper"] == {"k": 20, "n": 20}
    assert summary["failed_seeds"] == [2, 3]
    assert summary["failure_reasons"] == {"throw: landed_within": 1, "pick_up: timed out": 1}
    text, markdown = format_table([summary]), format_markdown([summary])
    assert "throw the toy far away (>2m)" in text and " 1/2" in text and "1/3" in text
    assert "| 1/2 (20/20) |" in markdown and "expert (74)" in markdown
    policy = summarize("ThrowToy", trials, demos=None, policy=True)  # a checkpoint whose dataset is elsewhere
    assert "? (74)" in format_markdown([policy]) and "expert" not in format_table([policy])
    assert "| 50 (74) |" in format_markdown([summarize("ThrowToy", trials, demos=50, policy=True)])


def test_a_task_measure_is_summarized_over_the_trials_that_define_it_and_old_records_still_load():
    trials = [outcome("ThrowToy", seed, {"pick_up": "success", "throw": "success"}) for seed in (1, 2, 3)]
    for trial, distance in zip(trials, (2.6, None, 1.8)):
        trial.measures = {"landing_distance": distance}
    summary = summarize("ThrowToy", trials, demos=None)
    assert summary["measures"] == {"landing_distance": {"n": 2, "trials": 3, "min": 1.8, "median": 2.2,
                                                        "mean": 2.2, "max": 2.6}}
    assert format_measures([summary]) == [
        "ThrowToy landing_distance: min 1.8, median 2.2, mean 2.2, max 2.6 (2 of 3 trials)"]
    assert summarize("StoreCatFood", [], demos=None)["measures"] == {}
    old = trials[0].to_json()
    del old["measures"]  # a record written before measures existed
    assert EpisodeOutcome.from_json(old).measures == {}


def test_failure_reasons_come_from_the_subtask_conditions():
    status = {"store": "success", "close_door": "failed"}
    assert failure_reason(status, {"close_door": {"closed": False, "timed_out": True}}) == (
        "close_door", "timed out (not met: closed)")
    assert failure_reason(status, {"close_door": {"closed": False, "timed_out": False, "tipped": True}}) == (
        "close_door", "tipped")
    assert failure_reason({"throw": "failed"}, {"throw": {"released": True, "landed_within": True,
                                                          "timed_out": False}}) == ("throw", "released, landed_within")
    assert failure_reason({"a": "success", "b": "pending"}, {}) == (None, "episode time limit during b")
    assert failure_reason({"a": "success"}, {}) == (None, None)


def test_the_record_skips_finished_trials_and_ignores_a_line_cut_by_a_crash(tmp_path):
    path = tmp_path / "trials.jsonl"
    record = TrialRecord(path, key="k1")
    record.add(outcome("ThrowToy", 7, {"pick_up": "success", "throw": "success"}))
    with open(path, "a") as f:
        f.write('{"key": "k1", "outcome": {"task": "Thr')  # killed mid-write
    again = TrialRecord(path, key="k1")
    assert list(again.finished) == [("ThrowToy", 7)]
    again.add(outcome("ThrowToy", 8, {"pick_up": "failed", "throw": "pending"}))
    assert set(TrialRecord(path, key="k1").finished) == {("ThrowToy", 7), ("ThrowToy", 8)}
    assert TrialRecord(path, key="another agent").finished == {}


def test_bad_arguments_are_named():
    for argv, message in ((["--tasks", "Nope"], "unknown task"), (["--trials", "0"], "--trials"),
                          (["--latency", "0.1"], "apply to a policy"), (["--policy.path", "/nonexistent"], "config.json"),
                          (["--seed-offset", "-3"], "--seed-offset")):
        result = subprocess.run([sys.executable, "-m", "astribot_gym.bench.cli", *argv], capture_output=True, text=True)
        assert result.returncode == 2 and message in result.stderr, (argv, result.stderr)


def test_ray_is_never_imported_without_ray(tmp_path):
    code = "import sys, astribot_gym.bench.cli; assert 'ray' not in sys.modules; print('ok')"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "ok"


def test_experts_table_repeats_resumes_and_draws_its_videos(tmp_path, capsys):
    args = ["--tasks", "ThrowToy", "--trials", "2", "--workers", "2", "--out", str(tmp_path)]
    first = cli.run(cli.parse_args([*args, "--videos", "1"]))
    assert [e["seed"] for e in first["episodes"]] == [EVALUATION_SEED_START, EVALUATION_SEED_START + 1]
    assert first["tasks"][0]["overall"] == {"k": 2, "n": 2}
    assert "ThrowToy" in capsys.readouterr().out
    (video,) = (tmp_path / "videos").glob("*.mp4")
    assert video.name == f"ThrowToy_{EVALUATION_SEED_START}.mp4"
    with av.open(str(video)) as container:
        frames = list(container.decode(video=0))
    assert (frames[0].height, frames[0].width) == (360, 960)
    assert len(frames) == round(first["episodes"][0]["sim_seconds"] * 20)
    assert json.loads((tmp_path / "results.json").read_text())["versions"]["mujoco"]
    assert "(20/20)" in (tmp_path / "results.md").read_text()

    resumed = cli.run(cli.parse_args(args))  # everything recorded: nothing runs again
    assert "2 trials (2 already recorded" in capsys.readouterr().out
    assert comparable(resumed) == comparable(first)
    fresh = cli.run(cli.parse_args([*args[:-1], str(tmp_path / "fresh"), "--workers", "1"]))
    assert comparable(fresh) == comparable(first)  # the same seeds give the same table


def test_a_killed_run_keeps_its_finished_trials(tmp_path):
    command = [sys.executable, "-m", "astribot_gym.bench.cli", "--tasks", "ThrowToy", "--trials", "3",
               "--workers", "1", "--out", str(tmp_path)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    record = tmp_path / "trials.jsonl"
    deadline = time.monotonic() + 300
    while not (record.exists() and record.read_text().count("\n") >= 1) and time.monotonic() < deadline:
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGKILL)  # the run and its workers, mid-trial
    process.wait()
    kept = record.read_text().splitlines()
    assert 1 <= len(kept) < 3
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert f"3 trials ({len(kept)} already recorded" in result.stdout, result.stdout + result.stderr
    assert record.read_text().splitlines()[: len(kept)] == kept
    payload = json.loads((tmp_path / "results.json").read_text())
    assert [e["seed"] for e in payload["episodes"]] == evaluation_seeds(3)


def test_ray_gives_the_same_table_as_local_processes(tmp_path):
    ray = require("ray")
    args = ["--tasks", "ThrowToy", "StoreCatFood", "--trials", "1", "--seed-offset", "3"]
    local = cli.run(cli.parse_args([*args, "--out", str(tmp_path / "local")]))
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = cli.run(cli.parse_args([*args, "--out", str(tmp_path / "ray"), "--ray", "auto"]))
    finally:
        ray.shutdown()
    assert remote["backend"]["backend"] == "ray" and remote["backend"]["cpus"] == 2
    assert comparable(remote) == comparable(local)
    assert [t["overall"] for t in remote["tasks"]] == [t["overall"] for t in local["tasks"]]


def test_the_demo_count_is_what_the_checkpoint_trained_on(tmp_path):
    """The table's #demos: the checkpoint's `dataset.episodes` when it trained on a subset, else its dataset's."""
    root = tmp_path / "dataset"
    (root / "meta").mkdir(parents=True)
    (root / "meta" / "info.json").write_text(json.dumps({"total_episodes": 100}))
    checkpoint = tmp_path / "pretrained_model"
    checkpoint.mkdir()
    for episodes, demos in ((None, 100), (list(range(50)), 50)):
        config = {"dataset": {"root": str(root), "episodes": episodes}}
        (checkpoint / "train_config.json").write_text(json.dumps(config))
        assert cli.checkpoint_demos(checkpoint) == demos
    assert cli.checkpoint_demos(tmp_path / "nowhere") is None
