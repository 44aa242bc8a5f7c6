"""What the server needs to know about each input device (one entry per device).

The browser client turns every device into the same message (`messages`); a device's entry here sets how
its hand motion is scaled onto the end effectors and how much stick travel is ignored as drift. Adding a
device: its input file in `web/` (`input_<name>.js`) and one entry here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class DeviceProfile:
    """motion_scale: end-effector motion per unit of hand motion; deadzone: stick magnitude read as 0."""

    motion_scale: float = 1.0
    deadzone: float = 0.1


DEVICES: dict[str, DeviceProfile] = {
    "webxr": DeviceProfile(motion_scale=1.0, deadzone=0.15),  # a VR headset's two controllers
    "gamepad": DeviceProfile(motion_scale=1.0, deadzone=0.15),  # hand poses integrated from the sticks
    "keyboard": DeviceProfile(motion_scale=1.0, deadzone=0.0),  # hand poses integrated from keys
    "script": DeviceProfile(motion_scale=1.0, deadzone=0.0),  # scripted input (tests, benchmarks)
    "none": DeviceProfile(),  # no input received yet
}


def device_profile(name: str) -> DeviceProfile:
    try:
        return DEVICES[name]
    except KeyError:
        raise ValueError(f"unknown teleoperation device {name!r}; known: {sorted(DEVICES)}") from None
