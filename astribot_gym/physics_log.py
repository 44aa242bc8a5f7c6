"""Every physics step's sensor readings since the last evaluation: events are judged at physics rate."""

from __future__ import annotations

import mujoco
import numpy as np


class PhysicsLog:
    """The model's sensor values (`sensordata`) at every physics step, from the last `clear` on.

    `mj_step` computes the sensors of the state it starts from, so after each step `step` stores the
    readings of the state at `data.time - timestep`: every physics state is recorded exactly once.
    Costs a copy of `nsensordata` floats per 2 ms step (`step` is the env's stepping loop), so a task's
    events (first contact, release, landing point) can be found at the physics step they happened,
    while verdicts are reported at the 20 Hz env step.

    The env clears the log after each evaluation; if nobody evaluates, only the last `capacity`
    steps are kept.
    """

    def __init__(self, model: mujoco.MjModel, capacity: int = 5000):
        if capacity < 2:
            raise ValueError(f"capacity must be at least 2 steps, got {capacity}")
        self.model = model
        self.capacity = capacity
        self._dt = float(model.opt.timestep)
        self._values = np.zeros((capacity, model.nsensordata))
        self._times = np.zeros(capacity)
        self._count = 0
        self._columns: dict[str, slice] = {}

    def clear(self) -> None:
        self._count = 0

    def step(self, data: mujoco.MjData, physics_steps: int) -> None:
        """`mj_step` `physics_steps` times, recording the sensors of every step (the env's stepping loop)."""
        while physics_steps > 0:
            n = min(physics_steps, self.capacity // 2)
            if self._count + n > self.capacity:  # nobody is reading: keep the newer half
                keep = self.capacity // 2
                self._values[:keep] = self._values[self._count - keep : self._count]
                self._times[:keep] = self._times[self._count - keep : self._count]
                self._count = keep
            self._step(data, n)
            physics_steps -= n

    def _step(self, data: mujoco.MjData, physics_steps: int) -> None:
        model, values, times, sensordata, dt = self.model, self._values, self._times, data.sensordata, self._dt
        count = self._count
        for _ in range(physics_steps):
            mujoco.mj_step(model, data)
            values[count] = sensordata
            times[count] = data.time - dt
            count += 1
        self._count = count

    def __len__(self) -> int:
        return self._count

    @property
    def times(self) -> np.ndarray:
        """(k,) simulation time of each recorded state."""
        return self._times[: self._count]

    def sensor(self, name: str) -> np.ndarray:
        """(k, dim) readings of sensor `name` at each recorded step."""
        columns = self._columns.get(name)
        if columns is None:
            sensor = self.model.sensor(name)
            columns = self._columns[name] = slice(int(sensor.adr[0]), int(sensor.adr[0] + sensor.dim[0]))
        return self._values[: self._count, columns]
