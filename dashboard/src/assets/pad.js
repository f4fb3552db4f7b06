"use strict";
// One pad: compass rose, gauge, wind chart, 3DOF preview and inputs, pushed over /ws/pad/<pad>.
(() => {
  const T = TIPOFF;
  const S = T.svg;
  const pad = decodeURIComponent(location.pathname.split("/")[2] || "");
  const conn = document.getElementById("conn");
  document.getElementById("pad").textContent = pad;
  document.title = "tipoff · " + pad;
  let data = null;
  let receivedAt = 0;
  if (!T.PAD_RE.test(pad)) {
    document.getElementById("verdict").textContent = "NO DATA";
    T.setReasons(document.getElementById("reasons"), ["not a pad name"]);
    return;
  }
  const link = T.connect("/ws/pad/" + encodeURIComponent(pad), (m, at) => {
    if (m && m.type === "pad" && m.pad === pad) {
      data = m;
      receivedAt = at;
      render();
    }
  }, (up) => { T.setConn(conn, up, data && data.link); render(); });

  // x right, y down; bearing clockwise from north.
  function polar(r, deg) {
    const a = (deg * Math.PI) / 180;
    return [r * Math.sin(a), -r * Math.cos(a)];
  }

  function drawCompass(p, j) {
    const g = document.getElementById("compass");
    T.clear(g);
    // The rose inside R; the wind arrow outside it (pointing in at the rim), the lean inside
    // the cardinal letters' ring, so neither hides a letter; the letters drawn last, on top.
    const R = 100;
    g.appendChild(S("circle", { cx: 0, cy: 0, r: R, class: "ring" }));
    for (let d = 0; d < 360; d += 10) {
      const long = d % 30 === 0;
      const [x1, y1] = polar(R, d);
      const [x2, y2] = polar(R - (long ? 14 : 7), d);
      g.appendChild(S("line", { x1, y1, x2, y2, class: "tick" }));
    }
    // Tilt rings: 2.5, 5, 7.5 and 10 degrees of lean (a lean past 10 degrees ends at the last).
    const maxTilt = 10;
    const rMax = R - 48;
    for (const t of [2.5, 5, 7.5, 10]) {
      const r = (t / maxTilt) * rMax;
      g.appendChild(S("circle", { cx: 0, cy: 0, r, class: "grid-line" }));
      const [tx, ty] = polar(r + 2, 135);
      g.appendChild(S("text", { x: tx, y: ty + 9, class: "small" }, t + "°"));
    }
    if (T.num(p.wind_from_deg)) {
      // Wind: an arrow from outside the rim toward the centre, from where it blows; its tip
      // just inside the rim, among the ticks.
      const from = p.wind_from_deg;
      const wind = S("g", { id: "wind-arrow", class: "wind-arrow" });
      const [x1, y1] = polar(R + 28, from);
      const [x2, y2] = polar(R + 10, from);
      wind.appendChild(S("line", { x1, y1, x2, y2, class: "wind-arrow" }));
      const [hx, hy] = polar(R - 4, from);
      const [lx, ly] = polar(R + 12, from - 7);
      const [rx, ry] = polar(R + 12, from + 7);
      wind.appendChild(S("polygon", { points: `${hx},${hy} ${lx},${ly} ${rx},${ry}`, class: "wind-arrow" }));
      g.appendChild(wind);
    }
    if (T.num(p.tilt_deg) && T.num(p.tilt_azimuth_deg)) {
      // The launcher's lean: from the pad toward the azimuth, its length the tilt.
      const len = Math.max(12, Math.min(1, p.tilt_deg / maxTilt) * rMax);
      const az = p.tilt_azimuth_deg;
      const [x, y] = polar(len - 8, az);
      g.appendChild(S("line", { x1: 0, y1: 0, x2: x, y2: y, class: "lean-line", id: "lean-line" }));
      const [hx, hy] = polar(len + 8, az);
      const [lx, ly] = polar(len - 10, az - 900 / Math.max(len, 20));
      const [rx, ry] = polar(len - 10, az + 900 / Math.max(len, 20));
      g.appendChild(S("polygon", { points: `${hx},${hy} ${lx},${ly} ${rx},${ry}`, class: "lean-head" }));
    }
    g.appendChild(S("circle", { cx: 0, cy: 0, r: 5, fill: "#000" }));
    for (const [d, name] of [[0, "N"], [90, "E"], [180, "S"], [270, "W"]]) {
      const [x, y] = polar(R - 28, d);
      g.appendChild(S("text", { x, y: y + 7, "text-anchor": "middle", class: "cardinal", "data-point": name }, name));
    }
    document.getElementById("wind-from").textContent = T.bearing(p.wind_from_deg);
    document.getElementById("lean-to").textContent = T.bearing(p.tilt_azimuth_deg);
    document.getElementById("tilt").textContent = T.fmt(p.tilt_deg, 1, "°");
  }

  function drawGauge(p) {
    const g = document.getElementById("gauge");
    T.clear(g);
    const x0 = 10, w = 380, y0 = 30, h = 34;
    const gust = T.num(p.gust_mps) ? p.gust_mps : 0;
    const crit = T.num(p.critical_wind_mps) ? p.critical_wind_mps : null;
    const limit = T.num(p.site_limit_mps) ? p.site_limit_mps : null;
    const top = Math.ceil(Math.max(crit || 0, limit || 0, gust, 1) * 1.25);
    const X = (v) => x0 + (w * Math.min(v, top)) / top;
    g.appendChild(S("rect", { x: x0, y: y0, width: w, height: h, class: "gauge-track" }));
    const over = crit !== null && gust >= crit;
    g.appendChild(S("rect", { x: x0, y: y0, width: X(gust) - x0, height: h, class: "gauge-fill" + (over ? " over" : ""), id: "gauge-fill" }));
    if (crit !== null) {
      g.appendChild(S("line", { x1: X(crit), y1: y0 - 8, x2: X(crit), y2: y0 + h + 8, class: "critical" }));
      g.appendChild(S("text", { x: X(crit), y: y0 + h + 26, "text-anchor": "middle", class: "label" }, "critical " + crit.toFixed(1)));
    }
    if (limit !== null) {
      g.appendChild(S("line", { x1: X(limit), y1: y0 - 8, x2: X(limit), y2: y0 + h + 8, class: "limit" }));
      g.appendChild(S("text", { x: X(limit), y: y0 - 12, "text-anchor": "middle", class: "label" }, "site limit " + limit.toFixed(1)));
    }
    g.appendChild(S("text", { x: x0, y: 18, class: "big" }, "gust " + T.fmt(p.gust_mps, 1, " m/s")));
  }

  function niceStep(span) {
    const raw = span / 5;
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * mag >= raw) return m * mag;
    return 10 * mag;
  }

  function axes(g, box, xr, yr, xlabel, ylabel) {
    const [L, Tp, W, H] = box;
    const X = (v) => L + ((v - xr[0]) / (xr[1] - xr[0])) * W;
    const Y = (v) => Tp + H - ((v - yr[0]) / (yr[1] - yr[0])) * H;
    const ys = niceStep(yr[1] - yr[0]);
    for (let v = Math.ceil(yr[0] / ys) * ys; v <= yr[1] + 1e-9; v += ys) {
      g.appendChild(S("line", { x1: L, y1: Y(v), x2: L + W, y2: Y(v), class: "grid-line" }));
      g.appendChild(S("text", { x: L - 6, y: Y(v) + 5, "text-anchor": "end", class: "label" }, String(+v.toFixed(2))));
    }
    const xs = xr.step || niceStep(xr[1] - xr[0]);
    for (let v = Math.ceil(xr[0] / xs) * xs; v <= xr[1] + 1e-9; v += xs) {
      g.appendChild(S("line", { x1: X(v), y1: Tp, x2: X(v), y2: Tp + H, class: "grid-line" }));
      g.appendChild(S("text", { x: X(v), y: Tp + H + 18, "text-anchor": "middle", class: "label" }, xr.fmt ? xr.fmt(v) : String(+v.toFixed(2))));
    }
    g.appendChild(S("rect", { x: L, y: Tp, width: W, height: H, class: "axis" }));
    g.appendChild(S("text", { x: L + W / 2, y: Tp + H + 38, "text-anchor": "middle", class: "label" }, xlabel));
    g.appendChild(S("text", { x: 14, y: Tp + H / 2, "text-anchor": "middle", class: "label", transform: `rotate(-90 14 ${Tp + H / 2})` }, ylabel));
    return [X, Y];
  }

  function drawChart(d) {
    const g = document.getElementById("chart");
    T.clear(g);
    const hist = Array.isArray(d.history) ? d.history : [];
    // The last 10 minutes at most; a shorter history fills the width (whole minutes).
    let oldest = 60;
    for (const b of hist) oldest = Math.max(oldest, b.ago_s);
    const spanS = Math.min(600, Math.ceil(oldest / 60) * 60);
    // The axis covers every value drawn: the bins shown, the advice's gust and wind, the
    // newest sample, the critical wind and the site limit.
    let ymax = 1;
    for (const b of hist) if (b.ago_s <= spanS) ymax = Math.max(ymax, b.gust_mps, b.speed_mps);
    const w = d.wind || {};
    for (const v of [d.gust_mps, d.wind_speed_mps, w.gust_mps, w.speed_mps, d.critical_wind_mps, d.site_limit_mps]) {
      if (T.num(v)) ymax = Math.max(ymax, v);
    }
    ymax = Math.ceil(ymax * 1.1);
    g.dataset.ymaxMps = String(ymax);
    g.dataset.spanS = String(spanS);
    // The title says the span drawn.
    document.getElementById("chart-title").textContent = "Wind, last " +
      (spanS < 120 ? spanS + " s" : spanS / 60 + " minutes");
    const xr = [-spanS, 0];
    xr.step = spanS <= 60 ? 10 : spanS <= 180 ? 30 : 60;
    xr.fmt = (v) => (v === 0 ? "now" : spanS <= 180 ? v.toFixed(0) + " s" : (v / 60).toFixed(0) + " min");
    const [X, Y] = axes(g, [64, 12, 916, 228], xr, [0, ymax], "time", "m/s");
    const line = (key, cls, id) => {
      const pts = hist.filter((b) => b.ago_s <= spanS).map((b) => `${X(-b.ago_s).toFixed(1)},${Y(b[key]).toFixed(1)}`).join(" ");
      if (hist.length > 0) g.appendChild(S("polyline", { points: pts, class: cls, id }));
    };
    const hline = (v, cls, text) => {
      if (!T.num(v)) return;
      g.appendChild(S("line", { x1: X(-spanS), y1: Y(v), x2: X(0), y2: Y(v), class: cls }));
      g.appendChild(S("text", { x: X(-spanS) + 6, y: Y(v) - 5, class: "label" }, text + " " + v.toFixed(1)));
    };
    hline(d.critical_wind_mps, "critical", "critical");
    hline(d.site_limit_mps, "limit", "site limit");
    line("speed_mps", "speed", "chart-speed");
    line("gust_mps", "gust", "chart-gust");
    g.appendChild(S("text", { x: 980, y: 292, "text-anchor": "end", class: "label" }, "blue: mean, orange: gust (1 s bins)"));
  }

  function drawTrajectory(d) {
    const g = document.getElementById("trajectory");
    T.clear(g);
    const p = d.preview;
    const summary = document.getElementById("preview-summary");
    if (!p || !Array.isArray(p.points) || p.points.length < 2) {
      summary.textContent = "no preview yet";
      return;
    }
    let xmin = 0, xmax = 1, ymax = 1;
    for (const s of p.points) { xmin = Math.min(xmin, s.x_m); xmax = Math.max(xmax, s.x_m); ymax = Math.max(ymax, s.y_m); }
    // Equal metres on both axes where the box allows, so the lean reads true.
    const W = 900, H = 290;
    const span = Math.max((xmax - xmin) * (H / W), ymax) * 1.05;
    const xspan = span * (W / H);
    const xc = (xmin + xmax) / 2;
    const [X, Y] = axes(g, [80, 10, W, H], [xc - xspan / 2, xc + xspan / 2], [0, span], "downrange (m, + downwind)", "altitude (m)");
    g.appendChild(S("polyline", { points: p.points.map((s) => `${X(s.x_m).toFixed(1)},${Y(s.y_m).toFixed(1)}`).join(" "), class: "path", id: "trajectory-path" }));
    const apex = p.points.reduce((a, b) => (b.y_m > a.y_m ? b : a));
    g.appendChild(S("circle", { cx: X(apex.x_m), cy: Y(apex.y_m), r: 6, fill: "#b00000" }));
    g.appendChild(S("text", { x: X(apex.x_m) + 10, y: Y(apex.y_m) + 18, class: "label" }, "apogee " + apex.y_m.toFixed(0) + " m"));
    summary.textContent = "apogee " + T.fmt(p.apogee_m, 0, " m") + " at " + T.fmt(p.time_to_apogee_s, 1, " s") +
      ", " + T.fmt(p.downrange_m, 0, " m") + " downrange; tilt " + T.fmt(p.tilt_deg, 1, "°") + " toward " +
      T.bearing(p.tilt_azimuth_deg) + "; " + String(p.outcome || "") + "; received " + T.fmt(p.received_age_s, 1, " s") + " ago";
  }

  // Plan view, north up, metres east/north of the pad: the pad's own field (its node's status),
  // the pad, the drift line and the predicted landing point (and its ellipse when sent).
  function drawLanding(d) {
    const g = document.getElementById("landing-map");
    T.clear(g);
    const summary = document.getElementById("landing-summary");
    const l = d.landing;
    const f = d.field;
    const poly = f && Array.isArray(f.polygon_m) ? f.polygon_m.filter((p) => Array.isArray(p) && T.num(p[0]) && T.num(p[1])) : [];
    const e = l && l.ellipse && T.num(l.ellipse.semi_major_m) && T.num(l.ellipse.semi_minor_m) ? l.ellipse : null;
    // The scale: everything drawn fits in 130 of the 150 half-width.
    let extent = 10;
    if (f && T.num(f.radius_m)) extent = Math.max(extent, f.radius_m);
    for (const p of poly) extent = Math.max(extent, Math.abs(p[0]), Math.abs(p[1]));
    if (l && T.num(l.east_m) && T.num(l.north_m)) {
      extent = Math.max(extent, Math.abs(l.east_m), Math.abs(l.north_m));
      if (e && T.num(e.east_m) && T.num(e.north_m)) extent = Math.max(extent, Math.abs(e.east_m) + e.semi_major_m, Math.abs(e.north_m) + e.semi_major_m);
    }
    const k = 130 / extent;
    const X = (east) => east * k;
    const Y = (north) => -north * k;
    const outside = l && l.inside_field === false;
    const fieldClass = "field" + (outside ? " outside" : "");
    if (f && T.num(f.radius_m)) {
      g.appendChild(S("circle", { cx: 0, cy: 0, r: f.radius_m * k, class: fieldClass, id: "field-outline" }));
    } else if (poly.length >= 3) {
      g.appendChild(S("polygon", { points: poly.map((p) => `${X(p[0]).toFixed(1)},${Y(p[1]).toFixed(1)}`).join(" "), class: fieldClass, id: "field-outline" }));
    }
    // A scale bar of a round length near a quarter of the view.
    const step = niceStep(extent * 1.25);
    g.appendChild(S("line", { x1: -140, y1: 140, x2: -140 + step * k, y2: 140, class: "axis" }));
    g.appendChild(S("text", { x: -140, y: 132, class: "small" }, step + " m"));
    g.appendChild(S("text", { x: 0, y: -136, "text-anchor": "middle", class: "cardinal" }, "N"));
    if (l && T.num(l.east_m) && T.num(l.north_m)) {
      if (e) {
        const rot = T.num(e.major_bearing_deg) ? e.major_bearing_deg - 90 : 0;
        const cx = T.num(e.east_m) ? X(e.east_m) : X(l.east_m);
        const cy = T.num(e.north_m) ? Y(e.north_m) : Y(l.north_m);
        g.appendChild(S("ellipse", { cx, cy, rx: e.semi_major_m * k, ry: e.semi_minor_m * k, class: "ellipse", id: "landing-ellipse", "data-semi-major-m": e.semi_major_m, "data-semi-minor-m": e.semi_minor_m, transform: `rotate(${rot} ${cx} ${cy})` }));
      }
      const x = X(l.east_m), y = Y(l.north_m);
      g.appendChild(S("line", { x1: 0, y1: 0, x2: x, y2: y, class: "drift" }));
      const cross = S("g", { id: "landing-point", "data-east-m": l.east_m, "data-north-m": l.north_m, "data-seq": l.advice_seq });
      cross.appendChild(S("line", { x1: x - 7, y1: y - 7, x2: x + 7, y2: y + 7, class: "landing-point" }));
      cross.appendChild(S("line", { x1: x - 7, y1: y + 7, x2: x + 7, y2: y - 7, class: "landing-point" }));
      g.appendChild(cross);
      const where = l.inside_field === true ? ", inside the field" : l.inside_field === false ? ", OUTSIDE the field" : "";
      summary.textContent = "lands " + T.fmt(l.distance_m, 0, " m") + " toward " + T.bearing(l.bearing_deg) +
        (T.num(l.landing_time_s) ? " after " + T.fmt(l.landing_time_s, 0, " s") + " at " + T.fmt(l.landing_speed_mps, 1, " m/s") : "") + where +
        (e ? "; ellipse " + T.fmt(e.semi_major_m, 0, " m") + " × " + T.fmt(e.semi_minor_m, 0, " m") : "") +
        (f ? "" : "; this pad's node has no field");
    } else {
      summary.textContent = "no landing predicted yet" + (f ? "" : "; this pad's node has no field");
    }
    g.appendChild(S("circle", { cx: 0, cy: 0, r: 5, fill: "#000", id: "landing-pad" }));
  }

  function drawInputs(d, j) {
    const body = document.querySelector("#inputs tbody");
    T.clear(body);
    const row = (k, v) => {
      const tr = T.el("tr");
      tr.appendChild(T.el("th", null, k));
      tr.appendChild(T.el("td", null, v));
      body.appendChild(tr);
    };
    const w = d.wind;
    const onKey = (k) => (k === "site" ? "the site's key (every pad)" : "the pad's own key");
    row("Wind sample", w ? T.fmt(w.speed_mps, 1, " m/s") + " from " + T.bearing(w.from_deg) + ", gust " + T.fmt(w.gust_mps, 1, " m/s") + ", " + (w.source || "no source") + " on " + onKey(w.key) + ", received " + T.fmt(w.received_age_s, 1, " s") + " ago" : "none received");
    row("Advice", d.seq === null ? "none received" : "#" + d.seq + ", " + (j.age === null ? "" : j.age.toFixed(1) + " s old") + ", node says " + (d.advice_go ? "GO" : "NO-GO"));
    row("Advice's wind", T.fmt(d.wind_speed_mps, 1, " m/s") + " from " + T.bearing(d.wind_from_deg) + ", gust " + T.fmt(d.gust_mps, 1, " m/s") + ", " + (d.wind_samples ?? "—") + " samples, newest " + T.fmt(d.wind_age_s, 1, " s") + " old at compute" + (d.wind_source || d.wind_origin ? ", from " + (d.wind_source || "an unnamed source") + " (" + (d.wind_origin || "?") + ")" : ""));
    row("Rocket", (d.rocket || "—") + ", launcher " + T.fmt(d.launcher_m, 2, " m") + ", margin " + T.fmt(d.static_margin_cal, 2, " cal") + ", apogee tilted " + T.fmt(d.ymax_tilted_m, 0, " m"));
    row("Motor", T.motorName(d) + (T.num(d.motor_age_s) ? (d.motor_age_s < 0 ? " (configured default)" : ", selected " + d.motor_age_s.toFixed(0) + " s before the advice") : ""));
    const s = d.status;
    row("Node", s ? s.state + ", up " + T.fmt(s.uptime_s, 0, " s") + ", " + s.wind_received + " wind samples, " + s.bad_inputs + " bad, status " + T.fmt(s.received_age_s, 1, " s") + " ago" : "no status received");
    row("Last error", (s && s.last_error) || "none");
    const note = T.cardNote(d);
    row("Flight card", (d.card_verdict || "none received yet") + (note ? "; " + note.text : ""));
    // Each source the node hears: text only (the node escaped the names; textContent shows them).
    for (const w of (s && s.wind_sources) || []) {
      row("Wind source " + (w.source || "(unnamed)") + " (" + w.origin + ")",
        (w.in_use ? "in use, " : "") + T.fmt(w.rate_hz, 1, " Hz") + ", last " + (w.last_sample_age_s < 0 ? "never" : T.fmt(w.last_sample_age_s, 1, " s") + " ago") +
        ", " + w.samples + " samples, " + w.bad_checksum + " bad checksums, " + w.invalid + " invalid, " + w.ignored + " ignored");
    }
    row("Limits", "staleness " + T.fmt(d.staleness_s, 1, " s") + ", node lost after " + T.fmt(d.lost_after_s, 1, " s") + ", site wind limit " + T.fmt(d.site_limit_mps, 2, " m/s"));
  }

  function render() {
    if (!data) return;
    const j = T.judge(data, receivedAt, link);
    const banner = document.getElementById("banner");
    banner.className = "banner " + j.state;
    banner.dataset.state = j.state;
    document.getElementById("verdict").textContent = T.LABEL[j.state];
    T.setReasons(document.getElementById("reasons"), j.state === "go" ? [] : j.reasons);
    drawCompass(data, j);
    drawGauge(data);
    drawChart(data);
    drawTrajectory(data);
    drawLanding(data);
    drawInputs(data, j);
  }

  setInterval(() => {
    T.setConn(conn, link.up() && link.ageS() <= T.LINK_LOST_S, data && data.link);
    render();
  }, 250);
})();
