// Keyboard and mouse: hands as poses integrated from keys while their grip is held.
"use strict";
window.teleopSources = window.teleopSources || {};
(() => {
  const keys = new Set();
  const hands = { left: { position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 },
                  right: { position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 } };
  let active = "right", last = performance.now();
  addEventListener("keydown", (e) => {
    keys.add(e.code);
    if (e.code === "Digit1") active = "left";
    if (e.code === "Digit2") active = "right";
    if (e.code === "KeyC") hands[active].trigger = hands[active].trigger > 0.5 ? 0 : 1;
  });
  addEventListener("keyup", (e) => keys.delete(e.code));
  const axis = (plus, minus) => (keys.has(plus) ? 1 : 0) - (keys.has(minus) ? 1 : 0);
  window.teleopSources.keyboard = {
    label: "keyboard",
    help: "<kbd>1</kbd>/<kbd>2</kbd> left/right hand, hold <kbd>Space</kbd> to follow, then <kbd>I</kbd><kbd>K</kbd> " +
          "forward/back, <kbd>J</kbd><kbd>L</kbd> left/right, <kbd>U</kbd><kbd>O</kbd> up/down; <kbd>C</kbd> gripper; " +
          "<kbd>W</kbd><kbd>A</kbd><kbd>S</kbd><kbd>D</kbd> drive, <kbd>Q</kbd><kbd>E</kbd> turn, " +
          "<kbd>R</kbd><kbd>F</kbd> raise/lower the body",
    read() {
      const now = performance.now(), dt = Math.min((now - last) / 1000, 0.1), speed = 0.25;  // m/s
      last = now;
      for (const side of ["left", "right"]) hands[side].grip = side === active && keys.has("Space");
      const p = hands[active].position;
      p[0] += speed * dt * axis("KeyI", "KeyK");
      p[1] += speed * dt * axis("KeyJ", "KeyL");
      p[2] += speed * dt * axis("KeyU", "KeyO");
      return { device: "keyboard", hands: structuredClone(hands),
               sticks: { left: [axis("KeyD", "KeyA"), axis("KeyW", "KeyS")], right: [axis("KeyE", "KeyQ"), axis("KeyR", "KeyF")] },
               buttons: {} };
    },
  };
})();
