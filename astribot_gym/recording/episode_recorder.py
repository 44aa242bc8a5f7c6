"""Run a task's scripted expert for one episode and record every frame in the dataset schema."""

from __future__ import annotations

from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.recording.perturbation import Perturbation, perturbed, shifted
from astribot_gym.recording.schema import ACTION_COLUMNS, EXECUTED

#: The hands' perturbation (`Perturbation`): knots every HAND_PERIOD s, faded in and out over HAND_RAMP s
#: (a move lets it act only while its targets are more than `skills.REACH_MARGIN` from arrival).
HAND_PERIOD = 0.5
HAND_RAMP = 0.2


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
                    label: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Every representation of the step `env` just executed (env: a TaskEnv in EE mode) and the executed
    action; `applied` is that step's action in the controller's representation (default
    `env.applied_action`), `label` the action to label it with (default: the executed one; the expert's
    own where the recorder perturbed it: its base velocity and arm blocks replace the executed ones).
    Imports no controller: the recorder stays importable without MuJoCo, as the plugin's policy code
    needs (`tests/test_policy.py`).

    The EE columns differ only in the arm blocks: the label's `ee_delta_ego` deltas, the same motion of
    the targets expressed in the base frame, and the targets the label moves to. The joint column is
    the labelled base velocity plus the servo targets the step ended at.
    """
    applied = env.applied_action if applied is None else applied
    source = env.controller.representation
    executed_targets = env.controller.ee_targets
    labelled, label_targets = applied.copy(), executed_targets
    if label is not None:
        labelled[cv.EE_ACTION_SLICES["base"]] = label[cv.EE_ACTION_SLICES["base"]]
        label_targets = {}
        for arm in cv.ARMS:
            block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
            labelled[block] = label[block]
            label_targets[arm] = pm.apply(targets_before[arm], label[block], source)

    def expressed(action: np.ndarray, targets: dict[str, np.ndarray], representation: str) -> np.ndarray:
        """`action` with its arm blocks as the motion targets_before -> `targets` in `representation`."""
        a = action.copy()
        if representation != source:
            for arm in cv.ARMS:
                block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
                a[block] = pm.delta(targets_before[arm], targets[arm], representation)
        return a.astype(np.float32)

    out = {EXECUTED: expressed(applied, executed_targets, "ee_delta_ego")}
    for representation in cv.EE_REPRESENTATIONS:
        out[ACTION_COLUMNS[representation]] = expressed(labelled, label_targets, representation)
    joint = np.concatenate([labelled[cv.EE_ACTION_SLICES["base"]], env.robot.servo_targets(env.data)[3:]])
    out[ACTION_COLUMNS["joint"]] = joint.astype(np.float32)
    return out


def record_episode(
    task: str,
    seed: int,
    image_size: tuple[int, int] = (224, 224),
    cameras: tuple[str, ...] = cv.CAMERAS,
    noise: float = 1.0,
    dart: tuple[float, float, float] | None = None,
    dart_hands: tuple[float, float, float] | None = None,
    fumble: float = 0.0,
) -> EpisodeRecord:
    """Roll out the expert of `task` from `seed` (EE mode, `ee_delta_ego`) and record each frame:
    the observation before the step (the task's environment state included), every representation of
    the step's action, the active subtask. `dart`: the standard deviations (vx, vy, wz) of the
    perturbation of the executed base velocity, `dart_hands` those (x, y, z, base frame) of the velocity
    that shifts both hands' targets (`Perturbation`; defaults the expert's `DART_SIGMA`,
    `DART_HAND_SIGMA`); the action columns hold the expert's own commands, `executed_action` what was
    executed. Where the expert errs on purpose (`fumble`: the fraction of episodes whose first grasp it
    misses, `Expert.label_offsets`), the action columns hold the goals it meant: those executed less the
    offsets."""
    env = gym.make(f"Astribot/{task}-v0", cameras=cameras, image_size=image_size, action_mode="ee",
                   action_representation="ee_delta_ego", environment_state=True)
    u = env.unwrapped
    try:
        obs, info = env.reset(seed=seed)
        expert = u.task.expert(noise=noise, fumble=fumble)
        expert.reset(env, seed=seed)
        horizon = u.task.episode_seconds
        sigma = expert.DART_SIGMA if dart is None else dart
        base_noise = (Perturbation(sigma, np.random.default_rng([seed, 1]), horizon)
                      if np.any(np.asarray(sigma) > 0) else None)
        sigma = expert.DART_HAND_SIGMA if dart_hands is None else dart_hands
        hand_noise = (Perturbation(sigma, np.random.default_rng([seed, 2]), horizon, period=HAND_PERIOD,
                                   ramp=HAND_RAMP)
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
            executed = perturbed(
                action, before, u.controller.representation,
                base_velocity=None if base_noise is None else base_noise(expert.perturbable),
                hand_velocity=None if hand_noise is None else hand_noise(expert.hands_perturbable))
            offsets = expert.label_offsets
            if offsets:
                label = shifted(action, before, u.controller.representation, {a: -o for a, o in offsets.items()})
            else:
                label = None if base_noise is None and hand_noise is None else action
            obs, _, terminated, truncated, info = env.step(executed)
            frame.update(actions_of_step(u, before, label=label))
            record.frames.append(frame)
            if terminated or truncated:
                break
        record.success = bool(info["is_success"])
        record.subtasks = dict(info["subtasks"])
        return record
    finally:
        env.close()
