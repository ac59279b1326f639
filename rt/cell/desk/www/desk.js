// The cell desk page: one WebSocket (/ws) of JSON messages (rt/cell/desk/desk_protocol.hpp),
// drawn with uPlot (vendor/uplot). The server decimates the 8 kHz wrench to 10 ms min/max
// buckets; the page keeps the last window_s of them and draws each channel as a min-max band.
"use strict";

const desk = { updates: 0, changes: 0, rows: 0, limits: { force: 15, moment: 15 }, windowS: 10 };
window.desk = desk;

const $ = (id) => document.getElementById(id);
const CHANNELS = ["fx", "fy", "fz", "mx", "my", "mz", "F"];
const COLOURS = ["#d62728", "#2ca02c", "#1f77b4", "#d62728", "#2ca02c", "#1f77b4", "#444"];
const data = { t: [], lo: CHANNELS.map(() => []), hi: CHANNELS.map(() => []) };

function width() { return Math.max(300, document.querySelector("main").clientWidth - 60); }

// A chart of channels [first..last]: per channel its max then its min, banded, and the limit.
function bandChart(el, title, channels, unit, limitOf) {
  const series = [{}];
  const bands = [];
  for (const c of channels) {
    const hi = series.length;
    series.push({ label: CHANNELS[c] + " max", stroke: COLOURS[c], width: 1 });
    series.push({ label: CHANNELS[c] + " min", stroke: COLOURS[c], width: 1 });
    bands.push({ series: [hi, hi + 1], fill: COLOURS[c] + "33" });
  }
  series.push({ label: "+limit", stroke: "#b3261e", dash: [6, 4], width: 1 });
  if (limitOf !== "abs") series.push({ label: "-limit", stroke: "#b3261e", dash: [6, 4], width: 1 });
  const opts = {
    title, width: width(), height: 180, series, bands,
    scales: { x: { time: false } },
    axes: [{ label: "t [s]" }, { label: unit }],
    legend: { live: true },
  };
  return new uPlot(opts, series.map(() => []), el);
}

const charts = {
  forces: bandChart($("plot-forces"), "forces", [0, 1, 2], "lb", "force"),
  moments: bandChart($("plot-moments"), "moments", [3, 4, 5], "lb·in", "moment"),
  magnitude: bandChart($("plot-magnitude"), "F (all six components)", [6], "", "abs"),
};

const turnaround = new uPlot({
  title: "turnaround (request to reply)", width: 300, height: 150,
  scales: { x: { time: false } },
  series: [{}, { label: "us", stroke: "#1f77b4", fill: "#1f77b455", paths: uPlot.paths.bars({ size: [0.6] }) }],
  axes: [{ values: (u, ticks) => ticks.map((i) => ["min", "p50", "p99", "p99.9", "max"][i] || "") }, { label: "us" }],
}, [[0, 1, 2, 3, 4], [0, 0, 0, 0, 0]], $("plot-turnaround"));

function chartData(channels, limit, abs) {
  const out = [data.t];
  for (const c of channels) { out.push(data.hi[c]); out.push(data.lo[c]); }
  out.push(data.t.map(() => limit));
  if (!abs) out.push(data.t.map(() => -limit));
  return out;
}

// Drawn at most every 100 ms (the data arrive every 10 ms), by timer rather than animation
// frame so that a page in the background or a headless browser draws too.
let redrawPending = false;
function redraw() {
  redrawPending = false;
  charts.forces.setData(chartData([0, 1, 2], desk.limits.force, false));
  charts.moments.setData(chartData([3, 4, 5], desk.limits.moment, false));
  charts.magnitude.setData(chartData([6], desk.limits.force, true));
}

function onWrench(m) {
  if (m.t.length === 0) return;
  for (let i = 0; i < m.t.length; ++i) {
    data.t.push(m.t[i]);
    for (let c = 0; c < CHANNELS.length; ++c) { data.lo[c].push(m.lo[i][c]); data.hi[c].push(m.hi[i][c]); }
  }
  const from = data.t[data.t.length - 1] - desk.windowS;
  let cut = 0;
  while (cut < data.t.length && data.t[cut] < from) ++cut;
  if (cut > 0) {
    data.t.splice(0, cut);
    for (let c = 0; c < CHANNELS.length; ++c) { data.lo[c].splice(0, cut); data.hi[c].splice(0, cut); }
  }
  const last = m.t.length - 1;
  const before = $("fz").textContent;
  for (let c = 0; c < CHANNELS.length; ++c) {
    const mid = (m.lo[last][c] + m.hi[last][c]) / 2;
    $(CHANNELS[c]).textContent = mid.toFixed(3);
  }
  desk.updates += 1;
  if ($("fz").textContent !== before) desk.changes += 1;
  $("wrench-updates").textContent = desk.updates;
  $("wrench-updates").dataset.changes = desk.changes;
  if (!redrawPending) { redrawPending = true; setTimeout(redraw, 100); }
}

function onStatus(m) {
  const s = m.safety;
  const state = $("safety-state");
  state.textContent = s.motion_allowed ? "running: motion allowed" : "SAFE STATE";
  state.className = "state " + (s.motion_allowed ? "ok" : "safe");
  const list = $("safety-cause");
  list.replaceChildren(...s.causes.map((c) => {
    const li = document.createElement("li");
    li.textContent = c.words + " (t=" + c.t.toFixed(3) + " s)";
    li.dataset.cause = c.cause;
    return li;
  }));
  const l = m.link;
  $("link-cycles").textContent = l.cycles;
  $("link-late").textContent = l.late;
  $("link-repeated").textContent = l.repeated;
  $("link-near").textContent = l.near_misses;
  $("link-aborts").textContent = l.aborts;
  $("link-budget").textContent = l.host_budget_ms.toFixed(2) + " ms";
  const t = l.turnaround;
  turnaround.setData([[0, 1, 2, 3, 4], [t.min_us, t.p50_us, t.p99_us, t.p999_us, t.max_us]]);
  const cell = m.cell;
  $("clock").textContent = "clock " + (cell.clock || "?") + ", profile " + (cell.profile || "?") +
    ", learning " + (cell.learning || "?");
  if ($("kb-size").textContent === "-" && cell.kb) $("kb-size").textContent = cell.kb;
}

function onStep(m) {
  $("ins-index").textContent = m.insertion;
  $("ins-step").textContent = m.step;
  $("ins-motion").textContent = m.motion;
  $("ins-source").textContent = { nnc: "network", explore: "exploration" }[m.source] || "rule (" + m.source + ")";
  $("ins-decision").textContent = m.decision;
  $("ins-learnt").textContent = m.learnt ? "yes" : "no";
  $("ins-depth").textContent = m.depth_mm.toFixed(2) + " mm";
  $("ins-force").textContent = m.f_before.toFixed(2) + " / " + m.f_after.toFixed(2);
}

function onKb(m) {
  $("kb-size").textContent = m.size;
  $("kb-split").textContent = m.pkb + " / " + m.learnt;
  $("kb-change").textContent = m.last_change;
  const tbody = document.querySelector("#kb-motions tbody");
  const names = Object.keys(m.per_motion);
  const row = (cells, tag) => {
    const tr = document.createElement("tr");
    for (const c of cells) { const td = document.createElement(tag); td.textContent = c; tr.appendChild(td); }
    return tr;
  };
  tbody.replaceChildren(row(names, "th"), row(names.map((n) => m.per_motion[n]), "td"));
}

function onRow(m) {
  const tr = document.createElement("tr");
  const cells = [m.index, m.parts, m.offset.map((v) => v.toFixed(2)).join(", "), m.learning, m.result,
    m.total_motions, m.alignment_motions, m.new_patterns, m.max_force_lb.toFixed(2),
    m.depth_mm.toFixed(2), m.time_s.toFixed(1) + " s", m.kb_size, m.comment];
  cells.forEach((c, i) => {
    const td = document.createElement("td");
    td.textContent = c;
    if (i === 4) td.className = m.result === "ok" ? "ok" : "bad";
    tr.appendChild(td);
  });
  document.querySelector("#campaign tbody").appendChild(tr);
  desk.rows += 1;
}

function onEvent(m) {
  const li = document.createElement("li");
  li.textContent = m.text;
  li.className = m.kind;
  const list = $("events");
  list.appendChild(li);
  while (list.children.length > 200) list.removeChild(list.firstChild);
  list.scrollTop = list.scrollHeight;
}

function onReply(m) { $("reply").textContent = (m.cmd ? m.cmd + ": " : "") + m.text; }

function onHello(m) {
  desk.limits = { force: m.force_limit_lb, moment: m.moment_limit_lbin };
  desk.windowS = m.window_s;
  $("token-commands").hidden = !m.token_set;
}

const handlers = { hello: onHello, wrench: onWrench, status: onStatus, step: onStep, kb: onKb,
  row: onRow, event: onEvent, reply: onReply };

let socket = null;
function connect() {
  socket = new WebSocket("ws://" + location.host + "/ws");
  socket.onopen = () => { $("conn").textContent = "live"; $("conn").className = "badge on"; };
  socket.onclose = () => {
    $("conn").textContent = "disconnected"; $("conn").className = "badge off";
    setTimeout(connect, 1000);
  };
  socket.onmessage = (e) => {
    const m = JSON.parse(e.data);
    const h = handlers[m.type];
    if (h) h(m);
  };
}

function command(cmd, args, withToken) {
  if (!socket || socket.readyState !== WebSocket.OPEN) { $("reply").textContent = "not connected"; return; }
  const frame = { cmd, args: args || [] };
  if (withToken) frame.token = $("token").value;
  socket.send(JSON.stringify(frame));
}

$("btn-stop").onclick = () => command("stop");
$("btn-estop").onclick = () => command("estop");
$("btn-insert").onclick = () => command("insert", [], true);
$("btn-reset").onclick = () => command("reset", [], true);
$("btn-campaign").onclick = () =>
  command("campaign", [$("campaign-name").value, $("campaign-count").value], true);
window.addEventListener("resize", () => {
  for (const c of Object.values(charts)) c.setSize({ width: width(), height: 180 });
});
connect();
