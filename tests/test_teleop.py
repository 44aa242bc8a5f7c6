"""Teleoperation: the mapping on synthetic messages, the WebSocket protocol with a real client, the page in
headless Chromium, and a scripted teleop recording that loads as a LeRobotDataset and replays."""

from __future__ import annotations

import asyncio
import base64
import json
import shutil
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from websockets.asyncio.client import connect

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.teleop import (
    MappingConfig,
    RenderWorker,
    TeleopMapping,
    TeleopRecorder,
    TeleopServer,
    TeleopSession,
    parse_input,
)
from astribot_gym.teleop.mapping import SQUAT_DIRECTION

AT = cv.EE_ACTION_SLICES


def message(right=None, left=None, sticks=None, buttons=None, device="script") -> dict:
    hands = {side: hand for side, hand in (("left", left), ("right", right)) if hand is not None}
    return {"type": "input", "device": device, "hands": hands, "sticks": sticks or {}, "buttons": buttons or {}}


def hand(position=(0.0, 0.0, 0.0), rotation=None, grip=True, trigger=0.0) -> dict:
    q = pin.Quaternion(np.eye(3) if rotation is None else rotation)
    return {"position": list(position), "quaternion": [q.w, q.x, q.y, q.z], "grip": grip, "trigger": trigger}


@pytest.fixture
def mapping_inputs():
    """A hold action and arm targets as the controller would give them."""
    targets = {arm: pm.pose_to_vector(np.array([0.5, 0.2 if arm == "left" else -0.2, 0.9]), np.eye(3))
               for arm in cv.ARMS}
    hold = np.zeros(29)
    for arm in cv.ARMS:
        hold[AT[f"ee_{arm}"]] = targets[arm]
    return hold, targets


@pytest.mark.parametrize("bad, field", [
    ({"type": "pose"}, '"type": "input"'),
    (message(right={"position": [0, 0]}), "hands.right.position"),
    (message(right={"quaternion": [1, 1, 0, 0]}), "unit quaternion"),
    (message(right={"trigger": 2.0}), "hands.right.trigger"),
    (message(sticks={"left": [0, 1.5]}), "sticks.left"),
    (message(buttons={"jump": True}), "buttons"),
    (message(device="wiimote"), "unknown device"),
    ({**message(), "extra": 1}, "unknown fields"),
])
def test_bad_messages_are_rejected_naming_the_field(bad, field):
    with pytest.raises(ValueError, match=field):
        parse_input(bad)


def test_clutching_follows_relative_motion_and_recentres(mapping_inputs):
    hold, targets = mapping_inputs
    mapping = TeleopMapping()
    mapping.reset(np.zeros(4))
    start = np.array([1.0, 2.0, 0.5])  # where the controller happens to be: only motion since the press counts
    a, _ = mapping.action(parse_input(message(right=hand(start))), hold, targets, 0.01)
    np.testing.assert_allclose(a[AT["ee_right"]], targets["right"], atol=1e-12)  # pressing moves nothing
    turn = pin.exp3(np.array([0.0, 0.0, 0.5]))
    a, _ = mapping.action(parse_input(message(right=hand(start + [0.1, -0.05, 0.02], turn))), hold, targets, 0.01)
    position, rotation = pm.vector_to_pose(a[AT["ee_right"]])
    np.testing.assert_allclose(position, [0.6, -0.25, 0.92], atol=1e-12)
    np.testing.assert_allclose(rotation, turn, atol=1e-9)
    np.testing.assert_allclose(a[AT["ee_left"]], targets["left"])  # the other hand holds
    assert mapping.engaged("right") and not mapping.engaged("left")
    # released: the target is the hold action's (the controller keeps the last one); moving does nothing
    moved = {**targets, "right": a[AT["ee_right"]].copy()}
    hold_moved = hold.copy()
    hold_moved[AT["ee_right"]] = moved["right"]
    a, _ = mapping.action(parse_input(message(right=hand(start + [0.5, 0, 0], grip=False))), hold_moved, moved, 0.01)
    np.testing.assert_allclose(a[AT["ee_right"]], moved["right"])
    # gripping again elsewhere re-centres: the target continues from where it was
    a, _ = mapping.action(parse_input(message(right=hand(start + [0.5, 0, 0]))), hold_moved, moved, 0.01)
    np.testing.assert_allclose(a[AT["ee_right"]], moved["right"], atol=1e-12)
    a, _ = mapping.action(parse_input(message(right=hand(start + [0.5, 0, 0.1]))), hold_moved, moved, 0.01)
    np.testing.assert_allclose(pm.vector_to_pose(a[AT["ee_right"]])[0], [0.6, -0.25, 1.02], atol=1e-12)


def test_triggers_sticks_and_buttons(mapping_inputs):
    hold, targets = mapping_inputs
    config = MappingConfig()
    mapping = TeleopMapping(config)
    mapping.reset(np.array([0.6, -1.2, 0.6, 0.0]))  # squatted to level 0.6
    inputs = message(left=hand(grip=False, trigger=1.0), right=hand(grip=False, trigger=0.25),
                     sticks={"left": [0.0, 1.0], "right": [0.0, 1.0]}, buttons={"record": True})
    a, events = mapping.action(parse_input(inputs), hold, targets, 0.1)
    np.testing.assert_allclose(a[AT["gripper"]], [1.0, 0.25])
    np.testing.assert_allclose(a[AT["base"]], [config.max_speed, 0.0, 0.0])
    np.testing.assert_allclose(a[AT["torso"]], -config.squat_rate * 0.1 * SQUAT_DIRECTION)  # forward raises
    assert events == ["record"]
    a, events = mapping.action(parse_input(message(sticks={"left": [1.0, 0.0], "right": [1.0, 0.0]},
                                                   buttons={"record": True})), hold, targets, 0.1)
    np.testing.assert_allclose(a[AT["base"]], [0.0, -config.max_speed, -config.max_yaw_rate])  # right, clockwise
    assert events == []  # still held: no new press
    a, _ = mapping.action(parse_input(message(sticks={"left": [0.1, 0.1]}, device="gamepad")), hold, targets, 0.1)
    np.testing.assert_allclose(a[AT["base"]], 0.0)  # inside the gamepad's dead zone


@pytest.fixture
def server():
    session = TeleopSession("ThrowToy", seed=3)
    renderer = RenderWorker(session.model, view_size=(120, 160), cameras=())
    server = TeleopServer(session, renderer, TeleopRecorder(session, renderer), port=0)
    server.start()
    while renderer.jpeg_count == 0:  # warmed up: the first frame rendered
        time.sleep(0.05)
    yield server
    server.stop()
    session.close()


def test_a_websocket_pose_stream_moves_the_end_effector(server):
    """A real client streams the right controller 10 cm forward over a second with its grip held: the
    right hand follows in the base frame; a bad message gets an error; view and status stream back."""
    u = server.session.u
    start = u.state_vector()[cv.STATE_SLICES["ee_right"]][:3].copy()
    received = {"jpeg": 0, "status": [], "error": []}

    async def client():
        async with connect(f"ws://127.0.0.1:{server.port}/ws") as ws:
            async def read():
                async for m in ws:
                    if isinstance(m, bytes):
                        received["jpeg"] += m[:2] == b"\xff\xd8"  # JPEG start-of-image
                    else:
                        received[json.loads(m)["type"]].append(json.loads(m))
            reader = asyncio.create_task(read())
            await ws.send(json.dumps({"type": "input", "device": "script", "hands": {"right": {"grip": "yes"}}}))
            for i in range(-30, 250):  # gripped at 0 for 0.3 s, 1 s forward, then held there
                x = 0.1 * min(max(i, 0) / 100, 1.0)
                await ws.send(json.dumps(message(right=hand((x, 0.0, 0.0)))))
                await asyncio.sleep(0.01)
            await asyncio.sleep(0.2)
            reader.cancel()

    asyncio.run(client())
    moved = u.state_vector()[cv.STATE_SLICES["ee_right"]][:3] - start
    assert 0.09 < moved[0] < 0.11 and np.abs(moved[1:]).max() < 0.01, moved
    assert received["error"] and "hands.right.grip" in received["error"][0]["message"]
    assert received["jpeg"] > 10
    status = received["status"][-1]
    assert status["task"] == "ThrowToy" and status["engaged"] == {"left": False, "right": True}
    assert status["latency_ms"] is not None and server.error is None


def test_silent_client_lets_the_robot_hold_still(server):
    """Input older than a quarter second is not followed: the base stops driving."""
    async def client():
        async with connect(f"ws://127.0.0.1:{server.port}/ws") as ws:
            for _ in range(30):
                await ws.send(json.dumps(message(sticks={"left": [0.0, 1.0]})))
                await asyncio.sleep(0.01)
    asyncio.run(client())
    u = server.session.u
    assert u.state_vector()[0] > 0.1  # driving forward
    time.sleep(1.0)
    assert abs(u.state_vector()[0]) < 0.02


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def screenshot_when(url: str, ready: str, profile: Path, timeout: float = 60.0) -> bytes:
    """Open `url` in headless Chromium and return a PNG screenshot taken once the JavaScript expression
    `ready` is true (polled over the DevTools protocol): Chromium's own --screenshot shoots at the load
    event, which races the page's WebSocket and its first streamed frame."""
    from websockets.sync.client import connect as connect_sync

    browser = subprocess.Popen([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--window-size=1000,700",
                                "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + timeout
        port_file = profile / "DevToolsActivePort"  # Chromium writes the port it chose here
        while not (port_file.exists() and port_file.read_text().strip()):
            assert time.monotonic() < deadline and browser.poll() is None, "Chromium did not open its DevTools port"
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as response:
            page = next(t for t in json.loads(response.read()) if t["type"] == "page")
        with connect_sync(page["webSocketDebuggerUrl"], max_size=None) as cdp:
            ids = iter(range(1, 1 << 30))

            def call(method: str, **params) -> dict:
                sent = next(ids)
                cdp.send(json.dumps({"id": sent, "method": method, "params": params}))
                while (reply := json.loads(cdp.recv(timeout=30))).get("id") != sent:
                    pass  # an event, not our reply
                assert "error" not in reply, reply
                return reply["result"]

            call("Page.navigate", url=url)
            while not call("Runtime.evaluate", expression=ready, returnByValue=True)["result"].get("value"):
                assert time.monotonic() < deadline, f"the page never became ready: {ready}"
                time.sleep(0.1)
            return base64.b64decode(call("Page.captureScreenshot", format="png")["data"])
    finally:
        browser.terminate()
        browser.wait(timeout=30)


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (Debian: apt-get install chromium; "
                    ".ci/run installs it)")
def test_the_page_loads_and_connects_in_headless_chromium(server, tmp_path):
    """The client page, with its scripted input source, connects, streams input that the control
    loop uses, and shows the streamed view: once the view holds a decoded frame and the status table is
    filled in, the screenshot's view area holds the rendered scene (the floor's grey, not the black of an
    empty image element) and the status panel its text."""
    import av

    ready = ("document.getElementById('view').complete && document.getElementById('view').naturalWidth > 0"
             " && document.getElementById('status').rows.length > 0")
    shot = tmp_path / "page.png"
    shot.write_bytes(screenshot_when(f"http://127.0.0.1:{server.port}/?source=script", ready, tmp_path / "profile"))
    # it streamed input, and the input reached the control loop (checked afterwards: by now the page is
    # closed and its input stale, so the hands are released again). The loop takes the latest message at
    # each tick, so on a loaded machine fewer ticks than messages see a new one
    assert server.messages >= 2 and len(server.timings) > 0
    image = next(av.open(str(shot)).decode(video=0)).to_ndarray(format="rgb24").astype(float)
    view = image[60:480, 40:620]  # inside the 640x480 view at the page's top left
    assert view.mean() > 60 and view.std() > 3, (view.mean(), view.std())
    panel = image[500:700, 0:300]  # the status table: light text on the dark page
    assert (panel > 200).mean() > 0.005


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (Debian: apt-get install chromium; "
                    ".ci/run installs it)")
def test_webxr_poses_become_operator_frame_poses(tmp_path):
    """The WebXR source's conversion, run in Chromium: WebXR's frame (x right, y up, -z forward) to the
    operator frame (x forward, y left, z up), p' = A p and R' = A R A^T."""
    from astribot_gym.teleop.server import WEB

    rng = np.random.default_rng(0)
    poses = [(rng.normal(size=3), pin.Quaternion(pin.exp3(rng.normal(size=3)))) for _ in range(5)]
    calls = ",".join(f"toOperator({{x: {p[0]}, y: {p[1]}, z: {p[2]}}}, {{w: {q.w}, x: {q.x}, y: {q.y}, z: {q.z}}})"
                     for p, q in poses)
    page = tmp_path / "convert.html"
    page.write_text(f"""<!doctype html><body><script src="{(WEB / 'input_webxr.js').as_uri()}"></script><script>
      const toOperator = window.teleopSources.webxr.toOperator;
      document.body.textContent = JSON.stringify([{calls}]);</script></body>""")
    dom = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                          "--dump-dom", page.as_uri()], check=True, capture_output=True, text=True, timeout=120).stdout
    converted = json.loads(dom[dom.index("<body>") + 6: dom.index("</body>")])
    A = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    for (p, q), out in zip(poses, converted):
        np.testing.assert_allclose(out["position"], A @ p, atol=1e-12)
        w, x, y, z = out["quaternion"]
        np.testing.assert_allclose(pin.Quaternion(w, x, y, z).toRotationMatrix(), A @ q.toRotationMatrix() @ A.T,
                                   atol=1e-12)


def test_scripted_teleop_recording_loads_and_replays(tmp_path):
    """`astribot-teleop --record`'s pieces on a scripted input stream: Record, 0.6 s of the right hand
    moving forward, Save; the dataset loads, `astribot-replay` runs it, and its recorded actions replayed
    at 20 Hz follow the recorded states (the 100 Hz ticks' path between frames is not replayed)."""
    from conftest import require

    require("lerobot_policy_duocore")
    import gymnasium as gym
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from lerobot_policy_duocore.sim import teleop

    args = teleop.parse_args(["--task", "ThrowToy", "--record", "--root", str(tmp_path / "ds"), "--resolution", "32",
                              "--port", "0"])
    server, writer = teleop.build(args)
    session, recorder = server.session, server.recorder
    recorder.renderer.start()
    session.tick(parse_input(message()))
    recorder.handle("record")
    for i in range(60):
        session.tick(parse_input(message(right=hand((0.05 * i / 60, 0.0, 0.0), trigger=0.5))))
    recorder.handle("save")
    recorder.close()
    writer.close()
    dataset = LeRobotDataset(args.repo_id, root=args.root)
    assert dataset.meta.total_episodes == 1 and dataset.meta.total_frames == 12
    assert int(dataset[0]["episode_seed"]) == args.seed
    assert dataset[0]["observation.images.head"].shape == (3, 32, 32)
    result = subprocess.run([sys.executable, "-m", "lerobot_policy_duocore.sim.replay", "--root", str(args.root),
                             "--repo-id", args.repo_id], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    assert json.loads(Path(args.root, "replay.json").read_text())["episodes"] == 1
    frames = dataset.hf_dataset.with_format("numpy")
    states, actions = np.stack(frames["observation.state"]), np.stack(frames["action"])
    recorded_motion = states[-1, cv.STATE_SLICES["ee_right"]][:3] - states[0, cv.STATE_SLICES["ee_right"]][:3]
    assert recorded_motion[0] > 0.03  # the hand moved forward
    env = gym.make("Astribot/ThrowToy-v0", cameras=(), action_mode="ee")
    obs, _ = env.reset(seed=args.seed)
    np.testing.assert_allclose(obs["agent_pos"], states[0], atol=1e-6)
    for k in range(len(actions) - 1):
        obs, *_ = env.step(actions[k])
        error = obs["agent_pos"][cv.STATE_SLICES["ee_right"]][:3] - states[k + 1, cv.STATE_SLICES["ee_right"]][:3]
        assert np.abs(error).max() < 0.01, (k, error)
    env.close()
    session.close()
