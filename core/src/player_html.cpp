#include "player_html.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace swarmform {

namespace {

// The page. `__DATA__` is replaced by the run as JSON. With #selftest in the address, the page
// checks itself after loading (the canvas shows something, the slider moves the robots) and
// writes the verdict into <pre id="selftest"> and the title, for the browser test in CI.
const char* kPage = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>swarmform player</title>
<style>
body{font-family:sans-serif;margin:12px;background:#fafafa;color:#222}
#wrap{display:flex;gap:16px;align-items:flex-start}
canvas{background:#fff;border:1px solid #ccc}
#side{min-width:230px;font-size:13px}
#side td{padding:1px 6px}
#controls{margin:8px 0;display:flex;gap:8px;align-items:center}
#slider{width:520px}
.sw{display:inline-block;width:10px;height:10px;margin-right:4px}
</style></head><body>
<h3 id="heading">swarmform</h3>
<div id="wrap"><div>
<canvas id="view" width="720" height="720"></canvas>
<div id="controls"><button id="play">Play</button>
<label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option><option>8</option><option>16</option></select>x</label>
<input id="slider" type="range" min="0" value="0"><span id="clock"></span></div>
</div><div id="side"><table id="metrics"></table><div id="legend"></div></div></div>
<pre id="selftest"></pre>
<script id="run-data" type="application/json">__DATA__</script>
<script>
"use strict";
const run = JSON.parse(document.getElementById("run-data").textContent);
const canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
const slider = document.getElementById("slider"), clock = document.getElementById("clock");
const playButton = document.getElementById("play"), speedBox = document.getElementById("speed");
const n = run.group_of.length, frames = run.frames.length, steps = run.steps;
const ws = run.workspace, span = Math.max(ws.max[0] - ws.min[0], ws.max[1] - ws.min[1]);
const pad = 24, scale = (canvas.width - 2 * pad) / span;
const X = x => pad + (x - ws.min[0]) * scale, Y = y => canvas.height - pad - (y - ws.min[1]) * scale;
slider.max = frames - 1;
document.getElementById("heading").textContent =
  run.scenario + " (" + run.metrics.method + ", " + n + " robots, " + run.group_goals.length + " groups)";
const m = run.metrics, rows = [["formed", m.formed ? "yes" : "no"], ["steps", m.steps],
  ["makespan", (+m.sim_time_s).toFixed(2) + " s"], ["total distance", (+m.total_distance).toFixed(2)],
  ["min robot distance", m.min_robot_distance === null ? "-" : (+m.min_robot_distance).toFixed(3)],
  ["2r", (2 * run.radius).toFixed(3)], ["frames", frames + (run.every > 1 ? " (every " + run.every + " steps)" : "")]];
document.getElementById("metrics").innerHTML = rows.map(r => "<tr><td>" + r[0] + "</td><td>" + r[1] + "</td></tr>").join("");
document.getElementById("legend").innerHTML = run.colours.map((c, g) =>
  "<div><span class='sw' style='background:" + c + "'></span>group " + g + " (" + run.group_goals[g].length + ")</div>").join("");
let frame = 0, playing = false, last = 0, carry = 0;
// What does not move (workspace, obstacles, goals) is drawn once, then copied under each frame.
const still = document.createElement("canvas");
still.width = canvas.width; still.height = canvas.height;
(() => {
  const c = still.getContext("2d");
  c.fillStyle = "#fff"; c.fillRect(0, 0, still.width, still.height);
  c.strokeStyle = "#000"; c.strokeRect(X(ws.min[0]), Y(ws.max[1]), (ws.max[0] - ws.min[0]) * scale, (ws.max[1] - ws.min[1]) * scale);
  c.fillStyle = "#9e9e9e";
  for (const o of run.obstacles) { c.beginPath(); c.arc(X(o.center[0]), Y(o.center[1]), o.radius * scale, 0, 2 * Math.PI); c.fill(); }
  const gr = Math.max(1.5, 0.3 * run.radius * scale);
  run.group_goals.forEach((goals, g) => {
    c.fillStyle = run.colours[g]; c.beginPath();
    for (const q of goals) { c.moveTo(X(q[0]) + gr, Y(q[1])); c.arc(X(q[0]), Y(q[1]), gr, 0, 2 * Math.PI); }
    c.fill();
  });
})();
// The robots of each group as one path, filled once: thousands of robots in a few calls.
const members = run.group_goals.map(() => []);
run.group_of.forEach((g, i) => members[g].push(i));
function draw(k) {
  ctx.drawImage(still, 0, 0);
  const rr = Math.max(1, run.radius * scale), p = run.frames[k], small = rr < 2;
  ctx.globalAlpha = 0.75;
  members.forEach((robots, g) => {
    ctx.beginPath();
    for (const i of robots) {
      const x = X(p[2 * i]), y = Y(p[2 * i + 1]);
      if (small) ctx.rect(x - rr, y - rr, 2 * rr, 2 * rr);
      else { ctx.moveTo(x + rr, y); ctx.arc(x, y, rr, 0, 2 * Math.PI); }
    }
    ctx.fillStyle = run.colours[g]; ctx.fill();
    if (rr > 3) { ctx.globalAlpha = 1; ctx.strokeStyle = "#000"; ctx.stroke(); ctx.globalAlpha = 0.75; }
  });
  ctx.globalAlpha = 1;
  clock.textContent = " t = " + (steps[k] * run.dt).toFixed(2) + " s, step " + steps[k];
}
function show(k) { frame = Math.max(0, Math.min(frames - 1, k)); slider.value = frame; draw(frame); }
// Playing: simulated time runs at `speed` x wall time; the frame shown is the last one kept
// at or before it (frames may be every k-th step).
let simTime = 0;
function tick(now) {
  if (!playing) return;
  simTime += (now - last) / 1000 * (+speedBox.value); last = now;
  let next = frame;
  while (next < frames - 1 && steps[next + 1] * run.dt <= simTime) ++next;
  if (next !== frame) show(next);
  if (frame >= frames - 1) { playing = false; playButton.textContent = "Play"; return; }
  requestAnimationFrame(tick);
}
playButton.onclick = () => {
  playing = !playing; playButton.textContent = playing ? "Pause" : "Play";
  if (playing) { if (frame >= frames - 1) show(0); last = performance.now(); simTime = steps[frame] * run.dt; requestAnimationFrame(tick); }
};
slider.oninput = () => show(+slider.value);
show(0);
window.swarmform = {frames, robots: n, steps, show, draw};
if (location.hash === "#selftest") {
  const inked = () => { const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data; let c = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250) ++c; return c; };
  const signature = () => { const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data; let h = 0;
    for (let i = 0; i < d.length; i += 4) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1000000007; return h; };
  slider.value = 0; slider.oninput(); const ink0 = inked(), sig0 = signature();
  const before = [run.frames[0][0], run.frames[0][1]];
  slider.value = frames - 1; slider.oninput(); const sig1 = signature();
  const after = [run.frames[frame][0], run.frames[frame][1]];
  const t0 = performance.now();
  for (let k = 0; k < 30; ++k) draw(Math.floor(k * (frames - 1) / 29));
  const msPerFrame = (performance.now() - t0) / 30;
  show(frames - 1);
  const result = {pass: ink0 > 1000 && sig0 !== sig1 && frame === frames - 1, frames, every: run.every,
                  last_step: steps[frames - 1], ms_per_frame: +msPerFrame.toFixed(2),
                  fps: Math.round(1000 / Math.max(msPerFrame, 1e-3)),
                  robots: n, inked: ink0, slider_changes_picture: sig0 !== sig1,
                  robot0_moved: before[0] !== after[0] || before[1] !== after[1]};
  document.getElementById("selftest").textContent = "SELFTEST " + JSON.stringify(result);
  document.title = (result.pass ? "PASS" : "FAIL") + " swarmform player";
}
</script></body></html>
)HTML";

}  // namespace

std::string player_html(const RunRecord& run) {
  const std::size_t n = run.group_of.size();
  // Frames shown: every stride-th kept frame, and always the last.
  std::size_t stride = 1;
  while (n * ((run.frames.size() + stride - 1) / stride) > kPlayerMaxPositions) ++stride;
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < run.frames.size(); k += stride) shown.push_back(k);
  if (shown.back() != run.frames.size() - 1) shown.push_back(run.frames.size() - 1);
  std::vector<int> steps;
  for (std::size_t k : shown) steps.push_back(run.frame_steps[k]);
  nlohmann::json d;
  d["scenario"] = run.scenario;
  d["workspace"] = {{"min", {run.workspace.min.x(), run.workspace.min.y()}},
                    {"max", {run.workspace.max.x(), run.workspace.max.y()}}};
  d["radius"] = run.radius;
  d["dt"] = run.dt;
  d["steps"] = steps;
  d["every"] = steps.size() > 1 ? steps[1] - steps[0] : 1;
  d["group_of"] = run.group_of;
  d["metrics"] = run.metrics;
  auto obstacles = nlohmann::json::array();
  for (const auto& o : run.obstacles)
    obstacles.push_back({{"center", {o.center.x(), o.center.y()}}, {"radius", o.radius}});
  d["obstacles"] = obstacles;
  auto goals = nlohmann::json::array();
  auto colours = nlohmann::json::array();
  for (std::size_t g = 0; g < run.group_goals.size(); ++g) {
    auto gs = nlohmann::json::array();
    for (const auto& q : run.group_goals[g]) gs.push_back({q.x(), q.y()});
    goals.push_back(gs);
    colours.push_back(group_colour(static_cast<int>(g)));
  }
  d["group_goals"] = goals;
  d["colours"] = colours;
  // Frames as flat [x0, y0, x1, y1, ...], rounded to 1e-3 to keep the file small.
  fmt::memory_buffer frames;
  auto out = std::back_inserter(frames);
  fmt::format_to(out, "[");
  for (std::size_t s = 0; s < shown.size(); ++s) {
    const Points& p = run.frames[shown[s]];
    fmt::format_to(out, "{}[", s ? "," : "");
    for (std::size_t i = 0; i < n; ++i)
      fmt::format_to(out, "{}{:.3f},{:.3f}", i ? "," : "", p[i].x(), p[i].y());
    fmt::format_to(out, "]");
  }
  fmt::format_to(out, "]");
  d["frames"] = "__FRAMES__";
  std::string data = d.dump();
  data.replace(data.find("\"__FRAMES__\""), 12, std::string_view(frames.data(), frames.size()));
  // The JSON sits inside <script>: keep "</" from closing it.
  for (std::size_t at = 0; (at = data.find("</", at)) != std::string::npos; at += 3)
    data.replace(at, 2, "<\\/");
  std::string page = kPage;
  page.replace(page.find("__DATA__"), 8, data);
  return page;
}

}  // namespace swarmform
