"""The task machinery and the tasks: contract, determinism, protocol, experts, predicates."""

from __future__ import annotations

import dataclasses
from contextlib import closing

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import astribot_gym
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.spec import Subtask
from astribot_gym.tasks.task_env import TaskEnv
from astribot_gym.tip_monitor import TIP_LIFT

gym.register_envs(astribot_gym)
TASK_NAMES = sorted(TASKS)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_task_env_passes_check_env(name):
    env = gym.make(f"Astribot/{name}-v0", image_size=32).unwrapped
    check_env(env, skip_render_check=True)
    assert env.task is get_task(name)
    env.close()


@pytest.mark.parametrize("name", TASK_NAMES)
def test_same_seed_same_episode_and_different_seeds_differ(name):
    def first_obs(seed):
        env = gym.make(f"Astribot/{name}-v0", image_size=32)
        obs, info = env.reset(seed=seed)
        qpos = env.unwrapped.data.qpos.copy()
        obs2, *_ = env.step(env.unwrapped.hold_action())
        env.close()
        return obs, obs2, qpos, info

    a, b, c = first_obs(7), first_obs(7), first_obs(8)
    np.testing.assert_array_equal(a[2], b[2])
    for x, y in ((a[0], b[0]), (a[1], b[1])):
        np.testing.assert_array_equal(x["agent_pos"], y["agent_pos"])
        np.testing.assert_array_equal(x["pixels"]["head"], y["pixels"]["head"])
    assert not np.allclose(a[2], c[2])
    assert a[3]["subtasks"] == {s.name: "pending" for s in get_task(name).subtasks}
    assert a[3]["is_success"] is False and a[3]["subtask_index"] == 0


def test_randomization_stays_in_the_ranges_each_task_declares():
    from astribot_gym.tasks import (
        deliver_drink,
        organize_shoes,
        pick_up_toys,
        store_cat_food,
        throw_toy,
        throw_trash,
    )

    def shoes(env):
        left, right = (env.ctx.position(s) for s in organize_shoes.SHOES)
        return {"pair_x": (left[0] + right[0]) / 2, "pair_y": (left[1] + right[1]) / 2,
                "spacing": left[1] - right[1], "left_yaw": _yaw(env.ctx.rotation("shoe_left")),
                "right_yaw": _yaw(env.ctx.rotation("shoe_right")), "rack_x": env.ctx.position("rack")[0],
                "rack_y": env.ctx.position("rack")[1], "rack_yaw": _yaw(env.ctx.rotation("rack"))}

    def toys(env):
        values = {f"{toy}_{axis}": env.ctx.position(toy)[i] for toy in ("teddy", "drum", "bone", "bin")
                  for i, axis in enumerate("xy")}
        return {**values, **{f"{b}_yaw": _yaw(env.ctx.rotation(b)) for b in ("teddy", "bone", "bin")}}

    def drink(env):
        table, wall, desk = (env.ctx.position(b) for b in ("table", "wall", "desk"))
        can = env.ctx.position("drink")
        return {"table_x": table[0], "table_y": table[1], "drink_x": can[0] - table[0], "drink_y": can[1] - table[1],
                "wall_x": wall[0], "wall_y": wall[1], "desk_x": desk[0] - wall[0], "desk_y": desk[1] - wall[1]}

    readers = {
        "DeliverDrink": (deliver_drink.RANGES, drink),
        "OrganizeShoes": (organize_shoes.RANGES, shoes),
        "PickUpToys": (pick_up_toys.RANGES, toys),
        "StoreCatFood": (store_cat_food.RANGES, lambda env: {
            "bag_x": env.ctx.position("cat_food")[0], "bag_y": env.ctx.position("cat_food")[1],
            "bag_yaw": _yaw(env.ctx.rotation("cat_food")),
            "cabinet_x": env.ctx.position("cabinet")[0], "cabinet_y": env.ctx.position("cabinet")[1],
            "door": env.ctx.joint("door")}),
        "ThrowToy": (throw_toy.RANGES, lambda env: {
            "toy_x": env.ctx.position("toy")[0], "toy_y": env.ctx.position("toy")[1],
            "toy_yaw": _yaw(env.ctx.rotation("toy"))}),
        "ThrowTrash": (throw_trash.RANGES, lambda env: {
            "stool_x": env.ctx.position("stool")[0], "stool_y": env.ctx.position("stool")[1],
            "cup_x": env.ctx.position("cup")[0] - env.ctx.position("stool")[0],
            "cup_y": env.ctx.position("cup")[1] - env.ctx.position("stool")[1],
            "bin_x": env.ctx.position("bin")[0], "bin_y": env.ctx.position("bin")[1],
            "bin_yaw": _yaw(env.ctx.rotation("bin"))}),
    }
    for name, (ranges, read) in readers.items():
        env = gym.make(f"Astribot/{name}-v0", cameras=()).unwrapped
        seen = {key: [] for key in ranges}
        for seed in range(20):
            env.reset(seed=seed)
            base = env.data.qpos[env.robot.qpos_adr[:3]]
            values = {**read(env), "base_x": base[0], "base_y": base[1], "base_yaw": base[2]}
            assert set(values) == set(ranges), name
            for key, value in values.items():
                seen[key].append(value)
        for key, (low, high) in ranges.items():
            assert low - 1e-9 <= min(seen[key]) and max(seen[key]) <= high + 1e-9, (name, key)
            assert max(seen[key]) - min(seen[key]) > 0.5 * (high - low), (name, key)  # the range is used
        env.close()


def _yaw(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def _spec_with(name: str, **changes):
    return dataclasses.replace(get_task(name), **changes)


def test_episode_terminates_at_the_first_failure():
    never = lambda ctx: False  # noqa: E731
    spec = _spec_with(
        "ThrowToy",
        subtasks=(Subtask("wait", "times out", success=never, time_budget=0.5), Subtask("later", "", success=never)),
    )
    env = TaskEnv(spec, cameras=())
    env.reset(seed=0)
    for step in range(1, 30):
        _, reward, terminated, truncated, info = env.step(env.hold_action())
        if terminated:
            break
    assert terminated and not truncated and step == 11
    assert info["subtasks"] == {"wait": "failed", "later": "pending"} and info["is_success"] is False


def test_episode_truncates_at_the_time_limit():
    never = lambda ctx: False  # noqa: E731
    spec = _spec_with("ThrowToy", subtasks=(Subtask("wait", "", success=never, time_budget=100),), episode_seconds=1.0)
    env = TaskEnv(spec, cameras=())
    env.reset(seed=0)
    for step in range(1, 40):
        _, _, terminated, truncated, info = env.step(env.hold_action())
        if terminated or truncated:
            break
    assert truncated and not terminated and step == 20


def test_success_order_rewards_and_termination():
    always = lambda ctx: True  # noqa: E731
    never = lambda ctx: False  # noqa: E731
    spec = _spec_with("ThrowToy", subtasks=(Subtask("a", "", success=always), Subtask("b", "", success=never,
                                                                                    progress=lambda ctx: 0.5)))
    dense = TaskEnv(spec, cameras=())
    dense.reset(seed=0)
    _, reward, terminated, _, info = dense.step(dense.hold_action())
    assert info["subtasks"] == {"a": "success", "b": "pending"} and info["subtask_index"] == 1
    assert reward == pytest.approx(0.75) and not terminated
    spec = _spec_with("ThrowToy", subtasks=(Subtask("a", "", success=always), Subtask("b", "", success=always)))
    sparse = TaskEnv(spec, cameras=(), reward_type="sparse")
    sparse.reset(seed=0)
    _, reward, terminated, _, info = sparse.step(sparse.hold_action())
    assert reward == 1.0 and terminated and info["is_success"]
    with pytest.raises(ValueError, match="reward_type"):
        TaskEnv(spec, cameras=(), reward_type="shaped")


def test_unknown_task_raises():
    with pytest.raises(ValueError, match="unknown task"):
        get_task("MakeCoffee")


@pytest.mark.parametrize("name", TASK_NAMES)
def test_scenes_have_no_attachment_constraints_or_mocap(name):
    env = gym.make(f"Astribot/{name}-v0", cameras=()).unwrapped
    m = env.model
    assert m.nmocap == 0
    # the only equalities are the robot's own finger couplings
    joints = {(m.joint(m.eq_obj1id[i]).name, m.joint(m.eq_obj2id[i]).name) for i in range(m.neq)}
    assert joints == {("gripper_left_l", "gripper_left_r"), ("gripper_right_l", "gripper_right_r")}
    env.close()


@pytest.mark.parametrize("seeds, needed", [
    pytest.param(3, 3, id="3-seeds"),
    pytest.param(10, 9, id="10-seeds", marks=pytest.mark.slow),
])
@pytest.mark.parametrize("name", TASK_NAMES)
def test_scripted_expert_solves_its_seeds(name, seeds, needed):
    """The expert solves the task on seeds 0.. without tipping the robot (a tip fails the episode)."""
    successes = []
    for seed in range(seeds):
        env = gym.make(f"Astribot/{name}-v0", cameras=())
        obs, _ = env.reset(seed=seed)
        expert = env.unwrapped.task.expert()
        expert.reset(env, seed=seed)
        while True:
            obs, _, terminated, truncated, info = env.step(expert.act(obs))
            if terminated or truncated:
                break
        successes.append(info["is_success"])
        env.close()
    assert sum(successes) >= needed, successes


# ------------------------------------------------------------------ predicates on constructed states
def _set_free(env, body: str, position, quat=(1.0, 0.0, 0.0, 0.0)) -> None:
    m, d = env.model, env.data
    adr = m.jnt_qposadr[m.body_jntadr[m.body(body).id]]
    d.qpos[adr : adr + 7] = [*position, *quat]
    dof = m.jnt_dofadr[m.body_jntadr[m.body(body).id]]
    d.qvel[dof : dof + 6] = 0.0


def _forward(env) -> None:
    import mujoco

    mujoco.mj_forward(env.model, env.data)
    env.ctx.reset_contacts()


def _scene(name: str) -> TaskEnv:
    """Task `name`'s env reset to seed 0, for constructed states."""
    env = gym.make(f"Astribot/{name}-v0", cameras=()).unwrapped
    env.reset(seed=0)
    return env


@pytest.fixture
def cat_food():
    with closing(_scene("StoreCatFood")) as env:
        yield env


def test_inside_region_distinguishes_inside_partly_inside_and_outside(cat_food):
    env = cat_food
    inside = P.InsideRegion("cat_food", "cabinet_interior")
    cabinet = env.ctx.position("cabinet")
    _set_free(env, "cat_food", cabinet + [0.2, 0.0, 0.34])
    _forward(env)
    assert inside(env.ctx)
    _set_free(env, "cat_food", cabinet + [0.02, 0.0, 0.34])  # its back half sticks out of the front
    _forward(env)
    assert not inside(env.ctx)
    _set_free(env, "cat_food", cabinet + [-0.5, 0.0, 0.07])
    _forward(env)
    assert not inside(env.ctx)


def test_cat_food_expert_stops_the_base_where_the_state_says_for_the_grasp():
    """Demonstrations that always stop at one spot teach a policy to reach where the pouch usually is, and a
    stop drawn at random is one no state shows: the expert's base moves only as far as it must to bring the
    pouch into `GRASP_BAND` (a pouch inside it stays where it is), so its stops differ with the pouch."""
    from astribot_gym.tasks.store_cat_food import BAG, StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    seen, stops = [], []
    for seed in range(6):
        env.reset(seed=seed)
        seen.append(env.unwrapped.ctx.pose_in_base(BAG)[0][:2])
        expert = StoreCatFoodExpert()
        expert.reset(env, seed=seed)
        for action in expert.approach_bag(expert.skills):
            env.step(action)
        stops.append(env.unwrapped.ctx.pose_in_base(BAG)[0][:2])
    env.close()
    seen, stops = np.array(seen), np.array(stops)
    goals = np.clip(seen, *StoreCatFoodExpert.GRASP_BAND)
    assert np.all(np.abs(stops - goals) <= 0.012)  # the approach stops within 1 cm
    assert np.any(np.abs(seen - goals).max(axis=1) > 0.02)  # some pouch needed the base to move
    assert np.ptp(stops[:, 0]) > 0.02 and np.ptp(stops[:, 1]) > 0.015


@pytest.mark.parametrize("error_cm", [(0.0, 0.0, -1.5), (0.0, 1.5, 0.0), (-1.5, 0.0, 0.0)])
def test_cat_food_pinch_tolerates_a_target_off_by_one_and_a_half_centimetres(error_cm):
    """A policy's pinch is never exact: with both hands' pinch targets 1.5 cm off (low, sideways, short) the
    expert still lifts the pouch with both arms and never tips the robot. Before, 1 cm low pressed the
    fingertips into the pouch and tipped the robot, and 1 cm sideways closed the chattering jaws on nothing."""
    from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    obs, _ = env.reset(seed=0)
    expert = StoreCatFoodExpert()
    expert.pinch_error = np.array(error_cm) / 100
    expert.reset(env, seed=0)
    lifted = False
    for _ in range(int(12.0 / 0.05)):
        obs, _, terminated, _, info = env.step(expert.act(obs))
        assert not info["tipped"] and not terminated
        lifted |= info["conditions"]["store"]["lifted_with_both_arms"]
    env.close()
    assert lifted


@pytest.mark.parametrize("error_cm", [(0.0, -7.0, 0.0), (-3.0, 0.0, 0.0)])
def test_cat_food_door_sweep_tolerates_a_hand_several_centimetres_off(error_cm):
    """A policy's door sweep is never exact: with the left hand's sweep targets 7 cm nearer the door's outer
    face or 3 cm short of it, the expert still shuts the door and never tips the robot. Before, a hand 7 cm
    nearer came down on the door's top edge and tipped the robot, and 3 cm short left the door open."""
    from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    obs, info = env.reset(seed=0)
    expert = StoreCatFoodExpert()
    expert.door_error = np.array(error_cm) / 100
    expert.reset(env, seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = env.step(expert.act(obs))
    env.close()
    assert not info["tipped"]
    assert info["subtasks"] == {"store": "success", "close_door": "success"}


def test_cat_food_is_stored_with_a_closing_command_short_of_one():
    """A learned policy closes with 0.93-0.99, not 1: the gripper servo, aimed past the stroke against a
    stiff stop, still squeezes the 8 mm seams at 0.9 and the expert stores the pouch. Aimed at the stroke
    itself it squeezed nothing below 0.956, and with 0.97 the pouch slipped out after the lift."""
    from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    obs, info = env.reset(seed=1)
    expert = StoreCatFoodExpert()
    expert.closure = 0.9
    expert.reset(env, seed=1)
    terminated = truncated = False
    while not (terminated or truncated or info["subtasks"]["store"] == "success"):
        obs, _, terminated, truncated, info = env.step(expert.act(obs))
    env.close()
    assert info["subtasks"]["store"] == "success"


def test_cat_food_expert_drives_off_as_the_pouch_comes_in_and_keeps_station_at_the_cabinet():
    """The demonstrations must never hold the pouch at the chest with the base at rest and the cabinet still
    far: from such a state the expert once both stood (until its carry's targets arrived) and drove, and the
    `state` policies trained on it stood. The base sets off as the carry begins, its command rising by at most
    DRIVE_ACCEL, and is already driving before the pouch has come in. At the spot in front of the cabinet it
    keeps station while the pouch goes in: its command stays the law of the cabinet's distance (1.5 /s times
    the offset), never a hold wherever the base happens to be."""
    from astribot_gym import conventions as cv
    from astribot_gym.tasks.store_cat_food import BAG, CABINET, CARRY_POSITION, StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    ctx, base = env.unwrapped.ctx, cv.EE_ACTION_SLICES["base"]
    spot = StoreCatFoodExpert.CABINET_STANDOFF
    for seed in range(2):
        obs, _ = env.reset(seed=seed)
        expert = StoreCatFoodExpert()
        expert.reset(env, seed=seed)
        commands, heights, distances, station = [], [], [], []
        for _ in range(int(19.0 / cv.CONTROL_DT)):
            distances.append(ctx.in_base(ctx.position(CABINET))[0])
            action = expert.act(obs)
            station.append(expert.perturbable)
            obs, _, terminated, _, info = env.step(action)
            assert not terminated
            commands.append(action[base][0])
            heights.append(ctx.pose_in_base(BAG)[0][2])
        commands, heights, distances, station = map(np.array, (commands, heights, distances, station))
        assert info["conditions"]["store"]["lifted_with_both_arms"] and distances[-1] < distances[0] - 0.5
        lifted = heights[1:] > 0.1
        assert np.max(np.diff(commands)[lifted]) <= StoreCatFoodExpert.DRIVE_ACCEL * cv.CONTROL_DT + 1e-9
        carried, far = heights > CARRY_POSITION[1] - 0.02, distances > distances[0] - 0.3
        assert np.any(carried) and np.all(commands[carried & far] > 0.15)
        assert np.any((commands > 0.15) & (heights < CARRY_POSITION[1] - 0.1))  # driving while the pouch comes in
        arrived = station & (np.abs(distances - spot) < 0.012) & (heights < CARRY_POSITION[1] - 0.1)
        assert arrived.sum() > 20  # at the spot with the pouch going down, still under feedback
        np.testing.assert_allclose(commands[arrived], 1.5 * (distances[arrived] - spot), atol=1e-6)
    env.close()


def test_cat_food_expert_carries_the_pouch_over_the_cabinet_front_with_room_to_spare_and_sets_it_down():
    """A policy copying the insertion comes in a few centimetres off the demonstrations' heights: slid in
    3.5 cm above the cabinet floor, a `state` policy 3.4 cm low struck the floor's front edge and tipped
    (run `state_v23`). The expert crosses that edge with the pouch's bottom at least 4 cm above it and
    lowers it only over the floor, and its hands stay clear of the cabinet top until the pouch is over the
    floor. It sets the pouch down before the jaws open: let go 1.4 cm up, it fell at 0.50 m/s, the limit
    of a gentle placement, and policies opening a little higher dropped it (run `state_v39`)."""
    import mujoco

    from astribot_gym import conventions as cv
    from astribot_gym.tasks.store_cat_food import BAG, CABINET, StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=())
    u = env.unwrapped
    m, d, ctx = u.model, u.data, u.ctx
    floor, top, cabinet = m.geom("cabinet_bottom").id, m.geom("cabinet_top").id, m.body(CABINET).id
    bag_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body(BAG).id]
    hands = [m.geom(f"{arm}_hand").id for arm in cv.ARMS]
    half_depth = m.geom_size[m.geom(BAG).id][0]
    fromto = np.zeros(6)
    obs, _ = env.reset(seed=0)
    expert = StoreCatFoodExpert()
    expert.reset(env, seed=0)
    over_edge, hand_room, info = [], [], {"subtasks": {"store": "pending"}}
    held_gap, speed_after = None, 0.0  # the pouch over the cabinet floor as last held; its top speed since
    while info["subtasks"]["store"] == "pending":
        obs, _, terminated, _, info = env.step(expert.act(obs))
        assert not terminated
        if ctx.robot_touching(BAG):
            held_gap = min(mujoco.mj_geomDistance(m, d, g, floor, 0.2, fromto) for g in bag_geoms)
            speed_after = 0.0
        else:
            speed_after = max(speed_after, np.linalg.norm(ctx.samples(BAG, "vel"), axis=1).max())
        centre = ctx.position(BAG)[0] - m.body_pos[cabinet][0]
        if abs(centre) < half_depth and ctx.position(BAG)[2] > 0.2:  # the pouch's bottom spans the edge
            over_edge.append(min(mujoco.mj_geomDistance(m, d, g, floor, 0.2, fromto) for g in bag_geoms))
            hand_room.append(min(mujoco.mj_geomDistance(m, d, g, top, 0.2, fromto) for g in hands))
    env.close()
    assert info["subtasks"]["store"] == "success"
    assert len(over_edge) > 10 and min(over_edge) >= 0.04
    assert min(hand_room) >= 0.02
    assert held_gap < 0.006 and speed_after < 0.35


def _insert_off(error_cm: tuple[float, float, float], **env_kwargs) -> dict:
    """The StoreCatFood expert (seed 1) with both hands' insertion targets displaced by `error_cm`, until
    the pouch is stored or the episode ends; the last info."""
    from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert

    env = gym.make("Astribot/StoreCatFood-v0", cameras=(), **env_kwargs)
    obs, info = env.reset(seed=1)
    expert = StoreCatFoodExpert()
    expert.insert_error = np.array(error_cm) / 100
    expert.reset(env, seed=1)
    terminated = truncated = False
    while not (terminated or truncated) and info.get("subtasks", {}).get("store") != "success":
        obs, _, terminated, truncated, info = env.step(expert.act(obs))
    env.close()
    return info


def test_hands_sent_too_deep_into_the_cabinet_stop_short_of_its_top_and_store_the_pouch():
    """A policy's hands 5 cm deeper than the demonstrations' pressed the forearms into the cabinet top
    (200-280 N) and tipped the robot; the IK keeps the arms 2 cm off the cabinet (`ik_obstacles`)."""
    info = _insert_off((5.0, 0.0, 0.0))
    assert not info["tipped"] and info["subtasks"]["store"] == "success"


@pytest.mark.parametrize("held", [True, pytest.param(False, marks=pytest.mark.slow)])
def test_a_pouch_set_down_too_low_is_not_pressed_into_the_cabinet_floor(held):
    """Hands 5 cm below the demonstrations' set-down pressed the held pouch into the cabinet floor
    (300-400 N) and tipped the robot: with the pouch kept off the cabinet while held (`ik_held`) the robot
    stays on its wheels; without, it tips."""
    info = _insert_off((0.0, 0.0, -5.0), **({} if held else {"ik_held": ()}))
    assert info["tipped"] is not held


def test_door_open_and_closed(cat_food):
    env = cat_food
    closed = P.JointBelow("door", 0.1)
    adr = env.model.jnt_qposadr[env.model.joint("door").id]
    env.data.qpos[adr] = 0.05
    _forward(env)
    assert closed(env.ctx)
    env.data.qpos[adr] = 0.5
    _forward(env)
    assert not closed(env.ctx)


def _hold_toy_in_right_gripper(env) -> None:
    """The toy between the right gripper's pads (fingers closed on it), where the hand is."""
    import mujoco

    m, d = env.model, env.data
    ee = d.site_xpos[env.robot.ee_site_ids["right"]].copy()
    jaw = d.site_xmat[env.robot.ee_site_ids["right"]].reshape(3, 3)[:, 0]
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([jaw, np.cross([0, 0, 1.0], jaw), [0, 0, 1.0]]).ravel())
    _set_free(env, "toy", ee, quat)
    for finger in ("gripper_right_l", "gripper_right_r"):
        d.qpos[m.jnt_qposadr[m.joint(finger).id]] = 0.0475 - 0.0195
    _forward(env)


def test_the_head_camera_sees_the_toy_from_the_first_frame():
    """An image policy must find the toy at reset: the head looks down at the floor ahead
    (`HEAD_AT_RESET`), and the toy changes pixels of the head camera's 64x64 observation (against the
    same scene with the toy moved away behind the robot) at every corner of the toy's and the base's
    ranges; with the `ready` keyframe's head (pitched 0.6 rad) it changes none."""
    import itertools

    import mujoco

    from astribot_gym import conventions as cv
    from astribot_gym.tasks.throw_toy import HEAD_AT_RESET, RANGES

    env = gym.make("Astribot/ThrowToy-v0", cameras=("head",), image_size=64).unwrapped
    m, d = env.model, env.data
    head = env.robot.qpos_adr[cv.DOF_SLICES["head"]]

    def toy_pixels(toy) -> int:
        images = []
        for position in (toy, [-30.0, 0.0, 0.02]):
            _set_free(env, "toy", position)
            mujoco.mj_forward(m, d)
            images.append(env.observe()["pixels"]["head"].astype(int))
        return int((np.abs(images[0] - images[1]).max(axis=-1) > 30).sum())

    with closing(env):
        corners = itertools.product(RANGES["toy_x"], RANGES["toy_y"], RANGES["base_yaw"])
        for toy_x, toy_y, base_yaw in corners:
            env.reset(seed=0)
            np.testing.assert_allclose(d.qpos[head], HEAD_AT_RESET)
            d.qpos[env.robot.qpos_adr[2]] = base_yaw
            assert toy_pixels([toy_x, toy_y, 0.02]) >= 2, (toy_x, toy_y, base_yaw)
            d.qpos[head] = m.key("ready").qpos[head]
            assert toy_pixels([toy_x, toy_y, 0.02]) == 0, (toy_x, toy_y, base_yaw)


@pytest.mark.parametrize("distance, beyond", [(1.9, False), (2.1, True)])
def test_toy_landing_distance(distance, beyond):
    env = gym.make("Astribot/ThrowToy-v0", cameras=()).unwrapped
    env.reset(seed=0)
    ctx = env.ctx
    landing = P.Landing("toy")
    far, near = P.LandedBeyond(landing, 2.0), P.LandedWithin(landing, 2.0)
    _hold_toy_in_right_gripper(env)  # held high above the floor
    assert P.Grasped("toy", ("right",))(ctx)
    assert landing.landing_distance(ctx) is None
    # released in mid air
    _set_free(env, "toy", [1.0, 0.0, 1.0])
    _forward(env)
    assert not far(ctx) and not near(ctx)
    # first floor contact at the given distance from the base
    base = ctx.position("base")
    _set_free(env, "toy", [base[0] + distance, base[1], 0.0195])
    _forward(env)
    assert far(ctx) is beyond and near(ctx) is not beyond
    # later floor contacts do not change the verdict
    _set_free(env, "toy", [base[0] + 5.0, base[1], 0.0195])
    _forward(env)
    assert far(ctx) is beyond


def test_the_toy_expert_throws_with_room_to_spare_and_info_measures_the_landing():
    """The demonstrations' throws land well beyond 2 m (a policy that throws a little weaker still
    succeeds; 2.23-2.96 m over 30 seeds, `ThrowToyExpert`) without lifting a wheel by half the tip
    threshold, and `info["measures"]` reports the distance the verdict was judged on, None until the toy
    lands."""
    for seed in range(3):
        env = gym.make("Astribot/ThrowToy-v0", cameras=())
        obs, info = env.reset(seed=seed)
        assert info["measures"] == {"landing_distance": None}
        expert = env.unwrapped.task.expert()
        expert.reset(env, seed=seed)
        wheel_lift = 0.0
        while True:
            obs, _, terminated, truncated, info = env.step(expert.act(obs))
            wheel_lift = max(wheel_lift, info["wheel_lift"])
            if info["subtasks"]["throw"] == "pending":
                assert info["measures"]["landing_distance"] is None
            if terminated or truncated:
                break
        assert info["is_success"] and info["conditions"]["throw"]["landed_beyond"]
        distance = info["measures"]["landing_distance"]
        assert distance is not None and distance > 2.2, (seed, distance)
        assert wheel_lift < 0.5 * TIP_LIFT, (seed, wheel_lift)
        env.close()


def test_a_toy_landing_at_1_95_m_that_slides_past_2_m_is_a_short_throw():
    """The first floor contact is found at the physics step it happens: a toy that lands at ~1.95 m and
    slides on beyond 2 m within the same 50 ms env step fails the throw."""
    env = gym.make("Astribot/ThrowToy-v0", cameras=()).unwrapped
    env.reset(seed=0)
    ctx = env.ctx
    landing = P.Landing("toy")
    far, near = P.LandedBeyond(landing, 2.0), P.LandedWithin(landing, 2.0)
    _hold_toy_in_right_gripper(env)
    assert P.Grasped("toy", ("right",))(ctx) and landing.landing_distance(ctx) is None  # armed
    # released: 1.5 cm above the floor, 1.70 m out, flying outward at 4 m/s
    base = ctx.position("base")
    _set_free(env, "toy", [base[0] + 1.70, base[1], 0.035])
    dof = env.model.jnt_dofadr[env.model.joint("toy").id]
    env.data.qvel[dof : dof + 3] = [4.0, 0.0, 0.0]
    _forward(env)
    env.actuate(env.hold_action())  # two 50 ms steps: it lands after ~55 ms, then slides and hops on
    env.actuate(env.hold_action())
    distance = landing.landing_distance(ctx)
    assert distance is not None and 1.9 < distance < 2.0
    assert near(ctx) and not far(ctx)
    after = float(np.linalg.norm((ctx.position("toy") - ctx.position("base"))[:2]))
    assert after > 2.0  # judged at the env step, the same throw would have counted as beyond 2 m


def test_sustained_and_dropped(cat_food):
    env = cat_food
    ctx = env.ctx
    held_high = P.Dropped("cat_food", height=0.15)
    assert not held_high(ctx)  # on the floor but never lifted
    sustained = P.Sustained(lambda c: True, 0.5)
    assert not sustained(ctx)
    env.data.time += 0.5
    assert sustained(ctx)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_info_reports_the_conditions_behind_each_verdict(name):
    env = gym.make(f"Astribot/{name}-v0", cameras=()).unwrapped
    _, info = env.reset(seed=0)
    first = env.task.subtasks[0]
    assert set(info["conditions"]) == {first.name}
    assert set(info["conditions"][first.name]) == set(first.conditions) | {"timed_out"}
    _, _, _, _, info = env.step(env.hold_action())
    assert all(isinstance(v, bool) for v in info["conditions"][first.name].values())
    assert info["tipped"] is False and info["min_wheel_load"] > 0
    env.close()


class _History:
    """A constructed physics-rate history (what `TaskContext.samples` returns): `series[(name, kind)]`
    holds one value (or row) per 2 ms physics step."""

    def __init__(self, series):
        self.series = {key: np.asarray(value, float) for key, value in series.items()}
        self.memory: dict = {}

    def sample_times(self):
        return np.arange(len(next(iter(self.series.values())))) * 0.002

    def samples(self, name, kind):
        value = self.series[(name, kind)]
        return value if value.ndim == 2 else value[:, None]


@pytest.mark.parametrize("held, speed, verdict", [
    ([1, 1, 0, 0, 0], [0.1, 0.1, 0.2, 0.1, 0.01], True),     # set down: slow after the release, then at rest
    ([1, 1, 0, 0, 0], [0.1, 0.1, 0.4, 1.2, 1.4], False),     # let go above the shelf: it falls
    ([1, 1, 0, 0, 0], [1.5, 1.5, 1.5, 1.4, 1.3], False),     # tossed: fast at the release
    ([1, 1, 0, 0, 0], [0.1, 0.1, 0.3, 0.2, 0.1], None),      # released, still moving: no verdict yet
    ([0, 0, 0, 0, 0], [0.0, 0.0, 0.0, 0.0, 0.0], None),      # never held: nothing was placed
    ([1, 0, 0, 1, 0, 0], [0.1, 0.8, 0.6, 0.1, 0.1, 0.01], True),  # a fumble, grasped again, set down
])
def test_placement_tells_setting_down_from_dropping_and_tossing(held, speed, verdict):
    placement = P.Placement("cat_food", speed=0.5)
    velocity = np.column_stack([speed, np.zeros(len(speed)), np.zeros(len(speed))])
    signals = _History({("cat_food", "touches_robot"): held, ("cat_food", "vel"): velocity})
    assert placement.verdict(signals) is verdict


def test_store_needs_both_arms_and_fails_a_one_armed_carry(cat_food):
    from astribot_gym.tasks.store_cat_food import store

    env, ctx = cat_food, cat_food.ctx
    _set_free(env, "cat_food", ctx.position("cat_food") + [0.0, 0.0, 0.3])  # up in the air, held by nothing
    _forward(env)
    assert not store["lifted_with_both_arms"](ctx) and not store["carried_with_one_arm"](ctx)
    _set_free(env, "cat_food", ctx.ee_position("left"))  # in the left gripper only, 1 m up
    _forward(env)
    assert {env.model.geom(g).name for g in ctx.geoms_touching("cat_food")} <= {
        f"left_{part}_{side}" for part in ("pad", "finger") for side in "lr"}
    assert P.HandsOn("cat_food", ("left",))(ctx) and not P.HandsOn("cat_food", ("left", "right"))(ctx)
    assert store["carried_with_one_arm"](ctx)
    assert not store["lifted_with_both_arms"](ctx)


# ------------------------------------------------------------------------------------ OrganizeShoes
@pytest.fixture
def shoes():
    with closing(_scene("OrganizeShoes")) as env:
        yield env


def _hold(env, body: str, arm: str, point, axes, half_width: float, offset: float = 0.0) -> None:
    """`body` between `arm`'s finger pads, closed to `half_width` (m): its point `point` (its frame) at
    the grasp point, shifted `offset` (m) along the jaws, and its axes the gripper frame's `axes`
    (columns of the rotation from the gripper frame to the body's)."""
    import mujoco

    m, d = env.model, env.data
    site = env.robot.ee_site_ids[arm]
    rotation = d.site_xmat[site].reshape(3, 3) @ np.asarray(axes, float)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    jaw = d.site_xmat[site].reshape(3, 3)[:, 0]
    _set_free(env, body, d.site_xpos[site] + offset * jaw - rotation @ np.asarray(point, float), quat)
    for finger in (f"gripper_{arm}_l", f"gripper_{arm}_r"):
        d.qpos[m.jnt_qposadr[m.joint(finger).id]] = 0.0475 - half_width + 0.0005
    _forward(env)


#: A top-down grasp: the body's x axis along the jaws, its z axis up (against the approach).
ALONG_JAWS = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]


def _hold_shoe(env, shoe: str, arm: str, wall_offset: float = 0.0) -> None:
    """`shoe` hanging from `arm`'s gripper by its heel counter (`wall_offset` (m) along the jaws from
    the pinch point), the fingers closed on the 8 mm wall."""
    from astribot_gym.tasks.organize_shoes import HEEL, HEEL_TOP

    _hold(env, shoe, arm, HEEL + [0.0, 0.0, HEEL_TOP - HEEL[2] - 0.03], ALONG_JAWS, 0.004, wall_offset)


def _on_shelf(env, shoe: str, shelf: str = "shelf_high", x: float = 0.16, y: float = 0.15,
              yaw: float = 0.0, roll: float = 0.0) -> None:
    """`shoe` standing on `shelf` at (x, y) in the rack's frame, turned `yaw` from the rack's depth
    axis and rolled `roll` about its own long axis."""
    from scipy.spatial.transform import Rotation

    board = env.model.geom(shelf)
    rack_p, rack_r = env.ctx.position("rack"), env.ctx.rotation("rack")
    rotation = rack_r @ Rotation.from_euler("zx", [yaw, roll]).as_matrix()
    height = 0.012 if roll == 0.0 else 0.05
    position = rack_p + rack_r @ [x, y, board.pos[2] + board.size[2] + height + 0.001]
    _set_free(env, shoe, position, Rotation.from_matrix(rotation).as_quat(scalar_first=True))
    _forward(env)


def test_shoes_picked_up_one_in_each_hand_and_no_other_way(shoes):
    from astribot_gym.tasks.organize_shoes import SUBTASKS, pick_up

    env, ctx = shoes, shoes.ctx
    lifted = lambda: all(pick_up[f"{s}_lifted"](ctx) for s in ("shoe_left", "shoe_right"))  # noqa: E731
    _hold_shoe(env, "shoe_left", "left")
    assert P.Grasped("shoe_left", ("left",))(ctx) and not pick_up["one_in_each_hand"](ctx)  # the other on the carpet
    _hold_shoe(env, "shoe_right", "left", wall_offset=0.0085)  # both heels in the left hand
    assert lifted() and not pick_up["one_in_each_hand"](ctx)
    _hold_shoe(env, "shoe_right", "right")
    assert lifted() and pick_up["one_in_each_hand"](ctx)
    _hold_shoe(env, "shoe_left", "right")  # either shoe in either hand
    _hold_shoe(env, "shoe_right", "left")
    assert pick_up["one_in_each_hand"](ctx)
    assert not SUBTASKS[0].success(ctx)  # held for 0.3 s first
    env.data.time += 0.3
    assert SUBTASKS[0].success(ctx) and not SUBTASKS[0].failure(ctx)
    _set_free(env, "shoe_left", [1.0, 0.0, 0.012])  # then let fall to the floor
    _forward(env)
    assert pick_up["shoe_left_dropped"](ctx) and SUBTASKS[0].failure(ctx)


@pytest.mark.parametrize("pose, on_shelf, upright, aligned", [
    (dict(), True, True, True),                                   # on the top shelf, pointing in
    (dict(shelf="shelf_low", y=-0.15), True, True, True),         # on the bottom shelf
    (dict(yaw=np.pi), True, True, True),                          # pointing out: still neat
    (dict(yaw=0.25), True, True, True),                           # within 20 deg
    (dict(yaw=np.pi / 2), True, True, False),                     # across the shelf
    (dict(roll=np.pi / 2), True, False, True),                    # lying on its side
    (dict(x=0.0), False, True, True),                             # hanging over the front edge
    (dict(y=0.4), False, True, True),                             # off the side
])
def test_a_placed_shoe_stands_upright_and_aligned_on_a_shelf(shoes, pose, on_shelf, upright, aligned):
    from astribot_gym.tasks.organize_shoes import place

    _on_shelf(shoes, "shoe_left", **pose)
    ctx = shoes.ctx
    assert (place["shoe_left_on_shelf"](ctx), place["shoe_left_upright"](ctx), place["shoe_left_aligned"](ctx)) == (
        on_shelf, upright, aligned)


def test_shoes_set_down_on_the_rack_pass_and_one_let_fall_onto_it_fails(shoes):
    from astribot_gym.tasks.organize_shoes import SUBTASKS, place

    env, ctx = shoes, shoes.ctx
    _hold_shoe(env, "shoe_left", "left")
    _hold_shoe(env, "shoe_right", "right")
    assert not SUBTASKS[1].failure(ctx) and not SUBTASKS[1].success(ctx)
    env.data.time += 0.002  # both set down at rest, side by side
    _on_shelf(env, "shoe_left", y=0.15)
    _on_shelf(env, "shoe_right", y=-0.15)
    assert all(place[f"{s}_{flag}"](ctx) for s in ("shoe_left", "shoe_right")
               for flag in ("on_shelf", "upright", "aligned", "released", "resting", "placed_gently"))
    assert not SUBTASKS[1].success(ctx)  # for 0.5 s first
    env.data.time += 0.5
    assert SUBTASKS[1].success(ctx) and not SUBTASKS[1].failure(ctx)

    env.data.time += 0.002  # picked up again
    _hold_shoe(env, "shoe_left", "left")
    assert not place["shoe_left_placed_gently"](ctx)
    env.data.time += 0.002  # one physics step later: released just above the shelf, falling at 1.4 m/s
    _on_shelf(env, "shoe_left")
    dof = env.model.jnt_dofadr[env.model.joint("shoe_left").id]
    env.data.qvel[dof + 2] = -1.4  # (let go 10 cm higher)
    _forward(env)
    assert place["shoe_left_dropped_or_tossed"](ctx) and SUBTASKS[1].failure(ctx)
    assert not place["shoe_left_placed_gently"](ctx)


# --------------------------------------------------------------------------------------- PickUpToys
class _Contacts:
    """A constructed sequence of contact states of one toy: which pads hold it, its height, whether it
    touches the floor (what the hand-over predicates read from `TaskContext`)."""

    def __init__(self):
        self.memory: dict = {}
        self.time = 0.0
        self.pads = {"left": 0, "right": 0}
        self.z, self.floor = 0.018, False

    def __call__(self, left: int, right: int, z: float, floor: bool = False) -> "_Contacts":
        self.time += 0.05
        self.pads, self.z, self.floor = {"left": left, "right": right}, z, floor
        return self

    def pads_touching(self, body, arm):
        return self.pads[arm]

    def position(self, body):
        return np.array([0.5, 0.0, self.z])

    def sample_times(self):
        return np.array([self.time])

    def samples(self, body, kind):
        values = {"touches_robot": [float(any(self.pads.values()))], "touches_floor": [float(self.floor)],
                  "pos": list(self.position(body))}
        return np.array([values[kind]])


@pytest.mark.parametrize("sequence, handed_over, dropped", [
    # (left pads, right pads, height, on the floor) per step
    ([(2, 0, 0.3), (2, 2, 0.3), (0, 2, 0.3)], True, False),                    # a hand-over in the air
    ([(2, 0, 0.3), (2, 1, 0.3), (0, 2, 0.3)], False, False),                   # the right never held it with the left
    ([(2, 0, 0.3), (0, 0, 0.02, True), (2, 2, 0.02, True), (0, 2, 0.3)], False, True),  # set down for it: touched the floor
    ([(0, 2, 0.3), (2, 2, 0.3), (0, 2, 0.3)], False, False),                   # from the right hand to the right hand
    ([(2, 0, 0.3), (0, 0, 0.3), (0, 2, 0.3)], False, False),                   # tossed across, never held by both
])
def test_a_hand_over_is_left_alone_then_both_then_right_alone_off_the_floor(sequence, handed_over, dropped):
    from astribot_gym.tasks.pick_up_toys import SUBTASKS

    conditions = SUBTASKS[2].conditions
    ctx = _Contacts()
    for state in sequence:
        ctx(*state)
        flags = {name: conditions[name](ctx) for name in ("bone_handed_over", "bone_dropped")}
    assert flags == {"bone_handed_over": handed_over, "bone_dropped": dropped}


@pytest.fixture
def toys():
    with closing(_scene("PickUpToys")) as env:
        yield env


def _carry_then_let_go(env, toy: str, arm: str, where, velocity) -> None:
    """`toy` carried in `arm`'s gripper for 0.1 s, then free at `where` (world) moving at `velocity`."""
    from astribot_gym.tasks.pick_up_toys import SUBTASKS

    point, axes = {"teddy": ([-0.01, 0.0, 0.0], [[0, 1, 0], [1, 0, 0], [0, 0, -1]]),
                   "bone": ([0.0, 0.055, 0.0], ALONG_JAWS)}[toy]
    half_width = {"teddy": 0.03, "bone": 0.018}[toy]
    for _ in range(3):
        _hold(env, toy, arm, point, axes, half_width)
        for subtask in SUBTASKS:
            for flag in subtask.conditions.values():
                flag(env.ctx)
        env.data.time += 0.05
    _set_free(env, toy, where)
    dof = env.model.jnt_dofadr[env.model.joint(toy).id]
    env.data.qvel[dof : dof + 3] = velocity
    _forward(env)


@pytest.mark.parametrize("where, velocity, over_bin, elsewhere", [
    ([0.0, 0.0, 0.26], [0.0, 0.0, -0.2], True, False),    # let go just above the rim
    ([0.0, 0.0, 0.1], [0.0, 0.0, 0.0], True, False),      # set down inside
    ([-0.5, 0.0, 0.3], [0.0, 0.0, 0.0], False, True),     # let go short of the bin
    ([-0.3, 0.0, 0.3], [1.5, 0.0, 1.0], False, True),     # thrown in from in front of it
    ([0.0, 0.0, 0.3], [0.0, 0.0, -1.5], False, True),     # let fall from high above the opening
])
def test_a_toy_goes_into_the_bin_only_let_go_over_it_slowly(toys, where, velocity, over_bin, elsewhere):
    from astribot_gym.tasks.pick_up_toys import SUBTASKS

    env, ctx = toys, toys.ctx
    bin_centre = ctx.position("bin")
    _carry_then_let_go(env, "teddy", "right", bin_centre + where, velocity)
    flags = SUBTASKS[0].conditions
    assert flags["teddy_picked_with_right"](ctx) and not flags["teddy_in_left_hand"](ctx)
    assert (flags["teddy_let_go_over_bin"](ctx), flags["teddy_thrown_or_let_go_elsewhere"](ctx)) == (over_bin, elsewhere)
    assert SUBTASKS[0].failure(ctx) is elsewhere


def test_a_toy_picked_with_the_wrong_hand_or_binned_without_a_hand_over_fails(toys):
    from astribot_gym.tasks.pick_up_toys import SUBTASKS

    env, ctx = toys, toys.ctx
    _carry_then_let_go(env, "teddy", "left", ctx.position("bin") + [0.0, 0.0, 0.1], [0.0, 0.0, 0.0])
    assert SUBTASKS[0].conditions["teddy_in_left_hand"](ctx) and SUBTASKS[0].failure(ctx)
    # the bone carried to the bin in the left hand alone and set down inside: no hand-over
    _carry_then_let_go(env, "bone", "left", ctx.position("bin") + [0.0, 0.0, 0.06], [0.0, 0.0, 0.0])
    flags = SUBTASKS[2].conditions
    assert flags["bone_in_bin"](ctx) and flags["bone_let_go_over_bin"](ctx) and not flags["bone_handed_over"](ctx)
    assert flags["bone_binned_without_hand_over"](ctx) and SUBTASKS[2].failure(ctx)


# ---------------------------------------------------------------------------------------- ThrowTrash
@pytest.fixture
def trash():
    with closing(_scene("ThrowTrash")) as env:
        yield env


def _push(env, seconds: float, lid: float = 0.0, button: float = 0.0) -> dict:
    """Step the held robot `seconds` with a force `lid` (N, down +) on the lid's front edge and `button`
    (N, inward +) on the button; returns the last info."""
    m, d = env.model, env.data
    lid_id, button_id = m.body("lid").id, m.body("button").id
    info = {}
    for _ in range(round(seconds / 0.05)):
        d.xfrc_applied[:] = 0.0
        front = d.xpos[lid_id] + d.xmat[lid_id].reshape(3, 3) @ [-0.3, 0.0, 0.012]
        force = np.array([0.0, 0.0, -lid])
        d.xfrc_applied[lid_id, :3] = force
        d.xfrc_applied[lid_id, 3:] = np.cross(front - d.xipos[lid_id], force)
        d.xfrc_applied[button_id, :3] = button * d.xmat[m.body("bin").id].reshape(3, 3)[:, 0]
        *_, info = env.step(env.hold_action())
    d.xfrc_applied[:] = 0.0
    return info


def test_the_lid_opens_only_by_its_button_and_clicks_shut(trash):
    from astribot_gym.tasks.throw_trash import BUTTON_OUT, OPEN, SHUT

    env, ctx = trash, trash.ctx
    info = _push(env, 0.5, lid=-20.0)  # pulled up hard: the latch holds
    assert ctx.joint("lid") < SHUT and info["subtasks"]["press_open"] == "pending"
    info = _push(env, 0.5, button=2.0)  # a light touch does not press it far enough
    assert ctx.joint("lid") < SHUT
    info = _push(env, 0.6, button=6.0)
    assert ctx.joint("lid") > OPEN and info["subtasks"]["press_open"] == "success"
    assert info["conditions"]["press_open"]["opened_by_button"]
    _push(env, 1.0)
    assert ctx.joint("lid") > 1.05 and ctx.joint("button") < BUTTON_OUT  # sprung open; the button back out
    _push(env, 1.5, lid=3.0)  # too light to push the button in over the ramp: not shut
    assert ctx.joint("lid") > SHUT
    _push(env, 1.5, lid=8.0)
    _push(env, 1.0)  # let go: it stays shut, latched
    assert ctx.joint("lid") < SHUT and ctx.joint("button") < BUTTON_OUT


def test_a_lid_knocked_open_past_its_latch_fails(trash):
    env = trash
    env.data.qpos[env.model.jnt_qposadr[env.model.joint("lid").id]] = 0.3  # forced up, the button never pressed
    _forward(env)
    *_, terminated, _, info = env.step(env.hold_action())
    assert terminated and info["subtasks"]["press_open"] == "failed"
    assert info["conditions"]["press_open"]["forced_open"] and not info["conditions"]["press_open"]["opened_by_button"]


@pytest.mark.parametrize("lid, button, verdict", [
    ([0.005, 0.005, 0.03, 0.3], [0.0, 0.012, 0.013, 0.01], True),     # pressed, then the lid swings up
    ([0.005, 0.005, 0.03, 0.3], [0.0, 0.0, 0.0, 0.0], False),         # forced up, the button out
    ([0.005, 0.03, 0.3], [0.0, 0.004, 0.01], False),                  # half pressed as it is pried up
    ([0.3, 0.5, 0.8], [0.012, 0.012, 0.012], None),                   # never seen shut
    ([0.005, 0.3, 0.005], [0.012, 0.012, 0.0], None),                 # opened, then shut again
    ([0.005, 0.3, 0.005, 0.3], [0.0, 0.0, 0.0, 0.012], True),         # forced, shut, then opened properly
])
def test_latch_opening_tells_a_pressed_release_from_a_forced_lid(lid, button, verdict):
    latch = P.LatchOpening("lid", shut=0.02, release="button", released=0.008)
    assert latch.verdict(_History({("lid", "qpos"): lid, ("button", "qpos"): button})) is verdict


@pytest.mark.parametrize("lid, button, latched", [
    (0.005, -0.001, True),   # shut, the tooth over the lip
    (0.0, 0.011, False),     # held down with the button pressed in: it springs open when let go
    (0.05, -0.001, False),   # resting on the tooth's ramp
])
def test_latched_needs_the_lid_shut_and_the_button_out(trash, lid, button, latched):
    from astribot_gym.tasks.throw_trash import close

    env = trash
    for joint, value in (("lid", lid), ("button", button)):
        env.data.qpos[env.model.jnt_qposadr[env.model.joint(joint).id]] = value
    _forward(env)
    assert close["latched"](env.ctx) is latched


def test_a_cup_in_the_bin_counts_and_one_bounced_out_fails(trash):
    from astribot_gym.tasks.throw_trash import SUBTASKS, throw

    env, ctx = trash, trash.ctx
    bin_frame = ctx.position("bin"), ctx.rotation("bin")
    at = lambda x, y, z: bin_frame[0] + bin_frame[1] @ [x, y, z]  # noqa: E731
    _set_free(env, "cup", at(0.16, 0.0, 0.075))  # standing on the bin's floor
    _forward(env)
    assert throw["inside"](ctx) and throw["released"](ctx) and throw["resting"](ctx) and not SUBTASKS[1].failure(ctx)
    _set_free(env, "cup", at(0.16, 0.0, 0.57))  # on the rim's level: sticking out of the top
    _forward(env)
    assert not throw["inside"](ctx)
    dof = env.model.jnt_dofadr[env.model.joint("cup").id]
    _set_free(env, "cup", at(0.16, 0.0, 0.2))
    env.data.qvel[dof : dof + 3] = [0.0, 0.0, 1.5]  # bouncing up inside: not at rest
    _forward(env)
    assert throw["inside"](ctx) and not throw["resting"](ctx)
    _set_free(env, "cup", at(-0.2, 0.0, 0.03), quat=(0.7071068, 0.7071068, 0.0, 0.0))  # out, on the floor
    _forward(env)
    assert throw["cup_on_floor"](ctx) and SUBTASKS[1].failure(ctx)


# -------------------------------------------------------------------------------------- DeliverDrink
@pytest.fixture
def drink():
    with closing(_scene("DeliverDrink")) as env:
        yield env


def _turn(env, seconds: float, door: float = 0.0, handle: float = 0.0) -> dict:
    """Step the held robot `seconds` with a torque `door` (N m, opening +) on the door's hinge and
    `handle` (N m, pressing the lever down +) on the handle's; returns the last info."""
    m, d = env.model, env.data
    info = {}
    for _ in range(round(seconds / 0.05)):
        d.qfrc_applied[:] = 0.0
        d.qfrc_applied[m.jnt_dofadr[m.joint("door").id]] = door
        d.qfrc_applied[m.jnt_dofadr[m.joint("handle").id]] = handle
        *_, info = env.step(env.hold_action())
    d.qfrc_applied[:] = 0.0
    return info


def test_the_door_opens_only_by_its_handle(drink):
    from astribot_gym.tasks.deliver_drink import OPEN, PRESSED, SHUT

    env, ctx = drink, drink.ctx
    info = _turn(env, 1.0, door=40.0)  # shoved hard at the lever's radius (~50 N): the latch holds
    assert ctx.joint("door") < SHUT and info["subtasks"]["open_door"] == "pending"
    _turn(env, 0.5, handle=0.4)  # the lever half pressed, then shoved: still latched
    _turn(env, 1.0, door=40.0, handle=0.4)
    assert ctx.joint("handle") < PRESSED and ctx.joint("door") < SHUT
    _turn(env, 0.5, handle=1.0)  # pressed down: the tongue clears the keeper
    assert ctx.joint("handle") > PRESSED
    info = _turn(env, 1.5, door=10.0, handle=1.0)
    assert ctx.joint("door") > OPEN and info["subtasks"]["open_door"] == "success"
    assert info["conditions"]["open_door"]["opened_by_handle"]
    _turn(env, 0.5)
    assert ctx.joint("handle") < 0.05  # the lever sprung back up


def test_a_door_pushed_past_its_latch_fails(drink):
    env = drink
    env.data.qpos[env.model.jnt_qposadr[env.model.joint("door").id]] = 0.3  # forced open, the lever never pressed
    _forward(env)
    *_, terminated, _, info = env.step(env.hold_action())
    assert terminated and info["subtasks"]["open_door"] == "failed"
    assert info["conditions"]["open_door"]["forced_open"] and not info["conditions"]["open_door"]["opened_by_handle"]


def test_a_drink_stands_on_the_desk_in_the_far_room_and_a_spilled_one_fails(drink):
    from astribot_gym.tasks.deliver_drink import SUBTASKS, placing

    env, ctx = drink, drink.ctx
    desk, wall = ctx.position("desk"), ctx.position("wall")
    assert not placing["in_room"](ctx)  # at the start, in front of the wall
    env.data.qpos[env.robot.qpos_adr[:2]] = wall[:2] + [0.5, 0.1]  # through the doorway, 20 cm past the wall
    _set_free(env, "drink", desk + [0.0, 0.0, 0.81])  # standing on the desk
    _forward(env)
    assert all(placing[k](ctx) for k in ("in_room", "on_desk", "upright", "released", "resting"))
    assert not SUBTASKS[1].failure(ctx)
    env.data.qpos[env.robot.qpos_adr[:2]] = wall[:2] + [0.2, 0.1]  # the base's back still in the doorway
    _forward(env)
    assert not placing["in_room"](ctx)
    tilt = 0.3
    _set_free(env, "drink", desk + [0.0, 0.0, 0.82], quat=(np.cos(tilt / 2), np.sin(tilt / 2), 0.0, 0.0))
    _forward(env)
    assert placing["on_desk"](ctx) and not placing["upright"](ctx) and not placing["spilled"](ctx)
    _set_free(env, "drink", desk + [0.0, 0.0, 0.782], quat=(0.7071068, 0.7071068, 0.0, 0.0))  # lying on the desk
    _forward(env)
    assert placing["spilled"](ctx) and SUBTASKS[1].failure(ctx)
    _set_free(env, "drink", desk + [-0.6, 0.0, 0.06])  # upright, but on the floor
    _forward(env)
    assert placing["drink_on_floor"](ctx) and not placing["on_desk"](ctx) and SUBTASKS[1].failure(ctx)
