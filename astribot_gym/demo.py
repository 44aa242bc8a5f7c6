"""`astribot-demo`: a scripted tour of the S1 (drive, turn, squat, reach, grip, wave) written to an MP4.

Every frame shows the third-person `follow` view above the robot's head and wrist cameras.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import astribot_gym  # noqa: F401  (registers the envs)
from astribot_gym import conventions as cv
from astribot_gym.video import Mp4Writer

# Segments: (seconds, base velocity (vx, vy, wz) in the base frame, posture reached at the segment's end).
# Postures are joint targets on top of the `ready` keyframe; the env ramps and rate-limits everything.
SCRIPT: list[tuple[float, tuple[float, float, float], dict[str, float]]] = [
    (1.0, (0.0, 0.0, 0.0), {}),
    (2.0, (0.6, 0.0, 0.0), {"head_1": 0.5}),
    (2.0, (0.0, 0.0, 0.8), {"head_1": -0.4}),
    (2.0, (0.0, 0.0, 0.0), {"torso_1": 1.0, "torso_2": -2.0, "torso_3": 1.2, "head_2": 0.9,
                            "arm_left_4": 0.9, "arm_right_4": 0.9}),
    (1.0, (0.0, 0.0, 0.0), {"torso_1": 1.0, "torso_2": -2.0, "torso_3": 1.2, "head_2": 0.9,
                            "arm_left_4": 0.9, "arm_right_4": 0.9, "gripper_left": 1.0, "gripper_right": 1.0}),
    (2.0, (0.0, 0.0, 0.0), {"arm_left_1": -2.6, "arm_left_4": 0.6, "arm_right_1": 2.6, "arm_right_4": 0.6,
                            "torso_4": 0.6, "head_2": -0.2}),
    (2.0, (0.0, -0.5, 0.0), {"arm_left_1": -2.6, "arm_left_4": 1.6, "arm_right_1": 2.6, "arm_right_4": 1.6,
                             "torso_4": -0.6, "head_2": -0.2}),
    (1.0, (0.0, 0.0, 0.0), {}),
]


def demo_actions(ready_targets: np.ndarray, control_hz: int = cv.CONTROL_HZ) -> list[np.ndarray]:
    """Joint-mode actions (25-D) of the script: targets interpolated linearly within each segment."""
    actions = []
    start = ready_targets.copy()
    for seconds, base_velocity, posture in SCRIPT:
        goal = ready_targets.copy()
        for name, value in posture.items():
            goal[cv.SERVO_DOFS.index(name)] = value
        steps = round(seconds * control_hz)
        for k in range(1, steps + 1):
            actions.append(np.concatenate([base_velocity, start + (goal - start) * k / steps]))
        start = goal
    return actions


def compose_frame(scene: np.ndarray, cameras: dict[str, np.ndarray]) -> np.ndarray:
    """The scene view on top, the robot's cameras side by side below (padded to the scene's width)."""
    strip = np.concatenate([cameras[c] for c in cv.CAMERAS], axis=1)
    pad = scene.shape[1] - strip.shape[1]
    strip = np.pad(strip, ((0, 0), (pad // 2, pad - pad // 2), (0, 0)))
    return np.concatenate([scene, strip], axis=0)


def run_demo(output: Path, seconds: float | None = None) -> Path:
    env = gym.make("Astribot/S1Empty-v0", render_mode="rgb_array", image_size=212, render_size=(480, 640))
    try:
        env.reset(seed=0)
        actions = demo_actions(env.unwrapped.data.act[3:].copy())
        if seconds is not None:
            actions = actions[: max(1, round(seconds * cv.CONTROL_HZ))]
        with Mp4Writer(output, fps=cv.CONTROL_HZ) as video:
            for action in tqdm(actions, desc="astribot-demo", unit="step"):
                obs, *_ = env.step(action)
                video.add(compose_frame(env.render(), obs["pixels"]))
    finally:
        env.close()
    return output


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="astribot-demo", description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=Path("outputs/astribot_demo.mp4"), help="MP4 to write")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this much simulated time")
    args = parser.parse_args(argv)
    if args.seconds is not None and args.seconds <= 0:
        parser.error("--seconds must be positive")
    path = run_demo(args.output, args.seconds)
    print(f"wrote {path.resolve()}")


if __name__ == "__main__":
    main()
