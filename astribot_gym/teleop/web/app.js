// The client: one WebSocket for input (out), the view and the status (in). Input sources register in
// window.teleopSources (one file each); the chosen one is read every 10 ms (or every XR frame) and sent as
// the message format of astribot_gym/teleop/messages.py.
"use strict";
const sources = window.teleopSources;
const params = new URLSearchParams(location.search);
const select = document.getElementById("source");
for (const name of Object.keys(sources)) select.add(new Option(sources[name].label, name));
select.value = params.get("source") || (navigator.xr ? "webxr" : "keyboard");
let source = sources[select.value];
const pressed = { record: false, discard: false, save: false, view: false };
let seq = 0;

const socket = new WebSocket(`ws://${location.host}/ws`);
socket.binaryType = "blob";
const view = document.getElementById("view");
socket.onopen = () => { document.getElementById("connection").textContent = "connected"; };
socket.onclose = () => { document.getElementById("connection").textContent = "disconnected"; };
socket.onmessage = (event) => {
  if (event.data instanceof Blob) {
    const old = view.src;
    view.src = URL.createObjectURL(event.data);
    if (old) URL.revokeObjectURL(old);
    return;
  }
  const message = JSON.parse(event.data);
  if (message.type === "error") { console.warn("server:", message.message); return; }
  if (message.type === "status") showStatus(message);
};

function showStatus(s) {
  const rec = document.getElementById("recording");
  rec.textContent = s.recording ? `RECORDING episode (seed ${s.seed})` : `not recording (${s.saved} saved)`;
  rec.className = s.recording ? "recording" : "";
  const rows = [["task", s.task], ["view", s.view],
    ["follow", Object.entries(s.engaged).filter(([, on]) => on).map(([h]) => h).join(", ") || "-"],
    ...Object.entries(s.subtasks).map(([name, state]) => [name, state]),
    ["episode", s.done ? (s.is_success ? "success" : "ended") : "running"],
    ["latency", s.latency_ms === null ? "-" : `${s.latency_ms.toFixed(1)} ms`]];
  if (s.error) rows.push(["stopped", s.error]);
  document.getElementById("status").innerHTML =
    rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join("");
}

function send(input) {
  if (socket.readyState !== WebSocket.OPEN) return;
  const buttons = { ...input.buttons };
  for (const b of Object.keys(pressed)) buttons[b] = Boolean(buttons[b] || pressed[b]);
  socket.send(JSON.stringify({ type: "input", device: input.device, seq: seq++, sent_ms: performance.now(),
                               hands: input.hands, sticks: input.sticks, buttons }));
}

for (const button of document.querySelectorAll("button[data-button]")) {
  const name = button.dataset.button;  // held for 100 ms: the server acts on the rising edge
  button.onclick = () => { pressed[name] = true; setTimeout(() => { pressed[name] = false; }, 100); };
}
function choose() {
  source.stop?.();
  source = sources[select.value];
  source.start?.();
  document.getElementById("help").innerHTML = source.help;
  document.getElementById("xr").hidden = select.value !== "webxr";
}
select.onchange = choose;
document.getElementById("xr").onclick = () => sources.webxr.enter(send);
choose();
setInterval(() => { if (!source.immersive) send(source.read()); }, 10);
