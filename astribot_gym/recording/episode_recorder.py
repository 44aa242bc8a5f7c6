"""Run a task's scripted expert for one episode and record every frame in the dataset schema."""

from __future__ import annotations

from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.recording.base_perturbation import BasePerturbation
from astribot_gym.recording.schema import ACTION_COLUMNS, EXECUTED_BASE


@dataclass
class EpisodeRecord:
    """One recorded episode: frames (dicts keyed by dataset feature) and its outcome."""

    task: str
    seed: int
    instruction: str
    frames: list[dict[str, np.ndarray]] = field(default_factory=list)
    success: bool = False
    subtasks: dict[str, str] = field(default_factory=dict)


def actions_of_step(env, targets_before: dict[str, np.ndarray], applied: np.ndarray | None = None,
                    base_label: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Every representation of the step `env` just executed (env: a TaskEnv in EE mode), and the executed
    base velocity; `applied` is that step's action in the controller's representation (default
    `env.applied_action`), `base_label` the base velocity to label it with (default: the executed one;
    the expert's own command where the recorder perturbed it). Imports no controller: the recorder
    stays importable without MuJoCo, as the plugin's policy code needs (`tests/test_policy.py`).

    The EE columns differ only in the arm blocks: the applied `ee_delta_ego` deltas, the same motion of
    the controller's targets expressed in the base frame, and the targets themselves. The joint column
    is the base velocity plus the servo targets the step ended at.
    """
    applied = env.applied_action if applied is None else applied
    base = cv.EE_ACTION_SLICES["base"]
    executed_base = applied[base].copy()
    if base_label is not None:
        applied = applied.copy()
        applied[base] = base_label  # (the experts command the base within its limits)
    targets_after = env.controller.ee_targets
    out = {EXECUTED_BASE: executed_base.astype(np.float32)}
    for representation in cv.EE_REPRESENTATIONS:
        a = applied.copy()
        if representation != env.controller.representation:
            for arm in cv.ARMS:
                delta = pm.delta(targets_before[arm], targets_after[arm], representation)
                a[cv.EE_ACTION_SLICES[f"ee_{arm}"]] = delta
        out[ACTION_COLUMNS[representation]] = a.astype(np.float32)
    joint = np.concatenate([applied[:3], env.robot.servo_targets(env.data)[3:]])
    out[ACTION_COLUMNS["joint"]] = joint.astype(np.float32)
    return out


def record_episode(
    task: str,
    seed: int,
    image_size: tuple[int, int] = (224, 224),
    cameras: tuple[str, ...] = cv.CAMERAS,
    noise: float = 1.0,
    dart: tuple[float, float, float] | None = None,
) -> EpisodeRecord:
    """Roll out the expert of `task` from `seed` (EE mode, `ee_delta_ego`) and record each frame:
    the observation before the step (the task's environment state included), every representation of
    the step's action, the active subtask. `dart`: the standard deviation (vx, vy, wz) of the
    perturbation of the executed base velocity (`BasePerturbation`; default the expert's `DART_SIGMA`);
    the action columns hold the expert's own commands, `executed_base_velocity` what was executed."""
    env = gym.make(f"Astribot/{task}-v0", cameras=cameras, image_size=image_size, action_mode="ee",
                   action_representation="ee_delta_ego", environment_state=True)
    u = env.unwrapped
    try:
        obs, info = env.reset(seed=seed)
        expert = u.task.expert(noise=noise)
        expert.reset(env, seed=seed)
        sigma = expert.DART_SIGMA if dart is None else dart
        perturb = (BasePerturbation(sigma, np.random.default_rng([seed, 1]), u.task.episode_seconds)
                   if np.any(np.asarray(sigma) > 0) else None)
        record = EpisodeRecord(task=task, seed=seed, instruction=u.task.instruction)
        while True:
            frame = {f"observation.images.{c}": obs["pixels"][c] for c in cameras}
            frame["observation.state"] = obs["agent_pos"]
            frame["observation.environment_state"] = obs["environment_state"]
            frame["subtask_index"] = np.array([info["subtask_index"]], dtype=np.int64)
            frame["episode_seed"] = np.array([seed], dtype=np.int64)
            before = {arm: pose.copy() for arm, pose in u.controller.ee_targets.items()}
            action = expert.act(obs)
            executed = action if perturb is None else perturb(action, expert.perturbable)
            obs, _, terminated, truncated, info = env.step(executed)
            label = None if perturb is None else action[cv.EE_ACTION_SLICES["base"]]
            frame.update(actions_of_step(u, before, base_label=label))
            record.frames.append(frame)
            if terminated or truncated:
                break
        record.success = bool(info["is_success"])
        record.subtasks = dict(info["subtasks"])
        return record
    finally:
        env.close()
