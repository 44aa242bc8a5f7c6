"""DART demonstrations: the recorder perturbs the executed base, labels the expert's correction, and the
dataset keeps what was executed so an episode replays."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import require

from astribot_gym import conventions as cv
from astribot_gym.recording import EXECUTED_BASE, BasePerturbation, record_episode
from astribot_gym.tasks import get_task
from astribot_gym.tasks.environment_state import state_names
from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert


def test_perturbation_is_smooth_gated_and_of_the_given_size():
    perturb = BasePerturbation((0.04, 0.02, 0.0), np.random.default_rng(0), horizon=200.0)
    hold = np.zeros(29)
    assert np.array_equal(perturb(hold, active=False), hold)  # nothing while the expert's base is open loop
    executed = np.stack([perturb(hold, active=True)[:3] for _ in range(round(200.0 / cv.CONTROL_DT))])
    steady = executed[round(1.0 / cv.CONTROL_DT):]
    np.testing.assert_allclose(steady[:, :2].std(axis=0), [0.04, 0.02], rtol=0.35)
    assert np.all(executed[:, 2] == 0.0)  # (no heading perturbation asked for)
    acceleration = np.abs(np.diff(executed[:, :2], axis=0)).max() / cv.CONTROL_DT
    assert acceleration < 1.0  # well below the base's 2 m/s^2 command ramp: no jolt
    fading = [perturb(hold, active=False)[:2] for _ in range(round(0.6 / cv.CONTROL_DT))]
    assert np.all(fading[-1] == 0.0) and np.abs(fading[0]).max() > 0.0  # fades out over `ramp`, not at once
    with pytest.raises(ValueError, match="sigma"):
        BasePerturbation((0.04, -0.01, 0.0), np.random.default_rng(0), horizon=10.0)


@pytest.fixture(scope="module")
def cat_food_record():
    """One StoreCatFood demonstration recorded with the expert's DART perturbation, no cameras."""
    assert np.any(np.array(StoreCatFoodExpert.DART_SIGMA) > 0)
    return record_episode("StoreCatFood", seed=0, cameras=())


def test_labels_are_the_experts_correction_from_where_the_perturbation_put_it(cat_food_record):
    record = cat_food_record
    assert record.success
    cabinet = state_names(get_task("StoreCatFood").environment_state).index("cabinet_x")
    executed = np.stack([f[EXECUTED_BASE] for f in record.frames])
    label = np.stack([f["action"][:3] for f in record.frames])
    distance = np.array([f["observation.environment_state"][cabinet] for f in record.frames])
    storing = np.array([f["subtask_index"][0] == 0 for f in record.frames])
    perturbed = np.abs(executed - label).max(axis=1) > 1e-6
    assert 0.1 < perturbed.mean() < 0.8 and not perturbed[~storing].any()  # the door is swept steadily
    # at the cabinet the base keeps station while the pouch goes in: pushed off its spot by several
    # centimetres, the label is the expert's law from there, 1.5 /s times the offset
    spot = StoreCatFoodExpert.CABINET_STANDOFF
    station = storing & perturbed & (np.abs(distance - spot) < 0.05)
    assert station.sum() > 60 and np.ptp(distance[station]) > 0.03
    np.testing.assert_allclose(label[station, 0], 1.5 * (distance[station] - spot), atol=1e-4)
    for representation in ("action.ee_delta_base", "action.ee_abs", "action.joint"):  # every column: labels
        np.testing.assert_array_equal(np.stack([f[representation][:3] for f in record.frames]), label)


def test_a_perturbed_episode_replays_from_its_executed_base(cat_food_record, tmp_path):
    require("lerobot_policy_duocore")
    from lerobot_policy_duocore.data.episode_writer import EpisodeWriter
    from lerobot_policy_duocore.sim import replay

    root = tmp_path / "StoreCatFood"
    names = state_names(get_task("StoreCatFood").environment_state)
    writer = EpisodeWriter("astribot/StoreCatFood", root, (16, 16), cameras=(), environment_state_names=names)
    writer.write(cat_food_record)
    writer.close()
    task, episodes = replay.load_episodes("astribot/StoreCatFood", root, "ee_delta_ego")
    actions = episodes[0]["actions"]
    executed = np.stack([f[EXECUTED_BASE] for f in cat_food_record.frames])
    np.testing.assert_array_equal(actions[:, :3], executed)
    assert replay.replay_episode(task, 0, actions, "ee_delta_ego")["success"]
