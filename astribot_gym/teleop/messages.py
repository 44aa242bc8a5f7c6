"""The one input message every teleoperation device sends (JSON over the WebSocket), parsed and checked.

Message (JSON object; every field optional except `type`):

    {"type": "input", "device": "webxr", "seq": 17, "sent_ms": 1234.5,
     "hands": {"left": {"position": [x, y, z], "quaternion": [w, x, y, z], "grip": true, "trigger": 0.7},
               "right": {...}},
     "sticks": {"left": [x, y], "right": [x, y]},
     "buttons": {"record": false, "discard": false, "save": false, "view": false}}

Poses are in the operator frame, which the client aligns with the robot's base frame: x forward, y left,
z up (metres; unit quaternion w, x, y, z). Only motion relative to the pose at which the grip was pressed
matters (clutching), so the frame's origin is arbitrary. `grip` engages follow mode for that hand,
`trigger` (0 open .. 1 closed) sets its gripper. Sticks are in [-1, 1], x right, y forward / up.
Buttons are levels (held = true); the session acts on their rising edges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from astribot_gym.teleop.devices import DEVICES

#: Buttons the session understands: start recording, discard the episode, save it, switch the view.
BUTTONS = ("record", "discard", "save", "view")
HANDS = ("left", "right")


@dataclass(frozen=True)
class HandInput:
    """One hand controller: pose in the operator frame, grip (follow mode) and trigger (gripper)."""

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    quaternion: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    grip: bool = False
    trigger: float = 0.0


@dataclass(frozen=True)
class TeleopInput:
    """One input message (see the module docstring)."""

    device: str = "none"
    seq: int = 0
    sent_ms: float = 0.0
    hands: dict[str, HandInput] = field(default_factory=lambda: {h: HandInput() for h in HANDS})
    sticks: dict[str, np.ndarray] = field(default_factory=lambda: {h: np.zeros(2) for h in HANDS})
    buttons: dict[str, bool] = field(default_factory=lambda: {b: False for b in BUTTONS})


def _vector(value: object, size: int, name: str) -> np.ndarray:
    try:
        out = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of {size} numbers, got {value!r}") from None
    if out.shape != (size,) or not np.isfinite(out).all():
        raise ValueError(f"{name} must be a list of {size} finite numbers, got {value!r}")
    return out


def _hand(value: object, name: str) -> HandInput:
    if not isinstance(value, dict):
        raise ValueError(f"{name} must be an object, got {value!r}")
    unknown = set(value) - {"position", "quaternion", "grip", "trigger"}
    if unknown:
        raise ValueError(f"{name} has unknown fields {sorted(unknown)}")
    quaternion = _vector(value.get("quaternion", [1.0, 0.0, 0.0, 0.0]), 4, f"{name}.quaternion")
    norm = np.linalg.norm(quaternion)
    if not math.isclose(norm, 1.0, abs_tol=1e-3):
        raise ValueError(f"{name}.quaternion must be a unit quaternion, norm {norm:.4f}")
    trigger = value.get("trigger", 0.0)
    if not isinstance(trigger, (int, float)) or isinstance(trigger, bool) or not 0.0 <= trigger <= 1.0:
        raise ValueError(f"{name}.trigger must be a number in [0, 1], got {trigger!r}")
    grip = value.get("grip", False)
    if not isinstance(grip, bool):
        raise ValueError(f"{name}.grip must be true or false, got {grip!r}")
    return HandInput(_vector(value.get("position", [0.0, 0.0, 0.0]), 3, f"{name}.position"),
                     quaternion / norm, grip, float(trigger))


def parse_input(message: object) -> TeleopInput:
    """A `TeleopInput` from a decoded JSON message; ValueError naming the offending field."""
    if not isinstance(message, dict) or message.get("type") != "input":
        raise ValueError('an input message must be a JSON object with "type": "input"')
    unknown = set(message) - {"type", "device", "seq", "sent_ms", "hands", "sticks", "buttons"}
    if unknown:
        raise ValueError(f"input message has unknown fields {sorted(unknown)}")
    hands_in = message.get("hands", {})
    sticks_in = message.get("sticks", {})
    buttons_in = message.get("buttons", {})
    for name, value, allowed in (("hands", hands_in, HANDS), ("sticks", sticks_in, HANDS),
                                 ("buttons", buttons_in, BUTTONS)):
        if not isinstance(value, dict) or set(value) - set(allowed):
            raise ValueError(f"{name} must be an object with keys among {list(allowed)}, got {value!r}")
    sticks = {}
    for side in HANDS:
        stick = _vector(sticks_in.get(side, [0.0, 0.0]), 2, f"sticks.{side}")
        if np.abs(stick).max() > 1.0:
            raise ValueError(f"sticks.{side} must lie in [-1, 1], got {stick.tolist()}")
        sticks[side] = stick
    buttons = {}
    for button in BUTTONS:
        pressed = buttons_in.get(button, False)
        if not isinstance(pressed, bool):
            raise ValueError(f"buttons.{button} must be true or false, got {pressed!r}")
        buttons[button] = pressed
    device = message.get("device", "none")
    if device not in DEVICES:
        raise ValueError(f"unknown device {device!r}; known: {sorted(DEVICES)} (teleop/devices.py)")
    seq, sent_ms = message.get("seq", 0), message.get("sent_ms", 0.0)
    if not isinstance(seq, int) or isinstance(seq, bool):
        raise ValueError(f"seq must be an integer, got {seq!r}")
    if not isinstance(sent_ms, (int, float)) or isinstance(sent_ms, bool):
        raise ValueError(f"sent_ms must be a number, got {sent_ms!r}")
    return TeleopInput(
        device=device, seq=seq, sent_ms=float(sent_ms),
        hands={side: _hand(hands_in[side], f"hands.{side}") if side in hands_in else HandInput() for side in HANDS},
        sticks=sticks, buttons=buttons,
    )
