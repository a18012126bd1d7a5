// pneuseat's design page: sliders -> POST /api/compute -> SVG plots and numbers. No third-party code.
"use strict";

const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];
const METRICS = [
  ["resonance_hz", "resonance", "Hz"], ["peak_transmissibility", "peak", "-"],
  ["isolation_above_hz", "isolates above", "Hz"], ["seat_value", "SEAT", "-"], ["seat_a_w", "seat a_w", "m/s²"],
  ["end_stop_hits", "end-stop hits", "-"], ["air_g_per_s", "air use", "g/s"],
  ["phase_margin_deg", "phase margin", "deg"], ["delay_margin_s", "delay margin", "s"],
];
const state = {
  info: null, set: "paper", upload: null, sliders: [], changes: {}, controllers: ["passive", "pid"],
  inputClass: "EM3", linear: false, seq: 0, client: Math.random().toString(36).slice(2, 12), abort: null,
  timer: null, sent: 0,
};
const $ = (sel) => document.querySelector(sel);

async function postJSON(path, body, signal) {
  const resp = await fetch(path, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), signal,
  });
  const data = await resp.json();
  if (!resp.ok) { const err = new Error(data.error || resp.statusText); err.field = data.field || ""; throw err; }
  return data;
}

function setSource() { return state.upload ? { upload: state.upload } : { set: state.set }; }

function clearErrors() { document.querySelectorAll(".error").forEach((e) => { e.textContent = ""; }); }

function showError(field, message) {
  let target = document.querySelector(`.error[data-error-for="${CSS.escape(field)}"]`);
  if (!target) target = document.querySelector('.error[data-error-for="values"]');
  target.textContent = message;
}

function fmt(v, digits = 4) {
  if (v === null || v === undefined) return "-";
  if (typeof v !== "number") return String(v);
  if (Number.isInteger(v)) return String(v);
  return Number(v.toPrecision(digits)).toString();
}

// --- sliders -------------------------------------------------------------------------------------------------

function toPos(s, v) { return s.scale === "log" ? Math.log10(v) : v; }
function fromPos(s, p) { return s.scale === "log" ? Math.pow(10, p) : p; }

function buildSliders() {
  const box = $("#sliders");
  box.innerHTML = "";
  for (const s of state.sliders) {
    const div = document.createElement("div");
    div.className = "slider";
    div.dataset.name = s.name;
    const lo = toPos(s, s.low), hi = toPos(s, s.high);
    div.innerHTML = `<div class="name" title=""></div>
      <div class="row"><input type="range"><input class="value" type="text"><span class="unit"></span></div>
      <div class="prov"></div><div class="error"></div>`;
    div.querySelector(".name").textContent = s.name;
    div.querySelector(".name").title = s.description;
    const range = div.querySelector("input[type=range]");
    Object.assign(range, { name: s.name, min: lo, max: hi, step: (hi - lo) / 200 });
    range.setAttribute("aria-label", s.name);
    range.dataset.scale = s.scale;
    const field = div.querySelector("input.value");
    field.name = s.name + ".value";
    field.setAttribute("aria-label", s.name + " value");
    div.querySelector(".unit").textContent = s.unit;
    div.querySelector(".prov").textContent = s.provenance;
    div.querySelector(".error").dataset.errorFor = s.name;
    const v = s.name in state.changes ? Number(state.changes[s.name]) : s.value;
    range.value = toPos(s, v);
    field.value = fmt(v, 6);
    range.addEventListener("input", () => {
      const value = Number(fmt(fromPos(s, Number(range.value)), 4));
      field.value = fmt(value, 6);
      change(s, value);
    });
    field.addEventListener("change", () => {
      const n = Number(field.value);
      if (field.value.trim() !== "" && Number.isFinite(n)) range.value = toPos(s, n);
      change(s, field.value.trim());
    });
    if (s.name in state.changes) div.classList.add("changed");
    box.appendChild(div);
  }
}

function change(s, value) {
  const div = document.querySelector(`.slider[data-name="${CSS.escape(s.name)}"]`);
  if (String(value) === String(s.value) || Number(value) === s.value) {
    delete state.changes[s.name];
    div.classList.remove("changed");
  } else {
    state.changes[s.name] = value;
    div.classList.add("changed");
  }
  schedule();
}

function schedule() {
  clearTimeout(state.timer);
  state.timer = setTimeout(recompute, 60);
}

// --- requests ------------------------------------------------------------------------------------------------

async function loadControls(source) {
  const data = await postJSON("/api/controls", source);
  state.sliders = data.sliders;
  buildSliders();
  return data;
}

async function recompute() {
  if (state.abort) state.abort.abort();  // the older answer is no longer wanted (the server cancels it too)
  const abort = new AbortController();
  state.abort = abort;
  const seq = ++state.seq;
  document.body.dataset.state = "busy";
  $("#status").textContent = "computing...";
  const started = performance.now();
  const body = {
    client: state.client, seq, ...setSource(), values: state.changes, controllers: state.controllers,
    input_class: state.inputClass, linear: state.linear,
  };
  try {
    const answer = await postJSON("/api/compute", body, abort.signal);
    if (answer.cancelled || seq !== state.seq) return;
    clearErrors();
    draw(answer);
    const ms = performance.now() - started;
    document.body.dataset.seq = String(seq);
    document.body.dataset.ms = ms.toFixed(0);
    document.body.dataset.state = "ready";
    $("#status").textContent = `${answer.set}: computed in ${(ms / 1000).toFixed(2)} s`;
  } catch (err) {
    if (err.name === "AbortError" || seq !== state.seq) return;
    clearErrors();
    showError(err.field || "values", err.message);
    document.body.dataset.seq = String(seq);
    document.body.dataset.state = "error";
    $("#status").textContent = "the last change was refused; the figures are the last good ones";
  }
}

// --- drawing -------------------------------------------------------------------------------------------------

const SVGNS = "http://www.w3.org/2000/svg";
function el(tag, attrs, parent) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function niceTicks(lo, hi, n = 5) {
  const span = hi - lo || 1;
  const step0 = Math.pow(10, Math.floor(Math.log10(span / n)));
  const step = [1, 2, 5, 10].map((m) => m * step0).find((s) => span / s <= n) || step0 * 10;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12; v += step) out.push(Number(v.toPrecision(6)));
  return out;
}

// series: [{x: [], y: [], color, cls, label}]; opts: {logx, xlabel, ylabel}
function plot(container, series, opts) {
  const W = 640, H = 260, L = 50, R = 110, T = 10, B = 34;
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img" });
  const xs = series.flatMap((s) => s.x), ys = series.flatMap((s) => s.y).filter((v) => v !== null);
  const tx = opts.logx ? Math.log10 : (v) => v;
  const x0 = tx(Math.min(...xs)), x1 = tx(Math.max(...xs));
  let y0 = opts.ymin !== undefined ? opts.ymin : Math.min(...ys), y1 = Math.max(...ys);
  if (y1 === y0) { y1 += 1; y0 -= 1; }
  const px = (v) => L + ((tx(v) - x0) / (x1 - x0 || 1)) * (W - L - R);
  const py = (v) => T + (1 - (v - y0) / (y1 - y0)) * (H - T - B);
  const xt = opts.logx ? [0.5, 1, 2, 5, 10].filter((v) => tx(v) >= x0 - 1e-9 && tx(v) <= x1 + 1e-9)
    : niceTicks(Math.min(...xs), Math.max(...xs));
  for (const v of xt) {
    el("line", { x1: px(v), x2: px(v), y1: T, y2: H - B, class: "grid" }, svg);
    el("text", { x: px(v), y: H - B + 14, "text-anchor": "middle" }, svg).textContent = fmt(v, 3);
  }
  for (const v of niceTicks(y0, y1)) {
    el("line", { x1: L, x2: W - R, y1: py(v), y2: py(v), class: "grid" }, svg);
    el("text", { x: L - 4, y: py(v) + 4, "text-anchor": "end" }, svg).textContent = fmt(v, 3);
  }
  el("rect", { x: L, y: T, width: W - L - R, height: H - T - B, fill: "none", class: "axis" }, svg);
  el("text", { x: (L + W - R) / 2, y: H - 4, "text-anchor": "middle" }, svg).textContent = opts.xlabel;
  series.forEach((s, i) => {
    const d = s.x.map((x, j) => (s.y[j] === null ? "" : `${j ? "L" : "M"}${px(x).toFixed(1)},${py(s.y[j]).toFixed(1)}`)).join("");
    el("path", { d, stroke: s.color, class: `curve ${s.cls || ""}` }, svg);
    el("line", { x1: W - R + 8, x2: W - R + 26, y1: T + 12 + 15 * i, y2: T + 12 + 15 * i, stroke: s.color, class: `curve ${s.cls || ""}` }, svg);
    el("text", { x: W - R + 30, y: T + 16 + 15 * i }, svg).textContent = s.label;
  });
  container.innerHTML = "";
  container.appendChild(svg);
}

function draw(answer) {
  const names = Object.keys(answer.controllers);
  const color = (c) => COLORS[state.info.controllers.indexOf(c) % COLORS.length];
  const trans = [];
  for (const c of names) {
    const out = answer.controllers[c];
    trans.push({ x: answer.freqs_hz, y: out.nonlinear.alpha, color: color(c), label: c });
    if (out.linear) trans.push({ x: answer.freqs_hz, y: out.linear.alpha, color: color(c), cls: "linear", label: `${c} (lin.)` });
  }
  trans.push({ x: answer.freqs_hz, y: answer.freqs_hz.map(() => 1), color: "#999", cls: "linear", label: "1" });
  plot($("#plot-trans"), trans, { logx: true, xlabel: "frequency (Hz)", ymin: 0 });
  const time = [];
  const t0 = answer.controllers[names[0]].time;
  time.push({ x: t0.t, y: t0.z_acc, color: "#aaa", label: "floor" });
  // the passive seat first and thin: the reference the switched-on controllers are drawn over
  for (const c of names) {
    const tr = answer.controllers[c].time;
    time.push({ x: tr.t, y: tr.q_acc, color: color(c), label: c, cls: c === "passive" && names.length > 1 ? "ref" : "" });
  }
  plot($("#plot-time"), time, { logx: false, xlabel: "time (s)" });
  $("#amp").textContent = fmt(answer.accel_amp);
  const head = $("#metrics thead"), body = $("#metrics tbody");
  head.innerHTML = "<tr><th>controller</th>" + METRICS.map(([, label, unit]) => `<th>${label} (${unit})</th>`).join("") + "</tr>";
  body.innerHTML = "";
  for (const c of names) {
    const tr = document.createElement("tr");
    const th = document.createElement("td");
    th.textContent = c;
    th.style.color = color(c);
    tr.appendChild(th);
    for (const [key] of METRICS) {
      const td = document.createElement("td");
      td.dataset.metric = `${key}.${c}`;
      const v = answer.metrics[`${key}.${c}`];
      td.dataset.value = v === null || v === undefined ? "" : String(v);
      td.textContent = fmt(v);
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
  const notes = [`SEAT: ${answer.seat_duration} s of ${answer.input_class} (floor a_w ${fmt(answer.floor_a_w)} m/s²).`];
  for (const c of names) {
    const m = answer.controllers[c].margins;
    if (m && !m.stable) notes.push(`${c}: the closed loop is unstable.`);
    const flagged = answer.controllers[c].nonlinear.flagged_hz;
    if (flagged.length) notes.push(`${c}: ${flagged.length} dwell(s) hit an end stop or did not settle.`);
  }
  $("#notes").textContent = notes.join(" ");
}

// --- buttons, set, upload, URL -------------------------------------------------------------------------------

async function save() {
  try {
    const data = await postJSON("/api/overlay", { ...setSource(), values: state.changes });
    const blob = new Blob([data.text], { type: "application/toml" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = data.filename;
    document.body.appendChild(a);
    a.click();
    a.remove();
  } catch (err) { showError(err.field || "values", err.message); }
}

function shareURL() {
  const q = new URLSearchParams();
  if (!state.upload) q.set("set", state.set);
  q.set("controllers", state.controllers.join(","));
  q.set("class", state.inputClass);
  if (state.linear) q.set("linear", "1");
  for (const [k, v] of Object.entries(state.changes)) q.set(k, String(v));
  return `${location.origin}${location.pathname}?${q.toString()}`;
}

function share() {
  const url = shareURL();
  history.replaceState(null, "", url);
  $("#share-url").value = state.upload ? url + "  (an uploaded file is not in the link)" : url;
  if (navigator.clipboard) navigator.clipboard.writeText(url).catch(() => {});
}

async function onUpload() {
  const file = $("#upload").files[0];
  if (!file) return;
  clearErrors();
  const limit = state.info.limits.max_upload_bytes;
  if (file.size > limit) { showError("upload", `${file.name}: ${file.size} bytes is more than the ${limit} bytes an upload may have`); return; }
  const upload = { name: file.name, text: await file.text() };
  try {
    await loadControls({ upload });
    state.upload = upload;
    state.changes = {};
    buildSliders();
    recompute();
  } catch (err) { showError("upload", err.message); }
}

function buildChoices() {
  const sel = $("#set");
  for (const name of state.info.sets) sel.add(new Option(name, name, false, name === state.set));
  const box = $("#controllers");
  for (const c of state.info.controllers) {
    const label = document.createElement("label");
    label.innerHTML = `<input type="checkbox" name="controller"> `;
    label.append(c);
    const cb = label.querySelector("input");
    cb.value = c;
    cb.checked = state.controllers.includes(c);
    cb.addEventListener("change", () => {
      state.controllers = state.info.controllers.filter((n) => document.querySelector(`input[name=controller][value="${n}"]`).checked);
      schedule();
    });
    box.appendChild(label);
  }
  const cls = $("#input_class");
  for (const c of state.info.input_classes) cls.add(new Option(c, c, false, c === state.inputClass));
  $("#linear").checked = state.linear;
}

async function main() {
  state.info = await (await fetch("/api/info")).json();
  state.set = state.info.default_set;
  const q = new URLSearchParams(location.search);
  if (q.get("set")) state.set = q.get("set");
  if (q.get("controllers")) state.controllers = q.get("controllers").split(",").filter((c) => c);
  if (q.get("class")) state.inputClass = q.get("class");
  state.linear = q.get("linear") === "1";
  for (const [k, v] of q.entries()) if (!["set", "controllers", "class", "linear"].includes(k)) state.changes[k] = v;
  buildChoices();
  $("#set").addEventListener("change", async () => {
    clearErrors();
    try {
      await loadControls({ set: $("#set").value });
      state.set = $("#set").value; state.upload = null; state.changes = {}; $("#upload").value = "";
      buildSliders();
      recompute();
    } catch (err) { showError("set", err.message); }
  });
  $("#upload").addEventListener("change", onUpload);
  $("#input_class").addEventListener("change", () => { state.inputClass = $("#input_class").value; schedule(); });
  $("#linear").addEventListener("change", () => { state.linear = $("#linear").checked; schedule(); });
  $("#save").addEventListener("click", save);
  $("#share").addEventListener("click", share);
  try { await loadControls({ set: state.set }); } catch (err) { showError("set", err.message); }
  recompute();
}

main();
