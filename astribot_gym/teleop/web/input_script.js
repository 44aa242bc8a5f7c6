// A scripted input source (?source=script): the right hand held in follow mode, moving 10 cm forward and
// back every 4 s, no sticks or buttons. For tests and demonstrations of the protocol without a device.
"use strict";
window.teleopSources = window.teleopSources || {};
window.teleopSources.script = {
  label: "scripted motion",
  help: "the right hand follows a scripted forward-and-back motion",
  read() {
    const t = performance.now() / 1000;
    return { device: "script",
             hands: { left: { position: [0, 0, 0], quaternion: [1, 0, 0, 0], grip: false, trigger: 0 },
                      right: { position: [0.05 - 0.05 * Math.cos(t * Math.PI / 2), 0, 0], quaternion: [1, 0, 0, 0],
                               grip: true, trigger: 0 } },
             sticks: { left: [0, 0], right: [0, 0] }, buttons: {} };
  },
};
