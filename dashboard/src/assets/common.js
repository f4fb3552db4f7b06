"use strict";
// Shared by the range view and the pad page. Data from the network is written with
// textContent (and SVG attributes set one by one), never as markup.
const TIPOFF = (() => {
  // No push from the dashboard for this long: the link is lost (it pushes every 0.25 s).
  const LINK_LOST_S = 1.5;
  const PAD_RE = /^[A-Za-z][A-Za-z0-9_]*$/;
  const SVG_NS = "http://www.w3.org/2000/svg";

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function svg(tag, attrs, text) {
    const e = document.createElementNS(SVG_NS, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, String(v));
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function clear(node) {
    while (node.firstChild) node.removeChild(node.firstChild);
  }

  function num(v) {
    return typeof v === "number" && isFinite(v);
  }

  function fmt(v, digits, unit) {
    if (!num(v)) return "—";
    return v.toFixed(digits) + (unit || "");
  }

  const POINTS = ["N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW"];
  function cardinal(deg) {
    if (!num(deg)) return "";
    return POINTS[Math.round((((deg % 360) + 360) % 360) / 22.5) % 16];
  }

  function bearing(deg) {
    return num(deg) ? deg.toFixed(0) + "° " + cardinal(deg) : "—";
  }

  // A live connection to `path`: onMessage(msg, receivedAt) for each push, onLink(up) on changes.
  function connect(path, onMessage, onLink) {
    let ws = null;
    let lastAt = null;
    function open() {
      const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + path;
      ws = new WebSocket(url);
      ws.onopen = () => onLink(true);
      ws.onmessage = (ev) => {
        let m;
        try { m = JSON.parse(ev.data); } catch (e) { return; }
        lastAt = performance.now();
        onMessage(m, lastAt);
      };
      ws.onclose = () => {
        ws = null;
        onLink(false);
        setTimeout(open, 1000);
      };
    }
    open();
    return {
      ageS: () => (lastAt === null ? Infinity : (performance.now() - lastAt) / 1000),
      up: () => ws !== null && ws.readyState === WebSocket.OPEN,
    };
  }

  // The safety rule again, on the page's own clock: GO only from a fresh push of fresh advice
  // of a node heard from within the loss limit; anything else NO DATA (or the node's NO-GO).
  // A pad silent while the dashboard has no Zenoh link (p.zenoh_link_up false) is the
  // dashboard's outage, and the dashboard's reasons say so; the node is not blamed.
  function judge(p, receivedAt, link) {
    const elapsed = (performance.now() - receivedAt) / 1000;
    const extra = [];
    const age = num(p.age_s) ? p.age_s + elapsed : null;
    const heard = num(p.received_age_s) ? p.received_age_s + elapsed : null;
    if (!link.up()) extra.push("connection to the dashboard lost");
    else if (link.ageS() > LINK_LOST_S) extra.push("no update from the dashboard for " + link.ageS().toFixed(1) + " s");
    if (!p.stale && p.zenoh_link_up !== false && (heard === null || heard > p.lost_after_s)) extra.push("node not heard from for " + fmt(heard, 1, " s"));
    if (!p.stale && age !== null && age > p.staleness_s) extra.push("advice is " + age.toFixed(1) + " s old");
    const noData = p.stale === true || extra.length > 0;
    const state = noData ? "no-data" : (p.go === true && p.state === "go" ? "go" : "no-go");
    return { state, age, heard, extra, reasons: (p.reasons || []).concat(extra) };
  }

  const LABEL = { "go": "GO", "no-go": "NO-GO", "no-data": "NO DATA" };

  // The motor as flyers name it: manufacturer, designation and delay ("Estes C6-5").
  function motorName(p) {
    if (!p.motor) return "—";
    return (p.motor_manufacturer ? p.motor_manufacturer + " " : "") + p.motor + (p.motor_delay ? "-" + p.motor_delay : "");
  }

  // The flight card's fate: the refusal while the node keeps it, else what it was accepted despite.
  function cardNote(p) {
    if (p.card_error) return { cls: "card-refused", text: "Card refused: " + p.card_error };
    if (p.card_warning) return { cls: "card-warning", text: "Card accepted despite: " + p.card_warning };
    return null;
  }

  function setReasons(ul, reasons) {
    clear(ul);
    for (const r of reasons) ul.appendChild(el("li", null, String(r)));
  }

  // The badge: the page's link to the dashboard (up), then the dashboard's own Zenoh link
  // (zlink, from its pushes: up, routers, peers, down_for_s).
  function setConn(node, up, zlink) {
    let text = "live", cls = "up";
    if (!up) { text = "connection lost"; cls = "down"; }
    else if (zlink && zlink.up === false) { text = zlink.had_router ? "dashboard lost its router" : "dashboard: no Zenoh peer"; cls = "zdown"; }
    node.textContent = text;
    node.className = "conn " + cls;
    node.dataset.state = cls;
  }

  return { LINK_LOST_S, PAD_RE, el, svg, clear, num, fmt, cardinal, bearing, connect, judge, LABEL, setReasons, setConn, motorName, cardNote };
})();
