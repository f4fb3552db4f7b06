"use strict";
// The range view: one tile per pad, pushed over /ws, judged again every 200 ms on this clock.
(() => {
  const T = TIPOFF;
  const grid = document.getElementById("pads");
  const empty = document.getElementById("empty");
  const conn = document.getElementById("conn");
  const siteEl = document.getElementById("site");
  const tiles = new Map();
  let snapshot = null;
  let receivedAt = 0;

  const link = T.connect("/ws", (m, at) => {
    if (m && m.type === "pads" && Array.isArray(m.pads)) {
      snapshot = m;
      receivedAt = at;
      render();
    }
  }, (up) => { T.setConn(conn, up, snapshot && snapshot.link); render(); });

  function fact(dl, label, cls) {
    dl.appendChild(T.el("dt", null, label));
    const dd = T.el("dd", cls);
    dl.appendChild(dd);
    return dd;
  }

  function makeTile(pad) {
    const root = T.el("article", "tile no-data");
    root.dataset.pad = pad;
    const head = T.el("header");
    const h2 = T.el("h2");
    const a = T.el("a", null, pad);
    a.href = "/pad/" + encodeURIComponent(pad);
    h2.appendChild(a);
    head.appendChild(h2);
    const age = T.el("span", "age", "");
    head.appendChild(age);
    root.appendChild(head);
    const verdict = T.el("div", "verdict", "NO DATA");
    root.appendChild(verdict);
    const reasons = T.el("ul", "reasons");
    root.appendChild(reasons);
    const card = T.el("p", "card-note");
    card.hidden = true;
    root.appendChild(card);
    const dl = T.el("dl", "facts");
    const parts = {
      root, age, verdict, reasons, card,
      tilt: fact(dl, "Tilt", "tilt"),
      azimuth: fact(dl, "Toward", "azimuth"),
      gust: fact(dl, "Gust / critical", "gust"),
      wind: fact(dl, "Wind", "wind"),
      rocket: fact(dl, "Rocket", "rocket"),
      motor: fact(dl, "Motor", "motor"),
    };
    const bar = T.el("div", "bar-gauge");
    parts.fill = T.el("div", "fill");
    parts.mark = T.el("div", "mark");
    bar.appendChild(parts.fill);
    bar.appendChild(parts.mark);
    dl.insertBefore(bar, parts.wind.previousSibling);
    bar.classList.add("span2");
    root.appendChild(dl);
    return parts;
  }

  function update(parts, p) {
    const j = T.judge(p, receivedAt, link);
    parts.root.className = "tile " + j.state;
    parts.root.dataset.state = j.state;
    parts.root.dataset.seq = p.seq === null || p.seq === undefined ? "" : String(p.seq);
    parts.verdict.textContent = T.LABEL[j.state];
    T.setReasons(parts.reasons, j.state === "go" ? [] : j.reasons);
    parts.age.textContent = j.age === null ? "no advice" : "advice " + j.age.toFixed(1) + " s old";
    parts.tilt.textContent = T.fmt(p.tilt_deg, 1, "°");
    parts.tilt.dataset.value = T.num(p.tilt_deg) ? String(p.tilt_deg) : "";
    parts.azimuth.textContent = T.bearing(p.tilt_azimuth_deg);
    parts.azimuth.dataset.value = T.num(p.tilt_azimuth_deg) ? String(p.tilt_azimuth_deg) : "";
    parts.gust.textContent = T.fmt(p.gust_mps, 1, "") + " / " + T.fmt(p.critical_wind_mps, 1, " m/s");
    const wind = T.num(p.wind_speed_mps) ? T.fmt(p.wind_speed_mps, 1, " m/s") + " from " + T.bearing(p.wind_from_deg) : "—";
    parts.wind.textContent = wind;
    parts.rocket.textContent = p.rocket || "—";
    parts.motor.textContent = T.motorName(p);
    const note = T.cardNote(p);
    parts.card.hidden = !note;
    parts.card.className = "card-note" + (note ? " " + note.cls : "");
    parts.card.textContent = note ? note.text : "";
    const top = Math.max(p.critical_wind_mps || 0, p.site_limit_mps || 0, p.gust_mps || 0) * 1.25 || 1;
    parts.fill.style.width = (100 * Math.min(1, (p.gust_mps || 0) / top)).toFixed(1) + "%";
    parts.mark.style.left = "calc(" + (100 * Math.min(1, (p.critical_wind_mps || 0) / top)).toFixed(1) + "% - 2px)";
  }

  function render() {
    if (!snapshot) return;
    if (snapshot.site) siteEl.textContent = snapshot.site;
    const seen = new Set();
    for (const p of snapshot.pads) {
      if (typeof p.pad !== "string" || !T.PAD_RE.test(p.pad)) continue;
      seen.add(p.pad);
      let parts = tiles.get(p.pad);
      if (!parts) {
        parts = makeTile(p.pad);
        tiles.set(p.pad, parts);
        grid.appendChild(parts.root);
      }
      update(parts, p);
    }
    for (const [pad, parts] of tiles) {
      if (!seen.has(pad)) { parts.root.remove(); tiles.delete(pad); }
    }
    empty.hidden = tiles.size > 0;
  }

  setInterval(() => {
    T.setConn(conn, link.up() && link.ageS() <= T.LINK_LOST_S, snapshot && snapshot.link);
    render();
  }, 200);
})();
