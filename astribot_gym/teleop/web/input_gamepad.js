// A gamepad (standard mapping): sticks drive and turn; shoulder buttons are the grips, triggers the
// grippers; the D-pad and Y/A move the held hand (integrated), B records, X saves, Back discards, Start
// switches the view.
"use strict";
window.teleopSources = window.teleopSources || {};
(() => {
  const hands = { left: { position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 },
                  right: { position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 } };
  let last = performance.now();
  window.teleopSources.gamepad = {
    label: "gamepad",
    help: "LB/RB hold to follow with the left/right hand, D-pad and Y/A move it, LT/RT grippers; left stick " +
          "drives, right stick turns and raises/lowers the body; B record, X save, Back discard, Start view",
    read() {
      const pad = [...navigator.getGamepads()].find((g) => g);
      const now = performance.now(), dt = Math.min((now - last) / 1000, 0.1), speed = 0.25;
      last = now;
      if (!pad) return { device: "gamepad", hands: structuredClone(hands), sticks: {}, buttons: {} };
      const b = (i) => Boolean(pad.buttons[i]?.pressed), v = (i) => pad.buttons[i]?.value ?? 0;
      hands.left.grip = b(4); hands.right.grip = b(5);
      hands.left.trigger = v(6); hands.right.trigger = v(7);
      for (const side of ["left", "right"]) {
        if (!hands[side].grip) continue;
        const p = hands[side].position;
        p[0] += speed * dt * ((b(12) ? 1 : 0) - (b(13) ? 1 : 0));
        p[1] += speed * dt * ((b(14) ? 1 : 0) - (b(15) ? 1 : 0));
        p[2] += speed * dt * ((b(3) ? 1 : 0) - (b(0) ? 1 : 0));
      }
      const clip = (x) => Math.max(-1, Math.min(1, x));
      return { device: "gamepad", hands: structuredClone(hands),
               sticks: { left: [clip(pad.axes[0]), clip(-pad.axes[1])], right: [clip(pad.axes[2]), clip(-pad.axes[3])] },
               buttons: { record: b(1), save: b(2), discard: b(8), view: b(9) } };
    },
  };
})();
