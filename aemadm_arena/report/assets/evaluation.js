"use strict";
// The evaluation page: lays out evaluation.json (embedded); text goes in with textContent only.
(function () {
  const DATA = JSON.parse(document.getElementById("evaluation-data").textContent);
  function el(tag, attrs, text) {
    const node = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
    if (text !== undefined) node.textContent = text;
    return node;
  }
  const ci = (i) => i.value.toFixed(3) + " [" + i.low.toFixed(3) + ", " + i.high.toFixed(3) + "]";
  function fill(id, header, rows) {
    const table = document.getElementById(id), head = el("tr");
    for (const h of header) head.appendChild(el("th", { scope: "col" }, h));
    table.appendChild(head);
    for (const row of rows) {
      const tr = el("tr");
      row.forEach((cell, i) => tr.appendChild(el("td", { class: i === 0 ? "label" : "" }, cell)));
      table.appendChild(tr);
    }
  }
  fill("scenarios", ["scenario", "arena", "score ratio [95% CI]", "rounds won"], DATA.scenarios.map((s) => [
    s.name, s.team_sizes[0] + " v " + s.team_sizes[1] + " " + s.formation + ": " + s.opponent + (s.teammate ? " + " + s.teammate : ""),
    ci(s.score_ratio), (100 * s.win_rate).toFixed(0) + "%"]));
  const a = DATA.aggregates;
  fill("aggregates", ["IQM", "mean", "median", "optimality gap (to 0.5)"], [[ci(a.iqm), ci(a.mean), ci(a.median), ci(a.optimality_gap)]]);
  fill("against", ["agent", "scenarios compared", "P(this > it) [95% CI]"], DATA.against.map((r) => [r.label, String(r.scenarios), ci(r.probability_of_improvement)]));
  document.body.setAttribute("data-ready", "true");
})();
