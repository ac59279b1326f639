// The report view: a saved report.json (campaign_report.cpp's to_json) and its trace CSVs
// (write_traces), plotted with uPlot like the gnuplot figures (campaign_plots.hpp): alignment
// motions per insertion with failures marked, the knowledge base's growth, and per insertion
// the forces and moments of every step.
"use strict";
const $ = (id) => document.getElementById(id);
const W = () => Math.max(300, document.querySelector("main").clientWidth - 60);
const traces = new Map();
const plots = {};

function replacePlot(id, opts, data) {
  if (plots[id]) plots[id].destroy();
  plots[id] = new uPlot(Object.assign({ width: W(), height: 220, scales: { x: { time: false } } }, opts), data, $(id));
}

function showReport(r, name) {
  if (!Array.isArray(r.insertions)) throw new Error(name + ": no \"insertions\" array: not a campaign report");
  $("report-title").textContent = (r.campaign || "?") + ", profile " + (r.profile || "?") + ", clock " +
    (r.clock || "?") + ", " + r.insertions.length + " insertions";
  const idx = r.insertions.map((i) => i.index);
  const ok = r.insertions.map((i) => (i.result === "ok" ? i.alignment_motions : null));
  const failed = r.insertions.map((i) => (i.result !== "ok" ? i.alignment_motions : null));
  replacePlot("plot-alignment", {
    title: "alignment motions per insertion",
    series: [{ label: "insertion" }, { label: "ok", stroke: "#197a3c", points: { show: true } },
      { label: "failed", stroke: "transparent", points: { show: true, stroke: "#b3261e", fill: "#b3261e" } }],
  }, [idx, ok, failed]);
  replacePlot("plot-kb", {
    title: "knowledge base size",
    series: [{ label: "insertion" }, { label: "pairs", stroke: "#1f77b4" },
      { label: "new patterns", stroke: "#ff7f0e", paths: uPlot.paths.bars({ size: [0.5] }) }],
  }, [idx, r.insertions.map((i) => i.kb_size), r.insertions.map((i) => i.new_patterns)]);
  const tbody = $("report-table").querySelector("tbody");
  tbody.replaceChildren(...r.insertions.map((i) => {
    const tr = document.createElement("tr");
    [i.index, i.parts, (i.offset || []).join(", "), i.learning, i.result, i.total_motions,
      i.alignment_motions, i.new_patterns, Number(i.max_force_lb).toFixed(2),
      Number(i.mean_force_lb).toFixed(2), i.kb_size, i.comment].forEach((c) => {
      const td = document.createElement("td"); td.textContent = c; tr.appendChild(td);
    });
    return tr;
  }));
}

function parseCsv(text, name) {
  const lines = text.trim().split("\n");
  const head = lines.shift().split(",");
  if (head[0] !== "step" || head.indexOf("fx1") < 0) throw new Error(name + ": not a trace CSV (no step,...,fx1 header)");
  const cols = Object.fromEntries(head.map((h) => [h, []]));
  for (const l of lines) l.split(",").forEach((v, k) => cols[head[k]].push(isNaN(v) ? v : Number(v)));
  return cols;
}

function showTrace(name) {
  const c = traces.get(name);
  if (!c) return;
  const s = (k, colour) => ({ label: k, stroke: colour });
  replacePlot("plot-trace-forces", { title: name + ": forces after each step [lb]",
    series: [{ label: "step" }, s("fx1", "#d62728"), s("fy1", "#2ca02c"), s("fz1", "#1f77b4"), s("f_after", "#444")] },
  [c.step, c.fx1, c.fy1, c.fz1, c.f_after]);
  replacePlot("plot-trace-moments", { title: name + ": moments after each step [lb·in]",
    series: [{ label: "step" }, s("mx1", "#d62728"), s("my1", "#2ca02c"), s("mz1", "#1f77b4")] },
  [c.step, c.mx1, c.my1, c.mz1]);
}

$("files").onchange = async (e) => {
  $("report-error").textContent = "";
  for (const f of e.target.files) {
    try {
      const text = await f.text();
      if (f.name.endsWith(".json")) showReport(JSON.parse(text), f.name);
      else traces.set(f.name, parseCsv(text, f.name));
    } catch (err) {
      $("report-error").textContent = f.name + ": " + err.message;
    }
  }
  const sel = $("trace-select");
  sel.replaceChildren(...[...traces.keys()].sort().map((n) => new Option(n, n)));
  sel.onchange = () => showTrace(sel.value);
  if (sel.value) showTrace(sel.value);
};
