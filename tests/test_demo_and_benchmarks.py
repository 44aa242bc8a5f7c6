"""The main job (scripted demo) and the speed benchmark run end to end."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest

from astribot_gym.demo import main as demo_main
from conftest import require

ROOT = Path(__file__).resolve().parents[1]


def test_demo_writes_a_playable_mp4(tmp_path, capsys):
    out = tmp_path / "demo.mp4"
    demo_main(["--output", str(out), "--seconds", "0.5"])
    assert f"wrote {out.resolve()}" in capsys.readouterr().out
    with av.open(str(out)) as container:
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    assert len(frames) == 10
    assert frames[0].shape == (480 + 212, 640, 3)
    assert frames[-1].std() > 5


def test_sim_speed_benchmark_writes_json(tmp_path):
    out = tmp_path / "sim_speed.json"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "sim_speed.py"), "--steps", "10", "--frames", "2",
           "--trials", "1", "--output", str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    results = json.loads(out.read_text())
    for key in ("real_time_factor", "env_overhead_over_bare", "ee_env_steps_per_s", "render_fps_per_224_camera",
                "observation_hz_3_cameras_224"):
        assert results[key] > (-1 if key == "env_overhead_over_bare" else 0)


def test_ik_speed_benchmark_writes_json(tmp_path):
    out = tmp_path / "ik_speed.json"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "ik_speed.py"), "--steps", "6", "--output", str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    results = json.loads(out.read_text())["solvers"]
    assert set(results) == {"daqp", "clarabel"}
    assert all(r["median_ms"] > 0 and r["solves"] > 0 for r in results.values())


@pytest.mark.slow
def test_policy_speed_benchmark_writes_json(tmp_path):
    out = tmp_path / "policy_speed.json"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "policy_speed.py"), "--repeats", "1", "--train-steps", "1",
           "--output", str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=600)
    results = json.loads(out.read_text())["policies"]
    assert set(results) == {"duocore (paper size)", "duocore (cpu preset)", "lerobot diffusion"}
    assert all(r["chunk_latency_ms_median"] > 0 and r["train_samples_per_s"] > 0 for r in results.values())


def test_policy_sensitivity_benchmark_on_the_shipped_checkpoint(tiny_dataset, tmp_path):
    """How far the shipped ThrowToy policy's hand targets and base command move when the toy or the observed
    hand moves; an entry in neither input is refused by name."""
    out = tmp_path / "sensitivity.json"
    script = str(ROOT / "benchmarks" / "policy_sensitivity.py")
    common = ["--policy.path", str(ROOT / "benchmarks" / "checkpoints" / "ThrowToy-state"), "--dataset",
              str(tiny_dataset), "--time", "1.0", "--output", str(out)]
    subprocess.run([sys.executable, script, *common, "--entries", "toy_x", "ee_right_x"], check=True,
                   capture_output=True, timeout=300)
    (result,) = json.loads(out.read_text()).values()
    assert [row["entry"] for row in result["rows"]] == ["toy_x", "ee_right_x"]
    assert all(0 <= v < 100 for row in result["rows"] for arm in ("left", "right") for v in row[arm])
    # the base command's change (vx, vy, wz), bounded by the base's speed limits
    assert all(len(row["base"]) == 3 and max(map(abs, row["base"])) < 2.0 for row in result["rows"])
    bad = subprocess.run([sys.executable, script, *common, "--entries", "toy_height"], capture_output=True,
                         text=True, timeout=300)
    assert bad.returncode != 0 and "['toy_height'] are in neither input" in bad.stderr


def test_policy_fit_benchmark_finds_the_shipped_policy_close_to_its_demonstrations(tiny_dataset, tmp_path):
    """The shipped ThrowToy policy, sampled on frames of demonstrations of its training seeds (0 and 1),
    reproduces their labelled chunks: its first hand targets within a few centimetres, its gripper
    commands within a tenth, 16 steps on far closer than holding the hands still; more episodes than the
    dataset holds are refused by name. These demonstrations are recorded without fumbles, its training
    ones with `--fumble 0.5`, which draws the seeds' grasp and throw jitter differently (up to 1 cm and
    0.05 rad): measured 0.9 / 2.3 cm (left / right hand median) here for the checkpoint shipped since run
    `state_v10_nodrop`; 1.3 / 4.0 cm, and 1.6 / 3.9 cm on its own training demonstrations of those seeds,
    for the one before it (`benchmarks/policy_fit.py`, 2026-12-25)."""
    out = tmp_path / "fit.json"
    script = str(ROOT / "benchmarks" / "policy_fit.py")
    common = ["--policy.path", str(ROOT / "benchmarks" / "checkpoints" / "ThrowToy-state"), "--dataset",
              str(tiny_dataset), "--stride", "8", "--output", str(out)]
    subprocess.run([sys.executable, script, *common, "--steps", "0", "16"], check=True, capture_output=True,
                   timeout=300)
    (result,) = json.loads(out.read_text()).values()
    assert result["column"] == "action.ee_abs" and result["steps"] == [0, 16] and result["frames"] > 20
    groups = result["groups"]
    assert set(groups) == {"left hand (cm)", "right hand (cm)", "grippers", "base", "left hand held (cm)",
                           "right hand held (cm)"}
    assert max(groups["left hand (cm)"]["median"] + groups["right hand (cm)"]["median"]) < 5.0
    assert groups["grippers"]["median"][0] < 0.1
    for arm in ("left", "right"):  # 16 steps on, its targets are far closer to the labels than standing still
        assert groups[f"{arm} hand (cm)"]["median"][1] < 0.5 * groups[f"{arm} hand held (cm)"]["median"][1]
    bad = subprocess.run([sys.executable, script, *common, "--episodes", "3"], capture_output=True, text=True,
                         timeout=300)
    assert bad.returncode != 0 and "has 2 episodes, not 3" in bad.stderr, bad.stderr[-500:]


def test_rollout_vs_demo_logs_the_policy_beside_its_demonstration(tiny_dataset, tmp_path):
    """The shipped ThrowToy policy on demonstration 0's seed, beside that demonstration replayed through
    the same runner: both logged every 50 ms from the start (the replay succeeds, both grip the toy),
    each chunk's first targets with the observed hands, a figure written; an unknown body is refused."""
    out = tmp_path / "rollout.json"
    script = str(ROOT / "benchmarks" / "rollout_vs_demo.py")
    common = ["--policy.path", str(ROOT / "benchmarks" / "checkpoints" / "ThrowToy-state"), "--dataset",
              str(tiny_dataset), "--output", str(out)]
    run = subprocess.run([sys.executable, script, *common, "--body", "toy"], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr[-1000:]
    log = json.loads(out.read_text())
    demo, policy = log["demonstration"], log["policy"]
    assert demo["success"] and out.with_suffix(".png").is_file()
    for part in (demo, policy):
        assert part["rows"][0]["t"] == pytest.approx(0.05, abs=0.005) and len(part["rows"]) > 40
        assert any(r["pads_right"] == 2 or r["pads_left"] == 2 for r in part["rows"])
    assert len(policy["chunks"]) > 20 and all(len(c["target_right"]) == 3 for c in policy["chunks"])
    bad = subprocess.run([sys.executable, script, *common, "--body", "teddy"], capture_output=True, text=True,
                         timeout=600)
    assert bad.returncode != 0 and "has no body 'teddy'" in bad.stderr, bad.stderr[-500:]


@pytest.mark.parametrize("option, message", [(("--closure", "1.5"), "--closure must be within [0, 1]"),
                                             (("--standoff", "2"), "--standoff must be within [0.4, 0.9] m")])
def test_grasp_tolerance_refuses_a_closure_or_standoff_out_of_range(tmp_path, option, message):
    run = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "grasp_tolerance.py"), *option,
                          "--output", str(tmp_path / "g.json")], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and message in run.stderr, run.stderr[-500:]
    assert not (tmp_path / "g.json").exists()


def test_base_feedback_fit_names_what_it_cannot_fit(tiny_dataset, tmp_path):
    """The fit needs perturbed frames near the setpoint of a named environment-state entry: the ThrowToy
    demonstrations (no base perturbation) and an unknown entry are refused by name."""
    script = str(ROOT / "benchmarks" / "base_feedback_fit.py")
    common = ["--policy.path", str(ROOT / "benchmarks" / "checkpoints" / "ThrowToy-state"), "--dataset",
              str(tiny_dataset), "--setpoint", "0.5", "--output", str(tmp_path / "fit.json")]
    for entry, message in (("toy_x", "only 0 perturbed frames"), ("cabinet_x", "'cabinet_x' is not an entry")):
        run = subprocess.run([sys.executable, script, *common, "--entry", entry], capture_output=True, text=True,
                             timeout=300)
        assert run.returncode != 0 and message in run.stderr, run.stderr[-500:]


def test_runner_replay_reproduces_a_demonstration_through_the_async_runner(tiny_dataset, tmp_path):
    """A demonstration's executed actions, served as 32-step chunks through the async runner and RTG at
    100 ms latency, still solve its seed: the execution path a trained policy runs on loses nothing."""
    out = tmp_path / "replay.json"
    run = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "runner_replay.py"), "--root",
                          str(tiny_dataset), "--episodes", "1", "--latency", "0.1", "--output", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-1000:]
    (result,) = json.loads(out.read_text()).values()
    assert result["task"] == "ThrowToy" and result["latency"]["0.1"]["success"] == 1, result
    # the throw's landing, through the runner and stepped directly, both past the 2 m goal
    (trial,) = result["latency"]["0.1"]["trials"]
    assert trial["measures"]["landing_distance"] > 2.0 and trial["direct_measures"]["landing_distance"] > 2.0, trial


def test_grasp_fit_recovers_a_known_gain_and_takes_each_episodes_last_grasp(monkeypatch):
    """The grasp-fit benchmark's two contracts: the least-squares gain G and bias b of e = G (p - mean p) + b
    come back exactly from errors made that way, and each episode's frame is `lead` before the gripper
    command's last rise (a retried grasp's, not the missed one's); an episode that never closes is named."""
    require("lerobot_policy_duocore")
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    grasp_fit = importlib.import_module("grasp_fit")
    rng = np.random.default_rng(0)
    position = rng.uniform(-10, 10, size=(12, 2))
    gain, bias = np.array([[-0.35, 0.1], [0.05, -0.2]]), np.array([1.5, -0.5])
    result = grasp_fit.fit(position, (position - position.mean(axis=0)) @ gain.T + bias)
    np.testing.assert_allclose(result["G"], gain, atol=1e-3)
    np.testing.assert_allclose(result["b_cm"], bias, atol=1e-2)
    missed_then_held = [0] * 5 + [1] * 4 + [0] * 3 + [1] * 6 + [0] * 2  # closes at 5, opens, closes at 12
    never = [0] * 10
    gripper = np.array(missed_then_held + missed_then_held, dtype=float)
    assert grasp_fit.grasp_frames(gripper, [(0, 20), (20, 40)], lead=3).tolist() == [9, 29]
    with pytest.raises(SystemExit, match="frames 20-29 never closes its gripper"):
        grasp_fit.grasp_frames(np.array(missed_then_held + never, dtype=float), [(0, 20), (20, 30)], lead=3)


def test_grasp_fit_names_what_it_cannot_fit(tiny_dataset, tmp_path):
    """More episodes than the dataset holds, and an object not in its object state, are refused by name."""
    script = str(ROOT / "benchmarks" / "grasp_fit.py")
    common = ["--policy.path", str(ROOT / "benchmarks" / "checkpoints" / "ThrowToy-state"), "--dataset",
              str(tiny_dataset), "--output", str(tmp_path / "fit.json")]
    for option, message in ((["--object", "toy", "--episodes", "3"], "has 2 episodes, not 3"),
                            (["--object", "cabinet", "--episodes", "3"], "entries ['cabinet_x', 'cabinet_y']")):
        run = subprocess.run([sys.executable, script, *common, *option], capture_output=True, text=True, timeout=300)
        assert run.returncode != 0 and message in run.stderr, run.stderr[-500:]
    assert not (tmp_path / "fit.json").exists()
