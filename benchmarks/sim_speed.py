"""Simulation and rendering speed of the S1 env.

Measures, in one process on one core:
- env steps/s without rendering (joint mode, a moving whole-body trajectory) and the real-time factor;
- a bare `mj_step` loop replaying the same controls on the same model, and the env's overhead over it
  (the env also records every physics step's sensors and runs the tip monitor);
- what the tip monitor's ground-wrench sensors cost the bare loop (the same model without them);
- env steps/s in the end-effector mode (whole-body IK at 100 Hz inside each step, hands circling);
- render frames/s of one 224x224 camera, and the rate of full 3-camera observations.
Each figure is the median of several interleaved trials. Prints a table and writes JSON.

    python benchmarks/sim_speed.py [--steps 400] [--trials 5] [--output benchmarks/results/sim_speed.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import astribot_gym  # noqa: F401
from astribot_gym import conventions as cv
from astribot_gym.rendering import CameraRenderer
from astribot_gym.robot import SCENE_XML

GOALS = {"real_time_factor_min": 50.0, "overhead_max": 0.15, "observation_hz_min": 30.0}


def moving_actions(env, steps: int) -> np.ndarray:
    """A smooth whole-body motion: base circling, torso bending, arms swinging, grippers cycling."""
    ready = env.unwrapped.data.act[3:].copy()
    t = np.arange(steps) / cv.CONTROL_HZ
    actions = np.tile(np.concatenate([[0.0, 0.0, 0.0], ready]), (steps, 1))
    actions[:, 0] = 0.5 * np.sin(0.5 * t)
    actions[:, 2] = 0.4 * np.cos(0.3 * t)
    actions[:, 3 + cv.SERVO_DOFS.index("torso_3")] = 0.3 + 0.3 * np.sin(0.7 * t)
    for arm, sign in (("left", -1), ("right", 1)):
        actions[:, 3 + cv.SERVO_DOFS.index(f"arm_{arm}_1")] += sign * 0.4 * np.sin(1.1 * t)
        actions[:, 3 + cv.SERVO_DOFS.index(f"arm_{arm}_4")] += 0.3 * np.sin(0.9 * t)
        actions[:, 3 + cv.SERVO_DOFS.index(f"gripper_{arm}")] = 0.5 + 0.5 * np.sin(2.0 * t)
    return actions


def ee_actions(env, steps: int) -> np.ndarray:
    """End-effector actions (ee_delta_ego): the base weaving, both hands circling 10 cm in their own frames."""
    hold = env.unwrapped.hold_action()
    t = np.arange(steps) / cv.CONTROL_HZ
    actions = np.tile(hold, (steps, 1))
    at = cv.EE_ACTION_SLICES
    actions[:, at["base"].start] = 0.3 * np.sin(0.5 * t)
    for arm in cv.ARMS:
        position = at[f"ee_{arm}"].start
        speed = 0.1 * 2 * np.pi / 4.0 * cv.CONTROL_DT  # a 10 cm circle every 4 s
        actions[:, position] = -speed * np.sin(2 * np.pi * t / 4.0)
        actions[:, position + 1] = speed * np.cos(2 * np.pi * t / 4.0)
    return actions


def time_env(env, actions: np.ndarray) -> tuple[float, np.ndarray]:
    env.reset(seed=0)
    data = env.unwrapped.data
    ctrls = np.empty((len(actions), env.unwrapped.model.nu))
    start = time.perf_counter()
    for i, action in enumerate(actions):
        env.step(action)
        ctrls[i] = data.ctrl
    return time.perf_counter() - start, ctrls


def time_bare(model: mujoco.MjModel, ctrls: np.ndarray, substeps: int) -> float:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("ready").id)
    start = time.perf_counter()
    for ctrl in ctrls:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, substeps)
    return time.perf_counter() - start


def without_sensors(scene: Path) -> mujoco.MjModel:
    """The scene with every sensor removed (for the sensors' cost)."""
    spec = mujoco.MjSpec.from_file(str(scene))
    for sensor in list(spec.sensors):
        spec.delete(sensor)
    return spec.compile()


def time_render(renderer: CameraRenderer, data: mujoco.MjData, frames: int) -> float:
    renderer.render(data)  # warm-up
    start = time.perf_counter()
    for _ in range(frames):
        renderer.render(data)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400, help="env steps per physics trial")
    parser.add_argument("--frames", type=int, default=60, help="renders per rendering trial")
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/sim_speed.json"))
    args = parser.parse_args()

    env = gym.make("Astribot/S1Empty-v0", cameras=())
    env.reset(seed=0)
    model = env.unwrapped.model
    substeps = round(1.0 / (cv.CONTROL_HZ * cv.PHYSICS_DT))
    actions = moving_actions(env, args.steps)
    sim_seconds = args.steps / cv.CONTROL_HZ

    plain = without_sensors(SCENE_XML)
    env_times, bare_times, plain_times = [], [], []
    for _ in range(args.trials):
        seconds, ctrls = time_env(env, actions)
        env_times.append(seconds)
        bare_times.append(time_bare(model, ctrls, substeps))
        plain_times.append(time_bare(plain, ctrls, substeps))
    env.close()

    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("ready").id)
    mujoco.mj_forward(model, data)
    one = CameraRenderer(model, ("head",), 224, 224)
    three = CameraRenderer(model, cv.CAMERAS, 224, 224)
    one_times, three_times = [], []
    for _ in range(args.trials):
        one_times.append(time_render(one, data, args.frames))
        three_times.append(time_render(three, data, args.frames))
    one.close()
    three.close()

    ee_env = gym.make("Astribot/S1Empty-v0", cameras=(), action_mode="ee")
    ee_env.reset(seed=0)
    ee_stream = ee_actions(ee_env, args.steps // 2)
    ee_times = [time_env(ee_env, ee_stream)[0] for _ in range(args.trials)]
    ee_env.close()

    env_s, bare_s = float(np.median(env_times)), float(np.median(bare_times))
    ee_s = float(np.median(ee_times))
    overheads = [e / b - 1.0 for e, b in zip(env_times, bare_times)]
    results = {
        "env_steps_per_s": args.steps / env_s,
        "real_time_factor": sim_seconds / env_s,
        "bare_real_time_factor": sim_seconds / bare_s,
        "env_overhead_over_bare": float(np.median(overheads)),
        "sensor_cost_over_bare_without_sensors": float(np.median([b / p - 1.0 for b, p in zip(bare_times, plain_times)])),
        "ee_env_steps_per_s": len(ee_stream) / ee_s,
        "ee_real_time_factor": len(ee_stream) / cv.CONTROL_HZ / ee_s,
        "render_fps_per_224_camera": args.frames / float(np.median(one_times)),
        "observation_hz_3_cameras_224": args.frames / float(np.median(three_times)),
        "goals": GOALS,
        "setup": {
            "steps": args.steps,
            "frames": args.frames,
            "trials": args.trials,
            "mujoco": mujoco.__version__,
            "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
            "cpu": platform.processor() or platform.machine(),
            "cpu_count": os.cpu_count(),
            "nv": int(model.nv),
            "ngeom": int(model.ngeom),
        },
    }
    rows = [
        ("env steps/s (no rendering)", f"{results['env_steps_per_s']:.0f}", ""),
        ("real-time factor (env)", f"{results['real_time_factor']:.1f}x", f">= {GOALS['real_time_factor_min']:.0f}x"),
        ("real-time factor (bare mj_step)", f"{results['bare_real_time_factor']:.1f}x", ""),
        ("env overhead over bare", f"{100 * results['env_overhead_over_bare']:.1f} %", f"<= {100 * GOALS['overhead_max']:.0f} %"),
        ("ground-wrench sensors' cost (bare loop)", f"{100 * results['sensor_cost_over_bare_without_sensors']:.1f} %", ""),
        ("EE-mode env steps/s (no rendering)", f"{results['ee_env_steps_per_s']:.0f}", ""),
        ("real-time factor (EE mode)", f"{results['ee_real_time_factor']:.1f}x", ""),
        ("render fps, one 224x224 camera", f"{results['render_fps_per_224_camera']:.1f}", ""),
        ("3-camera observations / s", f"{results['observation_hz_3_cameras_224']:.1f}", f">= {GOALS['observation_hz_min']:.0f}"),
    ]
    width = max(len(r[0]) for r in rows)
    for name, value, goal in rows:
        print(f"{name:<{width}}  {value:>10}  {goal}")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
