"""DART demonstrations: the recorder perturbs the executed base and hands, labels the expert's correction,
and the dataset keeps what was executed so an episode replays. Fumbled ones: a grasp missed on purpose,
labelled with the grasp meant, then retried."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import require

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.recording import EXECUTED, Perturbation, perturbed, record_episode
from astribot_gym.tasks import get_task
from astribot_gym.tasks.environment_state import state_names
from astribot_gym.tasks.store_cat_food import CARRY_POSITION, StoreCatFoodExpert
from astribot_gym.tasks.throw_toy import ThrowToyExpert


def test_perturbation_is_smooth_gated_and_of_the_given_size():
    perturb = Perturbation((0.04, 0.02, 0.0), np.random.default_rng(0), horizon=200.0)
    assert np.array_equal(perturb(active=False), np.zeros(3))  # nothing while the expert does not correct it
    executed = np.stack([perturb(active=True) for _ in range(round(200.0 / cv.CONTROL_DT))])
    steady = executed[round(1.0 / cv.CONTROL_DT):]
    np.testing.assert_allclose(steady[:, :2].std(axis=0), [0.04, 0.02], rtol=0.35)
    assert np.all(executed[:, 2] == 0.0)  # (no heading perturbation asked for)
    acceleration = np.abs(np.diff(executed[:, :2], axis=0)).max() / cv.CONTROL_DT
    assert acceleration < 1.0  # well below the base's 2 m/s^2 command ramp: no jolt
    fading = [perturb(active=False)[:2] for _ in range(round(0.6 / cv.CONTROL_DT))]
    assert np.all(fading[-1] == 0.0) and np.abs(fading[0]).max() > 0.0  # fades out over `ramp`, not at once
    with pytest.raises(ValueError, match="sigma"):
        Perturbation((0.04, -0.01, 0.0), np.random.default_rng(0), horizon=10.0)


@pytest.mark.parametrize("representation", cv.EE_REPRESENTATIONS)
def test_a_hand_perturbation_moves_both_targets_together_in_the_base_frame(representation):
    """A held object is moved, not pulled apart: both hands' targets shift by one base-frame translation,
    their orientations and every other command as the expert's."""
    rng = np.random.default_rng(3)
    targets = {arm: pm.pose_to_vector(rng.normal(size=3), pm.rot6d_to_matrix(rng.normal(size=6)))
               for arm in cv.ARMS}
    action = np.zeros(29)
    for arm in cv.ARMS:
        goal = pm.pose_to_vector(targets[arm][:3] + rng.normal(0, 0.02, 3),
                                 pm.rot6d_to_matrix(rng.normal(size=6)))
        action[cv.EE_ACTION_SLICES[f"ee_{arm}"]] = pm.delta(targets[arm], goal, representation)
    action[cv.EE_ACTION_SLICES["gripper"]] = 0.7
    velocity = np.array([0.1, -0.2, 0.05])
    executed = perturbed(action, targets, representation, base_velocity=np.array([0.01, 0.0, 0.02]),
                         hand_velocity=velocity)
    for arm in cv.ARMS:
        block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
        moved, planned = (pm.apply(targets[arm], a[block], representation) for a in (executed, action))
        np.testing.assert_allclose(moved[:3] - planned[:3], velocity * cv.CONTROL_DT, atol=1e-12)
        np.testing.assert_allclose(moved[3:], planned[3:], atol=1e-12)
    np.testing.assert_allclose(executed[:3], [0.01, 0.0, 0.02])
    rest = np.r_[cv.EE_ACTION_SLICES["torso"], cv.EE_ACTION_SLICES["head"], cv.EE_ACTION_SLICES["gripper"]]
    np.testing.assert_array_equal(executed[rest], action[rest])


def hand_shifts(frames: list[dict]) -> dict[str, np.ndarray]:
    """Per arm and step, the executed motion of its target minus the label's, in the base frame (m)."""
    shifts = {}
    for arm in cv.ARMS:
        block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
        ego, base_delta, absolute = (np.stack([f[c][block] for f in frames]).astype(np.float64)
                                     for c in (EXECUTED, "action.ee_delta_base", "action.ee_abs"))
        # the target before the step: R_before = R_delta^T R_after (ee_delta_base and ee_abs labels)
        shifts[arm] = np.stack([pm.rot6d_to_matrix(d[3:]).T @ pm.rot6d_to_matrix(a[3:]) @ e[:3] - d[:3]
                                for e, d, a in zip(ego, base_delta, absolute)])
    return shifts


def write_dataset(record, root):
    """`record` written as a LeRobotDataset at `root` (no cameras)."""
    from lerobot_policy_duocore.data.episode_writer import EpisodeWriter

    names = state_names(get_task("StoreCatFood").environment_state)
    writer = EpisodeWriter("astribot/StoreCatFood", root, (16, 16), cameras=(), environment_state_names=names)
    writer.write(record)
    writer.close()
    return root


#: The perturbations StoreCatFood's DART demonstrations were recorded with (`--dart`, `--dart-hands`).
BASE_SIGMA, HAND_SIGMA = (0.04, 0.04, 0.0), (0.05, 0.05, 0.05)


@pytest.fixture(scope="module")
def cat_food_record():
    """One StoreCatFood demonstration recorded with DART on the base and the hands, no cameras."""
    return record_episode("StoreCatFood", seed=1, cameras=(), dart=BASE_SIGMA, dart_hands=HAND_SIGMA)


def test_labels_are_the_experts_correction_from_where_the_perturbation_put_it(cat_food_record):
    record = cat_food_record
    assert record.success
    cabinet = state_names(get_task("StoreCatFood").environment_state).index("cabinet_x")
    executed = np.stack([f[EXECUTED][:3] for f in record.frames])
    label = np.stack([f["action"][:3] for f in record.frames])
    distance = np.array([f["observation.environment_state"][cabinet] for f in record.frames])
    storing = np.array([f["subtask_index"][0] == 0 for f in record.frames])
    perturbed = np.abs(executed - label).max(axis=1) > 1e-6
    assert 0.1 < perturbed.mean() < 0.8 and not perturbed[~storing].any()  # the door is swept steadily
    # at the cabinet the base keeps station while the pouch goes in: pushed off its spot by several
    # centimetres, the label is the expert's law from there, 1.5 /s times the offset, its change per step
    # limited by DRIVE_ACCEL (the drive's last metres decelerate under that limit)
    spot = StoreCatFoodExpert.CABINET_STANDOFF
    station = np.flatnonzero(storing & perturbed & (np.abs(distance - spot) < 0.05))
    assert len(station) > 60 and np.ptp(distance[station]) > 0.03
    law = 1.5 * (distance[station] - spot)
    change = StoreCatFoodExpert.DRIVE_ACCEL * cv.CONTROL_DT
    before = label[station - 1, 0]
    np.testing.assert_allclose(label[station, 0], np.clip(law, before - change, before + change), atol=1e-4)
    assert np.mean(np.abs(label[station, 0] - law) < 1e-4) > 0.9  # mostly the gain itself, not the limit
    for representation in ("action.ee_delta_base", "action.ee_abs", "action.joint"):  # every column: labels
        np.testing.assert_array_equal(np.stack([f[representation][:3] for f in record.frames]), label)


def test_the_pouch_goes_down_as_soon_as_the_perturbed_base_reaches_the_cabinet(cat_food_record):
    """What starts the insertion must be visible in the state: the base arriving near its spot, not the
    moment a perturbed base happens to meet a tight band. In front of the cabinet the pouch stays at carry
    height only for the carry's arrival and the drive's 0.5 s settle (a 1 cm band held it there 1.7-7.8 s,
    and `state` policies trained on that held it up in front of the opening, run `state_v26`)."""
    names = state_names(get_task("StoreCatFood").environment_state)
    env_state = np.stack([f["observation.environment_state"] for f in cat_food_record.frames])
    near = np.abs(env_state[:, names.index("cabinet_x")] - StoreCatFoodExpert.CABINET_STANDOFF) < 0.06
    high = env_state[:, names.index("cat_food_z")] > CARRY_POSITION[1] - 0.01
    assert cat_food_record.success and near.any()
    assert np.sum(near & high) * cv.CONTROL_DT < 1.5


def test_hands_are_perturbed_together_only_while_a_move_heads_for_its_goal(cat_food_record):
    """From the columns alone: per step, the executed arm motion minus the label's, in the base frame, is
    one translation for both hands (the pouch is moved, not pulled apart), of the given size, present on
    the way to the cabinet and absent once the plan asks for steadiness (the release, the door)."""
    frames = cat_food_record.frames
    shifts = hand_shifts(frames)
    np.testing.assert_allclose(shifts["left"], shifts["right"], atol=2e-5)
    size = np.linalg.norm(shifts["left"], axis=1) / cv.CONTROL_DT  # m/s
    perturbed = size > 1e-3
    storing = np.array([f["subtask_index"][0] == 0 for f in frames])
    assert 0.05 < perturbed.mean() < 0.6 and not perturbed[~storing].any()
    assert 0.03 < np.percentile(size[perturbed], 90) < 4 * np.linalg.norm(HAND_SIGMA)


@pytest.mark.parametrize("representation", ["ee_delta_ego", "ee_abs"])
def test_a_perturbed_episode_replays_from_what_was_executed(cat_food_record, tmp_path, representation):
    require("lerobot_policy_duocore")
    from lerobot_policy_duocore.sim import replay

    root = write_dataset(cat_food_record, tmp_path / "StoreCatFood")
    task, episodes = replay.load_episodes("astribot/StoreCatFood", root, representation)
    episode = episodes[0]
    executed = np.stack([f[EXECUTED] for f in cat_food_record.frames])
    np.testing.assert_array_equal(episode["executed"], executed)
    if representation == "ee_delta_ego":
        assert not np.allclose(episode["actions"], executed)  # (the labels are the expert's own)
    assert episode["seed"] == cat_food_record.seed
    result = replay.replay_episode(task, episode["seed"], episode["actions"], representation, episode["executed"])
    assert result["success"]


def test_chunk_entries_moved_by_a_later_perturbation_are_found_from_the_columns(cat_food_record, tmp_path,
                                                                              tiny_dataset):
    """`--policy.perturbation_tolerance`: a chunk starting at frame k keeps its first step (the expert's
    correction from there) and drops the hands' (the base's) entries of every later step that the
    perturbation executed since k has moved by more than the tolerance: read back from the dataset's
    columns, the accumulated shifts are the recorder's own; an unperturbed dataset drops nothing."""
    require("lerobot_policy_duocore")
    import torch
    from lerobot.datasets import LeRobotDatasetMetadata
    from lerobot_policy_duocore.perturbation_mask import PerturbationMask, perturbation_paths

    root = write_dataset(cat_food_record, tmp_path / "StoreCatFood")
    frames = cat_food_record.frames
    hands, base, _ = perturbation_paths(root)
    np.testing.assert_allclose(hands[1:], np.cumsum(hand_shifts(frames)["left"], axis=0)[:-1], atol=1e-4)
    executed, label = (np.stack([f[c][:2] for f in frames]) for c in (EXECUTED, "action"))
    np.testing.assert_allclose(base[1:], np.cumsum(executed - label, axis=0)[:-1] * cv.CONTROL_DT, atol=1e-5)
    assert np.linalg.norm(hands[-1]) > 0.02  # (the hands were pushed by centimetres over the episode)

    features = LeRobotDatasetMetadata("astribot/StoreCatFood", root=root).features
    tolerance, chunk = 0.01, 32
    drop = PerturbationMask(root, features, chunk, tolerance)(torch.arange(len(frames))).numpy()
    assert drop.shape == (len(frames), chunk, 29) and not drop[:, 0].any()
    later = np.minimum(np.arange(len(frames))[:, None] + np.arange(chunk), len(frames) - 1)
    for block, path in (("ee_left", hands), ("ee_right", hands), ("base", base)):
        moved = np.linalg.norm(path[later] - path[:, None], axis=-1) > tolerance
        assert np.all(drop[..., cv.EE_ACTION_SLICES[block]] == moved[..., None])
    rest = np.r_[cv.EE_ACTION_SLICES["torso"], cv.EE_ACTION_SLICES["head"], cv.EE_ACTION_SLICES["gripper"]]
    assert not drop[..., rest].any()
    per_step = drop[..., cv.EE_ACTION_SLICES["ee_left"]].any(-1).mean(0)
    assert 0.1 < per_step[-1] < 0.9 and np.all(np.diff(per_step[1:]) >= -0.02)  # more, the further on

    plain = LeRobotDatasetMetadata("astribot/ThrowToy", root=tiny_dataset)
    assert PerturbationMask(tiny_dataset, plain.features, chunk, tolerance).fraction == 0.0
    with pytest.raises(ValueError, match="executed_action"):
        PerturbationMask(root, {k: v for k, v in features.items() if k != EXECUTED}, chunk, tolerance)


@pytest.fixture(scope="module")
def fumbled_toy_record():
    """One ThrowToy demonstration whose first grasp misses on purpose (`--fumble 1`), no cameras."""
    return record_episode("ThrowToy", seed=2, cameras=(), fumble=1.0)


def test_a_missed_grasp_is_labelled_with_the_grasp_meant_and_then_retried(fumbled_toy_record):
    """The right hand goes down `MISS` beside the toy, one horizontal offset held through the grip and the
    check lift, while the labels aim at the toy itself; no finger touches the toy (it stays where it lay),
    the jaws close on nothing, open, and the second grasp (labels and execution alike) picks the toy up
    and throws it."""
    frames = fumbled_toy_record.frames
    assert fumbled_toy_record.success
    shifts = hand_shifts(frames)
    picking = np.array([f["subtask_index"][0] == 0 for f in frames])
    window = np.flatnonzero(picking & (np.linalg.norm(shifts["right"], axis=1) > 1e-6))
    assert len(window) > 40 and np.all(np.diff(window) == 1)  # one block, from the approach to the check
    miss = np.linalg.norm(shifts["right"][window], axis=1)
    assert any(np.allclose(miss, d, atol=1e-4) for d in ThrowToyExpert.MISS.values())
    np.testing.assert_allclose(shifts["right"][window, 2], 0.0, atol=1e-6)
    assert np.abs(shifts["right"][window] - shifts["right"][window[0]]).max() < 1e-6  # held constant
    assert np.abs(shifts["left"][picking]).max() < 1e-9
    names = state_names(get_task("ThrowToy").environment_state)
    toy = np.stack([f["observation.environment_state"][[names.index("toy_x"), names.index("toy_y")]]
                    for f in frames])
    labelled = np.stack([f["action.ee_abs"][cv.EE_ACTION_SLICES["ee_right"]][:2] for f in frames])
    hand = np.stack([f["observation.state"][[cv.STATE_NAMES.index("ee_right_x"), cv.STATE_NAMES.index("ee_right_y")]]
                     for f in frames])
    closing = window[[f["action.ee_abs"][cv.EE_ACTION_SLICES["gripper"]][1] > 0.5 for f in
                      (frames[i] for i in window)]]
    assert len(closing) > 0
    assert np.linalg.norm(labelled[closing] - toy[closing], axis=1).max() < 0.02  # the labels: at the toy
    assert np.linalg.norm(hand[closing] - toy[closing], axis=1).min() > 0.05  # the hand: beside it
    assert np.linalg.norm(toy[window] - toy[0], axis=1).max() < 0.002  # and never on it
    right_jaw = np.array([f["action.ee_abs"][cv.EE_ACTION_SLICES["gripper"]][1] for f in frames])
    after = right_jaw[window[-1] + 1:]
    assert after[0] < 0.5 < after.max()  # opened after the miss, closed again on the retry


def test_only_an_expert_that_can_miss_on_purpose_takes_a_fumble():
    with pytest.raises(ValueError, match="cannot miss a grasp"):
        StoreCatFoodExpert(fumble=0.5)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        ThrowToyExpert(fumble=1.5)


def test_the_collector_names_a_fumble_it_cannot_record(capsys):
    require("lerobot_policy_duocore")
    from lerobot_policy_duocore.sim import collect

    for argv, message in ((["--task", "StoreCatFood", "--fumble", "0.3"], "cannot miss a grasp"),
                          (["--task", "ThrowToy", "--fumble", "-0.1"], "[0, 1]")):
        with pytest.raises(SystemExit):
            collect.parse_args(argv)
        assert message in capsys.readouterr().err
    assert collect.parse_args(["--task", "ThrowToy", "--fumble", "0.3"]).fumble == 0.3
