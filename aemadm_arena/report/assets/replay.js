"use strict";
// The replay player: draws a recorded round on a <canvas> in the look of the env's rgb_array render
// (aemadm_arena/envs/tank_arena/render.py). The replay is data only: numbers read from embedded JSON.
(function () {
  const REPLAY = JSON.parse(document.getElementById("replay-data").textContent);
  const TEAM = { blue: "rgb(60, 120, 230)", red: "rgb(220, 60, 60)" };
  const HUD = 28, arena = REPLAY.arena, robots = REPLAY.robots;
  const canvas = document.getElementById("arena"), ctx = canvas.getContext("2d");
  canvas.width = arena.width; canvas.height = arena.height + HUD;
  const slider = document.getElementById("scrub"), playButton = document.getElementById("play");
  const roundSelect = document.getElementById("round"), speedSelect = document.getElementById("speed");
  const status = document.getElementById("status"), panel = document.getElementById("robots");
  let roundIndex = 0, frame = 0, playing = false, timer = null;

  for (let i = 0; i < REPLAY.rounds.length; i++) {
    const r = REPLAY.rounds[i], o = document.createElement("option");
    o.value = String(i); o.textContent = "round " + r.round + " (" + (r.frames.length - 1) + " steps)";
    roundSelect.appendChild(o);
  }
  const rows = robots.map((r) => {
    const tr = document.createElement("tr");
    for (const text of [r.name, r.entrant, "", ""]) { const td = document.createElement("td"); td.textContent = text; tr.appendChild(td); }
    tr.firstChild.style.color = TEAM[r.side]; tr.firstChild.style.fontWeight = "600";
    panel.appendChild(tr);
    return tr;
  });

  const screen = (x, y) => [x, arena.height - y + HUD];
  function drawRobot(values, side, name) {
    const [x, y, heading, gun, energy, alive] = values, half = arena.robot_size / 2, [cx, cy] = screen(x, y);
    ctx.save(); ctx.translate(cx, cy); ctx.rotate(heading);
    ctx.fillStyle = alive ? TEAM[side] : "rgb(90, 90, 90)";
    ctx.beginPath(); ctx.roundRect(-half + 4, -half + 2, 2 * half - 8, 2 * half - 4, 4); ctx.fill();
    ctx.fillStyle = "rgb(20, 20, 20)";
    ctx.fillRect(-half + 4, -half + 2, 6, 2 * half - 4); ctx.fillRect(half - 10, -half + 2, 6, 2 * half - 4);
    ctx.restore();
    if (alive) {
      ctx.strokeStyle = "rgb(235, 235, 235)"; ctx.lineWidth = 3;
      ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(cx + 24 * Math.sin(gun), cy - 24 * Math.cos(gun)); ctx.stroke();
      ctx.fillStyle = "rgb(235, 235, 235)"; ctx.beginPath(); ctx.arc(cx, cy, 5, 0, 2 * Math.PI); ctx.fill();
    }
    const bar = Math.max(0, Math.min(1, energy / arena.initial_energy));
    ctx.fillStyle = "rgb(60, 60, 60)"; ctx.fillRect(cx - half, cy - half - 9, 2 * half, 4);
    ctx.fillStyle = bar > 0.3 ? "rgb(80, 220, 100)" : "rgb(240, 160, 40)"; ctx.fillRect(cx - half, cy - half - 9, Math.floor(2 * half * bar), 4);
    ctx.fillStyle = "rgb(230, 230, 230)"; ctx.font = "12px sans-serif"; ctx.textAlign = "center";
    ctx.fillText(name + " " + energy.toFixed(0), cx, cy + half + 14);
  }

  function draw() {
    const r = REPLAY.rounds[roundIndex], f = r.frames[frame];
    ctx.fillStyle = "rgb(24, 26, 30)"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.strokeStyle = "rgb(38, 41, 47)"; ctx.lineWidth = 1;
    for (let gx = 0; gx < arena.width; gx += 100) { ctx.beginPath(); ctx.moveTo(gx + 0.5, HUD); ctx.lineTo(gx + 0.5, canvas.height); ctx.stroke(); }
    for (let gy = 0; gy < arena.height; gy += 100) { const [, sy] = screen(0, gy); ctx.beginPath(); ctx.moveTo(0, sy + 0.5); ctx.lineTo(arena.width, sy + 0.5); ctx.stroke(); }
    ctx.fillStyle = "rgb(250, 220, 90)";
    for (const [bx, by, power] of f.bullets) { const [sx, sy] = screen(bx, by); ctx.beginPath(); ctx.arc(sx, sy, Math.max(2, Math.floor(1 + power)), 0, 2 * Math.PI); ctx.fill(); }
    f.robots.forEach((values, i) => drawRobot(values, robots[i].side, robots[i].name));
    ctx.fillStyle = "rgb(14, 15, 18)"; ctx.fillRect(0, 0, canvas.width, HUD);
    ctx.fillStyle = "rgb(230, 230, 230)"; ctx.font = "14px sans-serif"; ctx.textAlign = "left";
    const scores = f.robots.map((v, i) => robots[i].name + ": " + v[6].toFixed(0)).join("   ");
    ctx.fillText("round " + r.round + "  step " + frame + "   " + scores, 8, 19);
    f.robots.forEach((v, i) => { rows[i].children[2].textContent = v[4].toFixed(1); rows[i].children[3].textContent = v[6].toFixed(1); });
    const last = frame === r.frames.length - 1;
    const result = last ? (r.winner ? "; " + r.winner + " won" : "; no winner") : "";
    status.textContent = "step " + frame + " of " + (r.frames.length - 1) + result;
    canvas.setAttribute("aria-label", "round " + r.round + ", step " + frame + ": " + scores);
    slider.value = String(frame);
    document.body.setAttribute("data-frame", String(frame));
  }

  function setRound(i) { roundIndex = i; frame = 0; slider.max = String(REPLAY.rounds[i].frames.length - 1); draw(); }
  function go(to) { frame = Math.max(0, Math.min(REPLAY.rounds[roundIndex].frames.length - 1, to)); draw(); if (frame === REPLAY.rounds[roundIndex].frames.length - 1) pause(); }
  function pause() { playing = false; clearInterval(timer); timer = null; playButton.textContent = "play"; playButton.setAttribute("aria-pressed", "false"); }
  function play() {
    if (frame === REPLAY.rounds[roundIndex].frames.length - 1) frame = 0;
    playing = true; playButton.textContent = "pause"; playButton.setAttribute("aria-pressed", "true");
    timer = setInterval(() => go(frame + 1), 1000 / (30 * Number(speedSelect.value)));
  }
  playButton.addEventListener("click", () => (playing ? pause() : play()));
  document.getElementById("back").addEventListener("click", () => { pause(); go(frame - 1); });
  document.getElementById("forward").addEventListener("click", () => { pause(); go(frame + 1); });
  document.getElementById("end").addEventListener("click", () => { pause(); go(Infinity); });
  slider.addEventListener("input", () => { pause(); go(Number(slider.value)); });
  speedSelect.addEventListener("change", () => { if (playing) { pause(); play(); } });
  roundSelect.addEventListener("change", () => { pause(); setRound(Number(roundSelect.value)); });
  document.addEventListener("keydown", (event) => {
    if (event.target instanceof HTMLSelectElement || event.target instanceof HTMLInputElement) return;
    if (event.key === " ") { event.preventDefault(); playing ? pause() : play(); }
    else if (event.key === "ArrowRight") { pause(); go(frame + 1); }
    else if (event.key === "ArrowLeft") { pause(); go(frame - 1); }
  });
  setRound(0);
  document.body.setAttribute("data-ready", "true");
})();
