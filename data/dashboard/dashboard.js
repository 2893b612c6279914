// The dashboard's page: live plots (uPlot) of every module and the controls, over one
// WebSocket to `dofbox dashboard` (messages: libdofbox/dashboard/.../dashboard_messages.hpp).
// Every value typed here is checked by the server, which refuses what the command line
// refuses; the page only shows the refusal.
"use strict";

const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
const QUANTITIES = [
  {key: "position_deg", plot: "plot-position", unit: "deg"},
  {key: "setpoint_deg", plot: "plot-setpoint", unit: "deg"},
  {key: "current_A", plot: "plot-current", unit: "A"},
  {key: "pwm", plot: "plot-pwm", unit: "PWM"},
];
const REGISTER_ROWS = ["mode", "position_setpoint", "pwm_setpoint", "KP", "KpDivPos", "KD", "KdDivPos", "KI",
                       "KiDivPos", "pwm_limit"];
const KEEP_S = 60;          // the longest window
const REDRAW_MS = 100;

const state = {
  modules: [],
  t: [],
  series: {},               // module -> quantity -> []
  shown: null,              // the data last drawn: what the CSV export writes
  paused: false,
  windowS: 10,
  charts: {},
  stepChart: null,
  samplesReceived: 0,
  messagesReceived: 0,
  lastStep: null,
  registers: {},
  log: [],
  logDirty: false,
  controller: false,
  connected: false,
  closed: false,
  nextId: 1,
  pending: new Map(),       // id -> resolve
  rate: {count: 0, since: performance.now(), perModuleHz: 0},
};

const $ = (id) => document.getElementById(id);

// The list on screen is redrawn with the plots, not per message: a flood of refusals
// must not keep the page from reading its socket (the server would take it as gone).
function log(text, refused) {
  state.log.push({text, refused: !!refused});
  state.logDirty = true;
}

function drawLog() {
  if (!state.logDirty) return;
  state.logDirty = false;
  const list = $("messages");
  list.textContent = "";
  for (const entry of state.log.slice(-100)) {
    const li = document.createElement("li");
    li.textContent = entry.text;
    if (entry.refused) li.className = "refused";
    list.appendChild(li);
  }
  list.scrollTop = list.scrollHeight;
}

function chartSize(el) {
  const width = Math.max(260, el.parentElement.clientWidth - 4);
  return {width, height: 190};
}

function makeCharts() {
  for (const q of QUANTITIES) {
    const el = $(q.plot);
    el.textContent = "";
    const series = [{label: "t [s]", value: (u, v) => v == null ? "–" : v.toFixed(3)}];
    state.modules.forEach((m, i) => series.push({label: m, stroke: COLOURS[i % COLOURS.length], width: 1.5,
                                                 value: (u, v) => v == null ? "–" : v.toFixed(q.key === "current_A" ? 3 : 1)}));
    const opts = {...chartSize(el), scales: {x: {time: false}}, series,
                  axes: [{label: "bench time [s]"}, {label: q.unit}], legend: {live: true}};
    state.charts[q.key] = new uPlot(opts, [[], ...state.modules.map(() => [])], el);
  }
  const stepEl = $("plot-step");
  stepEl.textContent = "";
  state.stepChart = new uPlot({...chartSize(stepEl), scales: {x: {time: false}},
                               series: [{label: "t [s]"}, {label: "measured", stroke: "#1f77b4", width: 2},
                                        {label: "model", stroke: "#d62728", width: 1.5, dash: [6, 4]},
                                        {label: "target", stroke: "#555", width: 1}],
                               axes: [{label: "time from the reacting tick [s]"}, {label: "deg"}]},
                              [[], [], [], []], stepEl);
}

function onSamples(msg) {
  const n = msg.t.length;
  // A gap in the samples (a step experiment reads only its module) is drawn as a gap.
  const last = state.t.length ? state.t[state.t.length - 1] : null;
  if (last !== null && n > 0 && msg.t[0] - last > 0.25) {
    state.t.push((last + msg.t[0]) / 2);
    for (const m of state.modules) for (const q of QUANTITIES) state.series[m][q.key].push(null);
  }
  for (const t of msg.t) state.t.push(t);
  for (const m of state.modules) {
    const src = msg.modules[m];
    for (const q of QUANTITIES) {
      const dst = state.series[m][q.key];
      for (let i = 0; i < n; i++) dst.push(src ? src[q.key][i] : null);
    }
  }
  state.samplesReceived += n;
  state.rate.count += n;
  // Forget what no window shows.
  const newest = state.t[state.t.length - 1];
  let drop = 0;
  while (drop < state.t.length && state.t[drop] < newest - KEEP_S) drop++;
  if (drop > 0) {
    state.t.splice(0, drop);
    for (const m of state.modules) for (const q of QUANTITIES) state.series[m][q.key].splice(0, drop);
  }
}

function windowData() {
  const t = state.t;
  if (t.length === 0) return {t: [], series: {}};
  const from = t[t.length - 1] - state.windowS;
  let i0 = 0;
  while (i0 < t.length && t[i0] < from) i0++;
  const out = {t: t.slice(i0), series: {}};
  for (const m of state.modules) {
    out.series[m] = {};
    for (const q of QUANTITIES) out.series[m][q.key] = state.series[m][q.key].slice(i0);
  }
  return out;
}

function redraw() {
  drawLog();
  if (!state.paused && state.modules.length > 0) {
    const d = windowData();
    state.shown = d;
    for (const q of QUANTITIES) state.charts[q.key].setData([d.t, ...state.modules.map((m) => d.series[m][q.key])]);
  }
  const now = performance.now();
  if (now - state.rate.since > 2000) {
    state.rate.perModuleHz = state.rate.count / ((now - state.rate.since) / 1000);
    state.rate.count = 0;
    state.rate.since = now;
    $("rate").textContent = `${state.rate.perModuleHz.toFixed(0)} samples/s per module`;
  }
}

function csvText() {
  const d = state.shown || windowData();
  const header = ["time_s"];
  for (const m of state.modules) for (const q of QUANTITIES) header.push(`${m}_${q.key}`);
  const lines = [header.join(",")];
  for (let i = 0; i < d.t.length; i++) {
    const row = [d.t[i]];
    for (const m of state.modules) for (const q of QUANTITIES) row.push(d.series[m][q.key][i] ?? "");
    lines.push(row.join(","));
  }
  return lines.join("\n") + "\n";
}

function exportCsv() {
  const blob = new Blob([csvText()], {type: "text/csv"});
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = `dashboard-${new Date().toISOString().replace(/[:.]/g, "-")}.csv`;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// ---- talking to the server ----

let ws = null;

/// Sends a request; resolves with the server's reply or refusal (matched by id).
function send(request) {
  const id = state.nextId++;
  const message = {...request, id};
  return new Promise((resolve) => {
    if (!ws || ws.readyState !== WebSocket.OPEN) {
      resolve({type: "refused", id, error: "not connected to the dashboard server"});
      return;
    }
    state.pending.set(id, resolve);
    ws.send(JSON.stringify(message));
  });
}

/// Sends raw text (the tests' malformed messages); the refusal comes back with id null.
function sendRaw(text) {
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(text);
}

function selectedModule() { return $("module").value; }

function fillRegisters() {
  const m = selectedModule();
  const regs = state.registers[m];
  const body = $("registers").querySelector("tbody");
  for (const name of REGISTER_ROWS) {
    let row = body.querySelector(`tr[data-register="${name}"]`);
    if (!row) {
      row = document.createElement("tr");
      row.dataset.register = name;
      const input = name === "mode"
          ? `<select aria-label="new mode">${["off", "pwm", "speed", "position"].map((v) => `<option>${v}</option>`).join("")}</select>`
          : `<input aria-label="new ${name}" size="7">`;
      row.innerHTML = `<th scope="row">${name}</th><td class="held"></td><td>${input}</td><td><button type="button">Set</button></td>`;
      row.querySelector("button").addEventListener("click", () => {
        const value = row.querySelector("input, select").value.trim();
        send({type: "set", module: selectedModule(), register: name, value}).then(showReply);
      });
      body.appendChild(row);
    }
    let held = "–";
    if (regs) {
      if (name === "mode") held = `${regs.mode_name} (${regs.mode})`;
      else if (name === "position_setpoint") held = `${regs.position_setpoint_deg.toFixed(2)} deg`;
      else held = String(regs[name]);
    }
    row.querySelector(".held").textContent = held;
  }
}

function showReply(reply) {
  if (reply.type === "refused") log(reply.error, true);
  else if (reply.type === "reply") log(reply.text, false);
  return reply;
}

function fmtMs(s) { return s == null ? "not reached" : `${(s * 1000).toFixed(1)} ms`; }
function fmtPct(x) { return x == null ? "–" : `${x.toFixed(1)} %`; }
function fmtHz(x) { return x == null ? "–" : `${x.toFixed(2)} Hz`; }

function onStepResult(msg) {
  state.lastStep = msg;
  const target = msg.time_s.map(() => msg.target_deg);
  state.stepChart.setData([msg.time_s, msg.position_deg, msg.predicted_deg, target]);
  $("rise-measured").textContent = fmtMs(msg.measured.rise_time_s);
  $("rise-model").textContent = fmtMs(msg.predicted.rise_time_s);
  $("overshoot-measured").textContent = fmtPct(msg.measured.overshoot_pct);
  $("overshoot-model").textContent = fmtPct(msg.predicted.overshoot_pct);
  $("bandwidth-measured").textContent = fmtHz(msg.measured.bandwidth_hz);
  $("bandwidth-model").textContent = fmtHz(msg.predicted.bandwidth_hz);
  $("step-model").textContent = `Module ${msg.module}, ${msg.size_deg.toFixed(2)} deg from ${msg.start_deg.toFixed(2)} deg, ` +
      `gains KP ${msg.gains.KP} KpDivPos ${msg.gains.KpDivPos} KD ${msg.gains.KD} KdDivPos ${msg.gains.KdDivPos}. ` +
      `Model: ${msg.model}`;
  const status = $("step-status");
  status.textContent = msg.status === "ok" ? "Agrees with the model (ok)."
                                           : `⚠ SUSPECT: ${msg.reasons.join("; ")}`;
  status.className = msg.status;
}

function onMessage(event) {
  let msg;
  try {
    msg = JSON.parse(event.data);
  } catch (e) {
    log(`unreadable message from the server: ${e}`, true);
    return;
  }
  state.messagesReceived++;
  if (msg.id != null && state.pending.has(msg.id)) {
    // The answer to one of our requests: its sender shows it (replies, refusals).
    const resolve = state.pending.get(msg.id);
    state.pending.delete(msg.id);
    resolve(msg);
    if (msg.type === "reply" || msg.type === "refused") return;
  }
  switch (msg.type) {
    case "samples": onSamples(msg); break;
    case "hello": {
      state.modules = msg.modules;
      state.t = [];
      state.series = {};
      for (const m of msg.modules) {
        state.series[m] = {};
        for (const q of QUANTITIES) state.series[m][q.key] = [];
      }
      const select = $("module");
      select.innerHTML = msg.modules.map((m) => `<option>${m}</option>`).join("");
      $("bench").textContent = `${msg.bench}: ${msg.modules.length} modules (${msg.modules.join(" ")}), ` +
          `up to ${msg.sample_rate_hz} samples/s each; watchdog ${msg.watchdog_ms} ms` +
          (msg.load_pinned ? `; simulated ${msg.model.load_g_m2.toFixed(2)} g m² load pinned` : "");
      $("port-status").hidden = true;
      makeCharts();
      fillRegisters();
      break;
    }
    case "port":
      $("port-status").hidden = false;
      $("port-status").textContent = msg.text;
      $("bench").textContent = "Waiting for the port.";
      break;
    case "role":
      state.controller = msg.controller;
      $("role").textContent = msg.text;
      break;
    case "registers":
      Object.assign(state.registers, msg.modules);
      fillRegisters();
      break;
    case "step_result": onStepResult(msg); break;
    case "reply": log(msg.text, false); break;
    case "refused": log(msg.error, true); break;
    case "error":
      log(msg.text, true);
      $("port-status").hidden = false;
      $("port-status").textContent = msg.text;
      break;
    default: log(`unknown message from the server: ${msg.type}`, true);
  }
}

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.addEventListener("open", () => { state.connected = true; });
  ws.addEventListener("message", onMessage);
  ws.addEventListener("close", () => {
    state.connected = false;
    state.closed = true;
    $("role").textContent = "disconnected from the dashboard server (the motors were stopped)";
    for (const [id, resolve] of state.pending) resolve({type: "refused", id, error: "connection closed"});
    state.pending.clear();
  });
}

$("pause").addEventListener("click", () => {
  state.paused = !state.paused;
  $("pause").textContent = state.paused ? "Resume" : "Pause";
});
$("window").addEventListener("change", (e) => { state.windowS = Number(e.target.value); });
$("export").addEventListener("click", exportCsv);
$("module").addEventListener("change", fillRegisters);
$("stop-all").addEventListener("click", () => send({type: "stop_all"}).then(showReply));
$("step-run").addEventListener("click", () => {
  $("step-status").textContent = "step running…";
  send({type: "step", module: selectedModule(), size: $("step-size").value.trim(),
        duration: $("step-duration").value.trim()}).then(showReply);
});
// Closing the page closes the connection: the server stops every motor.
window.addEventListener("pagehide", () => { if (ws) ws.close(1001, "page closed"); });
setInterval(redraw, REDRAW_MS);
connect();

// For the browser test and for a curious student at the console.
window.dashboard = {state, send, sendRaw, csvText};
