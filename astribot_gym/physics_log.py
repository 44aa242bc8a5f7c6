"""Every physics step's sensor readings since the last evaluation: events are judged at physics rate."""

from __future__ import annotations

import mujoco
import numpy as np


class PhysicsLog:
    """The model's sensor values (`sensordata`) at every physics step, from the last `clear` on.

    `mj_step` computes the sensors of the state it starts from, so after each step `record` stores the
    readings of the state at `data.time - timestep`: every physics state is recorded exactly once.
    Costs a copy of `nsensordata` floats per 2 ms step (the env's stepping loop calls it), so a task's
    events (first contact, release, landing point) can be found at the physics step they happened,
    while verdicts are reported at the 20 Hz env step.

    The env clears the log after each evaluation; if nobody evaluates, only the last `capacity`
    steps are kept.
    """

    def __init__(self, model: mujoco.MjModel, capacity: int = 5000):
        self.model = model
        self.capacity = capacity
        self._values = np.zeros((capacity, model.nsensordata))
        self._times = np.zeros(capacity)
        self._count = 0

    def clear(self) -> None:
        self._count = 0

    def record(self, data: mujoco.MjData) -> None:
        """Store the sensors of the step `mj_step` just took."""
        if self._count == self.capacity:  # nobody is reading: keep the newer half
            half = self.capacity // 2
            self._values[:half] = self._values[self.capacity - half :]
            self._times[:half] = self._times[self.capacity - half :]
            self._count = half
        self._values[self._count] = data.sensordata
        self._times[self._count] = data.time - self.model.opt.timestep
        self._count += 1

    def __len__(self) -> int:
        return self._count

    @property
    def times(self) -> np.ndarray:
        """(k,) simulation time of each recorded state."""
        return self._times[: self._count]

    def sensor(self, name: str) -> np.ndarray:
        """(k, dim) readings of sensor `name` at each recorded step."""
        sensor = self.model.sensor(name)
        adr, dim = int(sensor.adr[0]), int(sensor.dim[0])
        return self._values[: self._count, adr : adr + dim]
