"""Offscreen camera images and the interactive viewer.

Offscreen rendering picks its OpenGL backend from MUJOCO_GL (egl, osmesa or glfw) and defaults to EGL,
so it works headless even when `mujoco` was imported before `astribot_gym`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import mujoco
import numpy as np


def _gl_context(width: int, height: int):
    backend = os.environ.get("MUJOCO_GL", "egl").strip().lower() or "egl"
    if backend == "egl":
        from mujoco.egl import GLContext
    elif backend == "osmesa":
        from mujoco.osmesa import GLContext
    elif backend == "glfw":
        from mujoco.glfw import GLContext
    else:
        raise ValueError(f"MUJOCO_GL={backend!r}: offscreen rendering supports egl, osmesa or glfw")
    return GLContext(width, height)


class CameraRenderer:
    """RGB images (uint8, H x W x 3, row 0 at the top) of named cameras through one offscreen GL context."""

    def __init__(self, model: mujoco.MjModel, cameras: Sequence[str], height: int, width: int):
        for name in cameras:
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name) < 0:
                known = [model.camera(i).name for i in range(model.ncam)]
                raise ValueError(f"unknown camera {name!r}; the model has {known}")
        if height > model.vis.global_.offheight or width > model.vis.global_.offwidth:
            raise ValueError(
                f"image size {height}x{width} exceeds the model's offscreen buffer "
                f"{model.vis.global_.offheight}x{model.vis.global_.offwidth}"
            )
        self.model = model
        self.cameras = tuple(cameras)
        self._gl = _gl_context(width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._scene = mujoco.MjvScene(model, maxgeom=10_000)
        self._option = mujoco.MjvOption()
        self._viewport = mujoco.MjrRect(0, 0, width, height)
        self._cameras = []
        for name in self.cameras:
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            cam.fixedcamid = model.camera(name).id
            self._cameras.append(cam)
        self._shape = (height, width, 3)

    def render(self, data: mujoco.MjData, overlays: Mapping[str, tuple[str, str]] | None = None
               ) -> dict[str, np.ndarray]:
        """One image per camera; `overlays` maps a camera to two columns of text (lines split by
        newlines) drawn at its top left by MuJoCo's own text overlay."""
        self._gl.make_current()
        images = {}
        for name, cam in zip(self.cameras, self._cameras):
            mujoco.mjv_updateScene(
                self.model, data, self._option, None, cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene
            )
            mujoco.mjr_render(self._viewport, self._scene, self._context)
            if overlays and name in overlays:
                left, right = overlays[name]
                mujoco.mjr_overlay(mujoco.mjtFont.mjFONT_NORMAL, mujoco.mjtGridPos.mjGRID_TOPLEFT,
                                   self._viewport, left, right, self._context)
            pixels = np.empty(self._shape, dtype=np.uint8)
            mujoco.mjr_readPixels(pixels, None, self._viewport, self._context)
            images[name] = np.ascontiguousarray(pixels[::-1])
        return images

    def close(self) -> None:
        if self._gl is not None:
            self._context.free()
            self._gl.free()
            self._gl = None


class Viewer:
    """MuJoCo's passive interactive viewer (needs a display)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise RuntimeError(
                "render_mode='human' opens MuJoCo's viewer and needs a display (DISPLAY is not set); "
                "use render_mode='rgb_array' on a headless machine"
            )
        import mujoco.viewer

        self._handle = mujoco.viewer.launch_passive(model, data)

    def sync(self) -> None:
        if self._handle.is_running():
            self._handle.sync()

    def close(self) -> None:
        self._handle.close()
