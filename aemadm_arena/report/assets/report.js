"use strict";
// The tournament page: every number is read from the embedded JSON (the leaderboard's), nothing computed
// but layout. Text goes in with textContent only, so a label can never become markup.
(function () {
  const DATA = JSON.parse(document.getElementById("report-data").textContent);
  const board = DATA.board;
  const PALETTE = ["#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#000000", "#F0E442"];
  const SVGNS = "http://www.w3.org/2000/svg";

  function el(tag, attrs, text) {
    const node = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
    if (text !== undefined) node.textContent = text;
    return node;
  }
  function svg(tag, attrs) {
    const node = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
    return node;
  }
  function fmt(x, digits) { return x === null || x === undefined ? "-" : Number(x).toFixed(digits); }
  function ci(stat, digits) {
    if (!stat) return "-";
    const mid = stat.mean !== undefined ? stat.mean : stat.elo;
    const range = stat.low === null || stat.low === undefined ? "" : " [" + fmt(stat.low, digits) + ", " + fmt(stat.high, digits) + "]";
    return fmt(mid, digits) + range;
  }

  // -- leaderboard ---------------------------------------------------------------------------------
  // ratings compare within a connected group only: with several groups a rank carries its group's letter;
  // an entrant with no match yet has no rank, rating or score ratio (shown "-", sorted last)
  const severalGroups = board.entrants.some((e) => e.group);
  function groupName(g) { let name = ""; for (g += 1; g; g = Math.floor((g - 1) / 26)) name = String.fromCharCode(65 + ((g - 1) % 26)) + name; return name; }
  function rankText(e) { return e.rank === null || e.rank === undefined ? "-" : (severalGroups ? groupName(e.group) : "") + e.rank; }
  function mean(stat) { return stat ? stat.mean : null; }
  const COLUMNS = [
    { key: "rank", title: "rank", value: (e) => e.rank, text: rankText },
    { key: "label", title: "entrant", value: (e) => e.label, text: (e) => e.label },
    { key: "rating", title: "rating (Elo)", value: (e) => e.rating.elo, text: (e) => ci(e.rating, 0), bar: true },
    { key: "per_robot", title: "score ratio per robot", value: (e) => mean(e.score_ratio_per_robot), text: (e) => ci(e.score_ratio_per_robot, 3) },
    { key: "eq28", title: "score ratio (Eq 28)", value: (e) => mean(e.score_ratio), text: (e) => fmt(mean(e.score_ratio), 3) },
    { key: "wins", title: "wins", value: (e) => e.wins, text: (e) => String(e.wins) },
    { key: "draws", title: "draws", value: (e) => e.draws, text: (e) => String(e.draws) },
    { key: "losses", title: "losses", value: (e) => e.losses, text: (e) => String(e.losses) },
    { key: "win_rate", title: "win rate", value: (e) => e.win_rate, text: (e) => fmt(e.win_rate, 3) },
    { key: "matches", title: "matches", value: (e) => e.matches, text: (e) => String(e.matches) },
    { key: "rounds", title: "rounds", value: (e) => e.rounds, text: (e) => String(e.rounds) },
  ];
  const ratings = board.entrants.map((e) => [e.rating.low, e.rating.high, e.rating.elo]).flat().filter((x) => x !== null);
  const lo = Math.min(...ratings, 0), hi = Math.max(...ratings, 0);

  function ratingBar(e) {
    if (e.rating.elo === null) return document.createTextNode("");
    const w = 120, h = 14, x = (v) => ((v - lo) / (hi - lo || 1)) * (w - 8) + 4;
    const s = svg("svg", { width: w, height: h, class: "bar", role: "img", "aria-label": "rating interval " + ci(e.rating, 0) });
    s.appendChild(svg("line", { x1: x(0), x2: x(0), y1: 0, y2: h, stroke: "#bbbbbb" }));
    if (e.rating.low !== null) s.appendChild(svg("line", { x1: x(e.rating.low), x2: x(e.rating.high), y1: h / 2, y2: h / 2, stroke: "#0072B2", "stroke-width": 3 }));
    s.appendChild(svg("circle", { cx: x(e.rating.elo), cy: h / 2, r: 4, fill: "#1b1d21" }));
    return s;
  }

  let sortKey = "rank", sortDir = 1;
  function renderBoard() {
    const table = document.getElementById("leaderboard");
    table.replaceChildren();
    const head = el("tr");
    for (const c of COLUMNS) {
      const th = el("th", { scope: "col", "data-key": c.key });
      if (c.key === sortKey) th.setAttribute("aria-sort", sortDir > 0 ? "ascending" : "descending");
      const b = el("button", { type: "button" }, c.title);
      b.addEventListener("click", () => {
        sortDir = sortKey === c.key ? -sortDir : (c.key === "rank" || c.key === "label" ? 1 : -1); sortKey = c.key; renderBoard();
        // the table was drawn anew: give the focus back to this column's new button, so Enter sorts again
        document.querySelector('#leaderboard th[data-key="' + c.key + '"] button').focus();
      });
      th.appendChild(b);
      head.appendChild(th);
    }
    const thead = el("thead"); thead.appendChild(head); table.appendChild(thead);
    const column = COLUMNS.find((c) => c.key === sortKey);
    const order = new Map(board.entrants.map((e, i) => [e, i]));  // the board's own standing breaks ties
    const rows = board.entrants.slice().sort((a, b) => {
      const x = column.value(a), y = column.value(b);
      if ((x === null) !== (y === null)) return x === null ? 1 : -1;  // nothing to show: last either way
      return (x < y ? -1 : x > y ? 1 : 0) * sortDir || order.get(a) - order.get(b);
    });
    const tbody = el("tbody");
    for (const e of rows) {
      const tr = el("tr", { "data-entrant": e.label });
      for (const c of COLUMNS) {
        const td = el("td", { "data-key": c.key, class: c.key === "label" ? "label" : "" });
        if (c.bar) { td.appendChild(ratingBar(e)); td.appendChild(document.createTextNode(" " + c.text(e))); }
        else td.textContent = c.text(e);
        tr.appendChild(td);
      }
      tbody.appendChild(tr);
    }
    table.appendChild(tbody);
  }

  // -- cross table ------------------------------------------------------------------------------------
  // a colour-blind-safe diverging scale: orange (row scores less) - light grey (even) - blue (row scores more)
  const LOW = [179, 88, 6], MID = [247, 247, 247], HIGH = [33, 102, 172];
  function heat(v) {
    const t = Math.max(0, Math.min(1, v));
    const [a, b, u] = t < 0.5 ? [LOW, MID, t / 0.5] : [MID, HIGH, (t - 0.5) / 0.5];
    const c = a.map((x, i) => Math.round(x + (b[i] - x) * u));
    return { css: "rgb(" + c.join(", ") + ")", dark: 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2] < 128 };
  }
  function renderCross() {
    const labels = board.entrants.map((e) => e.label);
    const cells = {};
    for (const c of board.cross_table) cells[c.entrant + "\u0000" + c.opponent] = c;
    const table = document.getElementById("cross-table");
    const head = el("tr"); head.appendChild(el("th", { scope: "col" }, "row vs column"));
    for (const l of labels) head.appendChild(el("th", { scope: "col" }, l));
    const thead = el("thead"); thead.appendChild(head); table.appendChild(thead);
    const tbody = el("tbody");
    for (const row of labels) {
      const tr = el("tr"); tr.appendChild(el("th", { scope: "row" }, row));
      for (const col of labels) {
        const cell = cells[row + "\u0000" + col];
        if (row === col || !cell) { tr.appendChild(el("td", { class: "self" }, row === col ? "" : "-")); continue; }
        const value = cell.score_ratio_per_robot.mean, colour = heat(value);
        const td = el("td", { class: "heat" + (colour.dark ? " dark" : ""), "data-value": String(value),
          title: row + " vs " + col + ": " + ci(cell.score_ratio_per_robot, 3) + ", " + cell.rounds + " rounds" });
        td.style.background = colour.css;
        td.textContent = fmt(value, 3);
        tr.appendChild(td);
      }
      tbody.appendChild(tr);
    }
    table.appendChild(tbody);
  }

  // -- curves (SVG) with a data table as their text alternative -----------------------------------------
  function renderCurves(id, key, yLabel, domain) {
    const figure = document.getElementById(id);
    const series = board.entrants.map((e, i) => ({ label: e.label, values: e[key] || [], colour: PALETTE[i % PALETTE.length], dash: i >= PALETTE.length ? "5 3" : "" }));
    const n = Math.max(1, ...series.map((s) => s.values.length));
    const all = series.flatMap((s) => s.values);
    const [y0, y1] = domain || [Math.min(0, ...all), Math.max(0.001, ...all)];
    const W = 640, H = 240, L = 48, B = 28, T = 8, R = 8;
    const x = (i) => L + (n === 1 ? 0.5 : i / (n - 1)) * (W - L - R), y = (v) => T + (1 - (v - y0) / (y1 - y0 || 1)) * (H - T - B);
    const s = svg("svg", { viewBox: "0 0 " + W + " " + H, width: W, height: H, class: "chart", role: "img",
      "aria-label": yLabel + " per session for " + series.length + " entrants; the table below gives the values" });
    s.appendChild(svg("line", { x1: L, x2: L, y1: T, y2: H - B, stroke: "#999" }));
    s.appendChild(svg("line", { x1: L, x2: W - R, y1: H - B, y2: H - B, stroke: "#999" }));
    for (const v of [y0, (y0 + y1) / 2, y1]) {
      const t = svg("text", { x: L - 6, y: y(v) + 4, "text-anchor": "end" }); t.textContent = v.toFixed(2); s.appendChild(t);
    }
    const tx = svg("text", { x: (W + L) / 2, y: H - 6, "text-anchor": "middle" }); tx.textContent = "session (" + board.session_rounds + " rounds each)"; s.appendChild(tx);
    for (const ser of series) {
      if (!ser.values.length) continue;
      const points = ser.values.map((v, i) => x(i) + "," + y(v)).join(" ");
      s.appendChild(svg("polyline", { points, fill: "none", stroke: ser.colour, "stroke-width": 2, "stroke-dasharray": ser.dash }));
      ser.values.forEach((v, i) => s.appendChild(svg("circle", { cx: x(i), cy: y(v), r: 3, fill: ser.colour })));
    }
    figure.insertBefore(s, figure.firstChild);
    const legend = el("div", { class: "legend" });
    for (const ser of series) { const span = el("span"); const i = el("i"); i.style.background = ser.colour; span.appendChild(i); span.appendChild(document.createTextNode(ser.label)); legend.appendChild(span); }
    figure.insertBefore(legend, s.nextSibling);
    const details = el("details"); details.appendChild(el("summary", {}, "the values as a table"));
    const table = el("table"); const head = el("tr"); head.appendChild(el("th", {}, "entrant"));
    for (let i = 0; i < n; i++) head.appendChild(el("th", {}, String(i + 1)));
    table.appendChild(head);
    for (const ser of series) { const tr = el("tr"); tr.appendChild(el("td", { class: "label" }, ser.label)); for (let i = 0; i < n; i++) tr.appendChild(el("td", {}, fmt(ser.values[i], 3))); table.appendChild(tr); }
    details.appendChild(table); figure.appendChild(details);
  }

  // -- matches and their replays ------------------------------------------------------------------------
  function renderMatches() {
    const table = document.getElementById("matches");
    const head = el("tr");
    for (const t of ["blue", "red", "seed", "rounds", "replay"]) head.appendChild(el("th", { scope: "col", class: "label" }, t));
    table.appendChild(head);
    for (const m of DATA.matches) {
      const tr = el("tr");
      for (const v of [m.blue, m.red, String(m.seed), String(m.rounds)]) tr.appendChild(el("td", { class: "label" }, v));
      const td = el("td", { class: "label" });
      if (m.replay) td.appendChild(el("a", { href: m.replay }, "watch " + m.recorded + " round" + (m.recorded === 1 ? "" : "s")));
      else td.textContent = "not recorded";
      tr.appendChild(td); table.appendChild(tr);
    }
  }

  renderBoard();
  renderCross();
  renderCurves("sessions", "sessions", "score ratio per robot", [0, 1]);
  renderCurves("fluctuation", "fluctuation", "fluctuation");
  renderMatches();
  document.body.setAttribute("data-ready", "true");
})();
