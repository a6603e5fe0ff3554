/// @file
/// The page netsketch-live serves at / : the animated sketch drawn as its frames come (server-sent
/// events from /events), the Live2D and ARKit parameters as bars, and the latencies: packet in
/// to frame out (the server's), packet in to the page's event (the page's own, from the server's
/// wall-clock receive time). An OBS browser source shows it as is.
///
/// Query: ?frames=N stops after drawing N frames and reports (what the tests use to hold a
/// frame still for a screenshot); ?background=transparent draws the strokes alone on a clear
/// page and ?panel=0 hides the side panel, for an OBS browser source over a scene;
/// ?stroke=COLOUR (CSS, e.g. %23ffffff) colours the strokes. The page reports its latencies to
/// /report every 2 seconds and when it stops, and the tool prints and records the last report.
#pragma once

namespace live {

inline const char* const page_html = R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>netsketch-live</title>
<style>
  body { margin: 0; background: #fff; font: 13px sans-serif; color: #222; }
  #sketch { position: absolute; left: 0; top: 0; }
  #side { position: absolute; left: 490px; top: 8px; width: 300px; }
  .bar { height: 10px; background: #ddd; position: relative; margin: 1px 0 4px; }
  .bar div { position: absolute; top: 0; bottom: 0; background: #4a7; }
  .bar .zero { position: absolute; top: -2px; bottom: -2px; width: 1px; background: #000; }
  #latency { white-space: pre; font-family: monospace; margin: 6px 0; }
  button { margin: 4px 0; }
</style></head>
<body>
<canvas id="sketch" width="480" height="480"></canvas>
<div id="side">
  <div id="state">connecting</div>
  <div id="latency"></div>
  <button id="calibrate" title="the performer's face now is their rest pose">rest pose now</button>
  <div id="parameters"></div>
</div>
<script>
"use strict";
const query = new URLSearchParams(location.search);
const stopAfter = Number(query.get("frames") || 0);
const transparent = query.get("background") === "transparent";
const strokeColour = query.get("stroke") || "#000";
if (transparent) document.documentElement.style.background = document.body.style.background = "transparent";
if (query.get("panel") === "0") document.getElementById("side").style.display = "none";
const canvas = document.getElementById("sketch"), ctx = canvas.getContext("2d");
let rig = null, view = null, drawn = 0, lastFrame = -1, stopped = false;
const pageLatency = [], serverLatency = [];  // the last 300 frames', ms and us

function fitView(points) {  // the neutral sketch's box fitted into the canvas, 20 px margin
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let i = 0; i < points.length; i += 2) {
    x0 = Math.min(x0, points[i]); x1 = Math.max(x1, points[i]);
    y0 = Math.min(y0, points[i + 1]); y1 = Math.max(y1, points[i + 1]);
  }
  y1 += 0.12 * (y1 - y0);  // room below the neutral chin: an open jaw drops it
  const m = 20, s = Math.min((canvas.width - 2 * m) / (x1 - x0), (canvas.height - 2 * m) / (y1 - y0));
  return { scale: s, x: m + (canvas.width - 2 * m - s * (x1 - x0)) / 2 - s * x0,
           y: m + (canvas.height - 2 * m - s * (y1 - y0)) / 2 - s * y0 };
}

function draw(points) {
  if (transparent) ctx.clearRect(0, 0, canvas.width, canvas.height);
  else { ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, canvas.width, canvas.height); }
  ctx.strokeStyle = strokeColour; ctx.lineCap = "round"; ctx.lineJoin = "round";
  const X = i => view.x + view.scale * points[2 * i], Y = i => view.y + view.scale * points[2 * i + 1];
  for (const s of rig.strokes) {
    if (s.count < 2) continue;
    ctx.beginPath();
    ctx.moveTo(X(s.first), Y(s.first));
    if (s.cubic) {
      for (let k = 1; k + 2 < s.count; k += 3) {
        const i = s.first + k;
        ctx.bezierCurveTo(X(i), Y(i), X(i + 1), Y(i + 1), X(i + 2), Y(i + 2));
      }
    } else {
      for (let k = 1; k < s.count; ++k) ctx.lineTo(X(s.first + k), Y(s.first + k));
    }
    if (s.closed) ctx.closePath();
    ctx.lineWidth = Math.max(1, s.width * view.scale);
    ctx.stroke();
  }
}

function quantile(values, q) {
  if (values.length === 0) return NaN;
  const v = values.slice().sort((a, b) => a - b);
  return v[Math.min(v.length - 1, Math.floor(q * (v.length - 1)))];
}
function keep(list, v) { list.push(v); if (list.length > 300) list.shift(); }

function showParameters(values) {
  const box = document.getElementById("parameters");
  if (box.childElementCount === 0)
    for (const name of rig.parameter_names)
      box.insertAdjacentHTML("beforeend", `<div>${name} <span></span><div class="bar"><div></div><span class="zero"></span></div></div>`);
  rig.parameter_names.forEach((name, i) => {
    const row = box.children[i], v = values[i];
    const range = name.startsWith("ParamAngle") ? 30 : 1;
    const signed = name.startsWith("ParamAngle") || name.startsWith("ParamBrow") || name === "ParamMouthForm";
    const zero = signed ? 50 : 0, end = signed ? 50 + 50 * v / range : 100 * v / range;
    row.querySelector("span").textContent = v.toFixed(2);
    const fill = row.querySelector(".bar div");
    fill.style.left = Math.min(zero, end) + "%"; fill.style.width = Math.abs(end - zero) + "%";
    row.querySelector(".zero").style.left = zero + "%";
  });
}

function summary() {
  return { frames: pageLatency.length ? drawn : 0,
           median_ms: quantile(pageLatency, 0.5), p95_ms: quantile(pageLatency, 0.95) };
}
function report(final) {
  const s = summary();
  fetch("/report", { method: "POST", body: JSON.stringify({
    final, drawn, frame: lastFrame, view,
    packet_to_page_ms: { median: s.median_ms, p95: s.p95_ms, count: pageLatency.length } }) });
}

function onFrame(f) {
  const now = performance.timeOrigin + performance.now();
  keep(pageLatency, now - f.received_ms);
  keep(serverLatency, f.in_out_us);
  draw(f.sketch);
  ++drawn; lastFrame = f.frame;
  document.getElementById("state").textContent = `frame ${f.frame}: ${f.state}`;
  document.getElementById("latency").textContent =
    `packet to page   median ${quantile(pageLatency, 0.5).toFixed(2)} ms, p95 ${quantile(pageLatency, 0.95).toFixed(2)} ms\n` +
    `packet to frame  median ${quantile(serverLatency, 0.5).toFixed(0)} us\n` +
    `animation        ${f.animate_us.toFixed(0)} us`;
  showParameters(f.parameters);
}

fetch("/rig.json").then(r => r.json()).then(r => {
  rig = r;
  view = fitView(r.neutral_sketch);
  draw(r.neutral_sketch);
  const events = new EventSource("/events");
  events.onmessage = e => {
    if (stopped) return;
    onFrame(JSON.parse(e.data));
    if (stopAfter > 0 && drawn >= stopAfter) {
      stopped = true;
      events.close();
      report(true);
      document.title = "netsketch-live: stopped";
    }
  };
  events.onerror = () => { document.getElementById("state").textContent = "waiting for netsketch-live"; };
  setInterval(() => { if (!stopped && drawn > 0) report(false); }, 2000);
});
document.getElementById("calibrate").onclick = () => fetch("/calibrate", { method: "POST" });
</script>
</body></html>
)html";

}  // namespace live
