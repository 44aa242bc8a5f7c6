// WebXR immersive VR (a Quest browser, or desktop Chromium's WebXR emulation): the two controllers'
// grip poses, squeeze = follow, trigger = gripper, thumbsticks; A record, B save, X discard, Y view.
// WebXR's frame (x right, y up, -z forward) becomes the operator frame (x forward, y left, z up).
"use strict";
window.teleopSources = window.teleopSources || {};
(() => {
  const idle = () => ({ position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 });
  // operator = A xr, A = [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]
  const toOperatorPosition = (p) => [-p.z, -p.x, p.y];
  // the same change of basis on a rotation: q_op = a * q_xr * a^-1, a = (0.5, 0.5, -0.5, -0.5) (w, x, y, z)
  const a = [0.5, 0.5, -0.5, -0.5];
  const mul = (p, q) => [p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
                         p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
                         p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
                         p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]];
  const toOperatorQuaternion = (o) => mul(mul(a, [o.w, o.x, o.y, o.z]), [a[0], -a[1], -a[2], -a[3]]);
  let latest = { device: "webxr", hands: { left: idle(), right: idle() }, sticks: {}, buttons: {} };
  window.teleopSources.webxr = {
    label: "VR (WebXR)",
    immersive: false,
    help: "Enter VR; hold a controller's grip to follow with that hand, trigger closes the gripper; left stick " +
          "drives, right stick turns and raises/lowers the body; A record, B save, X discard, Y view",
    read() { return latest; },
    // a grip pose of WebXR's frame in the operator frame (exposed for the conversion's test)
    toOperator: (position, orientation) => ({ position: toOperatorPosition(position),
                                              quaternion: toOperatorQuaternion(orientation) }),
    async enter(send) {
      if (!navigator.xr) { alert("WebXR is not available in this browser"); return; }
      const session = await navigator.xr.requestSession("immersive-vr", { requiredFeatures: ["local-floor"] });
      const gl = document.createElement("canvas").getContext("webgl", { xrCompatible: true });
      await session.updateRenderState({ baseLayer: new XRWebGLLayer(session, gl) });
      const space = await session.requestReferenceSpace("local-floor");
      this.immersive = true;
      session.onend = () => { this.immersive = false; };
      const onFrame = (time, frame) => {
        session.requestAnimationFrame(onFrame);
        const message = { device: "webxr", hands: { left: idle(), right: idle() },
                          sticks: { left: [0, 0], right: [0, 0] }, buttons: {} };
        for (const input of session.inputSources) {
          const side = input.handedness;
          if (!(side in message.hands) || !input.gripSpace || !input.gamepad) continue;
          const pose = frame.getPose(input.gripSpace, space);
          const pad = input.gamepad, pressed = (i) => Boolean(pad.buttons[i]?.pressed);
          if (pose) {
            message.hands[side].position = toOperatorPosition(pose.transform.position);
            message.hands[side].quaternion = toOperatorQuaternion(pose.transform.orientation);
          }
          message.hands[side].grip = pressed(1);
          message.hands[side].trigger = pad.buttons[0]?.value ?? 0;
          message.sticks[side] = [Math.max(-1, Math.min(1, pad.axes[2] ?? 0)), Math.max(-1, Math.min(1, -(pad.axes[3] ?? 0)))];
          if (side === "right") { message.buttons.record = pressed(4); message.buttons.save = pressed(5); }
          else { message.buttons.discard = pressed(4); message.buttons.view = pressed(5); }
        }
        latest = message;
        send(message);
      };
      session.requestAnimationFrame(onFrame);
    },
  };
})();
