#!/usr/bin/env python3
"""The dashboard in a real browser: Debian's chromium driven by its chromedriver over WebDriver
(Selenium, with the driver's path given: Selenium Manager never downloads anything).

Starts two `tipoff run` nodes (pad1 with the report's rocket, pad2 with a rocket named
`<img src=x onerror=...>`) and `tipoff dashboard`, each its own process on loopback; this script
is the field's router and its anemometer (eclipse-zenoh in router mode: the nodes and the
dashboard are its clients, as in the README's field). Checks:
  1. the range page loads with no console error and both tiles show GO;
  2. the tilt and azimuth shown equal the node's advice of the seq the tile shows;
  3. pad2's rocket name is shown as text (no <img> element anywhere, no alert);
  4. the pad page draws its chart, compass (wind arrow and lean) and trajectory, and its plan
     view the field (pad1's `[field]`, a circle, from pad1's node: the dashboard has no
     --config) and the landing point of the node's preview, with the node's inside/outside
     verdict for that seq; pad2's page (wind from the site's key `tipoff/<site>/wind`, the
     README's one anemometer; no field) shows that wind, its chart, and no field or verdict;
  5. a refused flight card shows on pad2's tile until an accepted one; a gust above the
     critical wind turns pad1's tile GO -> NO-GO;
  6. pad1's node killed (SIGKILL) -> its tile shows NO DATA within 2 s;
  7. the router stopped -> within 2 s the badge says "dashboard lost its router" and every tile
     NO DATA naming it, none blaming its node;
  8. the dashboard killed -> the page shows NO DATA on every tile and "connection lost" within
     2 s (its own clock).
With --screenshots DIR it also writes the range view at phone size and a pad view at desktop
size. Every wait is bounded. Exit code 0 when every check passes.

Usage: dashboard_browser.py --tipoff target/debug/tipoff [--config config/node.toml]
                            [--chromium /usr/bin/chromium] [--chromedriver /usr/bin/chromedriver]
                            [--screenshots docs/img]
"""

import argparse
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

import zenoh
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

SITE = "field"
XSS = "<img src=x onerror=alert(1)>"
WAIT_S = 30.0
NO_DATA_WITHIN_S = 2.0
# pad1's recovery field, a circle about the pad (m): drawn on its pad page.
FIELD_RADIUS_M = 800.0


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, poll, timeout=WAIT_S, period=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = poll()
        if value is not None and value is not False:
            return value
        time.sleep(period)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def wait_http(port, what):
    def poll():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                return True
        except OSError:
            return None

    wait_for(what, poll)


class Wind(threading.Thread):
    """Publishes wind at 5 Hz on each key of `keys` (name -> key expression); `gust[name]` can
    be changed while it runs."""

    def __init__(self, session, keys, from_deg):
        super().__init__(daemon=True)
        self.from_deg = from_deg
        self.pubs = {
            name: session.declare_publisher(key, encoding=zenoh.Encoding.APPLICATION_JSON)
            for name, key in keys.items()
        }
        self.gust = {name: 2.6 for name in keys}
        self.stop = threading.Event()

    def run(self):
        t0 = time.monotonic()
        while not self.stop.is_set():
            t = time.monotonic() - t0
            for name, pub in self.pubs.items():
                # A steady mean (the advice stays put) with a little gust texture for the chart.
                gust = self.gust[name] + 0.3 * ((int(t * 5) * 7919) % 11) / 10
                sample = {
                    "speed_mps": 2.0,
                    "direction_from_deg": self.from_deg[name],
                    "gust_mps": gust,
                    "source": f"browser-test-{name}",
                }
                pub.put(json.dumps(sample))
            time.sleep(0.2)


def tile_state(driver, pad):
    return driver.execute_script(
        "const t = document.querySelector(`article.tile[data-pad='${arguments[0]}']`);"
        "return t ? t.dataset.state : null;",
        pad,
    )


def console_errors(driver):
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tipoff", required=True)
    ap.add_argument("--config", default="config/node.toml")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument(
        "--chromedriver", default=shutil.which("chromedriver") or "/usr/bin/chromedriver"
    )
    ap.add_argument("--screenshots", help="folder for the README's screenshots")
    args = ap.parse_args()
    for tool in (args.chromium, args.chromedriver):
        if not os.access(tool, os.X_OK):
            raise SystemExit(f"missing {tool}: apt-get install chromium chromium-driver")

    tmp = tempfile.mkdtemp(prefix="tipoff-browser-")
    config_text = open(args.config).read()
    config_dir = os.path.dirname(os.path.abspath(args.config))
    rocket_rel = re.search(r'^rocket = "([^"]+)"', config_text, re.M).group(1)
    rocket_path = os.path.join(config_dir, rocket_rel)
    rocket_text = open(rocket_path).read()
    xss_rocket = os.path.join(tmp, "xss.toml")
    with open(xss_rocket, "w") as f:
        f.write(re.sub(r"^name = .*$", "name = " + json.dumps(XSS), rocket_text, count=1, flags=re.M))
    configs = {}
    for pad, rocket in (("pad1", rocket_path), ("pad2", xss_rocket)):
        path = os.path.join(tmp, f"{pad}.toml")
        text = config_text.replace(f'rocket = "{rocket_rel}"', f"rocket = {json.dumps(rocket)}")
        if pad == "pad1":
            text += f"\n[field]\nradius_m = {FIELD_RADIUS_M}\n"
        with open(path, "w") as f:
            f.write(text)
        configs[pad] = path

    procs = {}
    logs = {}
    env = {**os.environ, "RUST_LOG": os.environ.get("RUST_LOG", "info")}

    def spawn(name, argv):
        logs[name] = tempfile.TemporaryFile(mode="w+")
        procs[name] = subprocess.Popen(argv, stdout=logs[name], stderr=subprocess.STDOUT, env=env)

    # The README's field: one router (this script's session, also the anemometer), the pad
    # nodes and the dashboard its clients.
    router_port = free_port()
    router = f"tcp/127.0.0.1:{router_port}"
    conf = zenoh.Config()
    conf.insert_json5("mode", '"router"')
    conf.insert_json5("listen/endpoints", json.dumps([router]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    session = None
    driver = None
    wind = None
    checks = []
    try:
        session = zenoh.open(conf)
        for pad, path in configs.items():
            # --listen: a port of its own (the config's 7447 is the router's on a field).
            spawn(pad, [args.tipoff, "run", "--config", path, "--pad", pad, "--mode", "client",
                        "--connect", router, "--listen", f"tcp/127.0.0.1:{free_port()}"])
        http_port = free_port()
        # No --config: each pad's field and limits are its node's.
        spawn("dashboard", [args.tipoff, "dashboard", "--site", SITE,
                            "--http", f"127.0.0.1:{http_port}", "--connect", router])
        wait_http(http_port, "the dashboard's HTTP port")
        advices = {}
        lock = threading.Lock()

        def on_advice(sample):
            a = json.loads(sample.payload.to_bytes())
            with lock:
                advices[(a["pad"], a["seq"])] = a

        advice_sub = session.declare_subscriber(f"tipoff/{SITE}/*/advice", on_advice)
        previews = {}

        def on_preview(sample):
            p = json.loads(sample.payload.to_bytes())
            with lock:
                previews[(p["pad"], p["advice_seq"])] = p

        preview_sub = session.declare_subscriber(f"tipoff/{SITE}/*/preview", on_preview)
        # pad1 has an anemometer of its own (its gust is raised below); pad2 takes the site's,
        # the README's one anemometer for every pad on tipoff/<site>/wind.
        # The site's wind blows from due west: the compass's "W" must stay readable beside it.
        wind = Wind(session, {"pad1": f"tipoff/{SITE}/pad1/wind", "site": f"tipoff/{SITE}/wind"},
                    {"pad1": 250.0, "site": 270.0})
        wind.start()

        opts = webdriver.ChromeOptions()
        opts.binary_location = args.chromium
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--hide-scrollbars", "--force-device-scale-factor=1"):
            opts.add_argument(a)
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(service=Service(executable_path=args.chromedriver), options=opts)
        driver.set_window_size(412, 915)
        base = f"http://127.0.0.1:{http_port}"

        # 1. The range page, GO on both tiles, no console error.
        driver.get(base + "/")
        for pad in configs:
            wait_for(f"{pad} GO", lambda pad=pad: tile_state(driver, pad) == "go")
        errors = console_errors(driver)
        assert not errors, f"console errors: {errors}"
        checks.append("range page loads with no console error; both tiles GO")

        # 2. Tilt and azimuth as the node's advice of the seq shown.
        def shown():
            return driver.execute_script(
                "const t = document.querySelector(\"article.tile[data-pad='pad1']\");"
                "return [t.dataset.seq, t.querySelector('.tilt').dataset.value,"
                " t.querySelector('.tilt').textContent, t.querySelector('.azimuth').dataset.value,"
                " t.querySelector('.azimuth').textContent];"
            )

        def matched():
            seq, tilt, tilt_text, az, az_text = shown()
            with lock:
                a = advices.get(("pad1", int(seq))) if seq else None
            return (a, tilt, tilt_text, az, az_text) if a else None

        a, tilt, tilt_text, az, az_text = wait_for("the advice of the seq shown", matched)
        assert float(tilt) == a["tilt_deg"], (tilt, a["tilt_deg"])
        assert float(az) == a["tilt_azimuth_deg"], (az, a["tilt_azimuth_deg"])
        assert tilt_text == f"{a['tilt_deg']:.1f}°", (tilt_text, a["tilt_deg"])
        assert az_text.startswith(f"{a['tilt_azimuth_deg']:.0f}° "), (az_text, a["tilt_azimuth_deg"])
        assert abs(a["tilt_azimuth_deg"] - 70.0) < 1e-6, "wind from 250 -> lean toward 70"
        checks.append(f"tilt {tilt_text} and azimuth {az_text} shown = the node's advice #{a['seq']}")
        critical = a["critical_wind_mps"]

        # 3. The rocket named like markup is text.
        rocket = driver.execute_script(
            "return document.querySelector(\"article.tile[data-pad='pad2'] .rocket\").textContent;"
        )
        assert rocket == XSS, rocket
        assert driver.find_elements(By.TAG_NAME, "img") == [], "an <img> element was created"
        alert = driver.execute_script("try { return !!window.__alerted; } catch (e) { return true; }")
        assert not alert
        checks.append("a rocket named <img src=x onerror=...> is shown as text")

        # 4. The pad page draws its chart, compass and trajectory.
        driver.set_window_size(1366, 1100)
        driver.get(base + "/pad/pad1")

        def drawn():
            return driver.execute_script(
                "const q = (s) => document.querySelector(s);"
                "const pts = (s) => (q(s) && q(s).getAttribute('points') || '').trim().split(' ').length;"
                "return q('#banner').dataset.state === 'go' && pts('#chart-speed') >= 3"
                " && pts('#chart-gust') >= 3 && !!q('#wind-arrow') && !!q('#lean-line')"
                " && pts('#trajectory-path') >= 10 && q('#compass').getBBox().width > 100;"
            )

        wait_for("the pad page's chart, compass and trajectory", drawn)

        def landing_shown():
            got = driver.execute_script(
                "const c = document.querySelector('#landing-point');"
                "const f = document.querySelector('#field-outline');"
                "if (!c || !f) return null;"
                "const e = document.querySelector('#landing-ellipse');"
                "return [c.dataset.seq, c.dataset.eastM, c.dataset.northM, f.getAttribute('r'),"
                " document.querySelector('#landing-summary').textContent,"
                " e ? e.dataset.semiMajorM : null];"
            )
            if not got:
                return None
            seq, east, north, r, text, semi_major = got
            # Wait for the advice that carries the ellipse (the first ones precede it).
            if semi_major is None:
                return None
            with lock:
                a = advices.get(("pad1", int(seq)))
                p = previews.get(("pad1", int(seq)))
            return (a, p, float(east), float(north), float(r), text) if a else None

        a, p, east, north, r, text = wait_for("the landing point of an advice", landing_shown)
        assert east == a["landing_east_m"] and north == a["landing_north_m"], (east, north, a)
        assert a["landing_distance_m"] > 0, a["landing_distance_m"]
        drawn_major = float(driver.execute_script(
            "return document.querySelector('#landing-ellipse').dataset.semiMajorM;"))
        seq_now = int(driver.execute_script(
            "return document.querySelector('#landing-point').dataset.seq;"))
        with lock:
            a_now = advices.get(("pad1", seq_now))
        assert a_now and drawn_major == a_now["landing_ellipse_semi_major_m"] > 0, (drawn_major, a_now)
        assert r > 0, r
        verdict = "inside the field" if a["landing_inside_field"] else "OUTSIDE the field"
        assert verdict in text, (verdict, text)
        if p:
            s = p["summary"]
            # The node's preview flies the advice's flight: the same landing point.
            assert s["outcome"] == "landed", s["outcome"]
            assert abs(s["landing_east_m"] - east) <= 1e-6 * max(1.0, abs(east)), (s, east)
        checks.append(f"pad page plan view: field r = {FIELD_RADIUS_M} m drawn, landing point"
                      f" {east:.0f} m E {north:.0f} m N = the node's advice #{a['seq']},"
                      f" '{verdict}' as that advice says, its ellipse"
                      f" ({a_now['landing_ellipse_semi_major_m']:.0f} m semi-major) drawn")
        errors = console_errors(driver)
        assert not errors, f"console errors on the pad page: {errors}"
        checks.append("pad page draws its chart, compass (wind, lean) and trajectory")
        if args.screenshots:
            time.sleep(8.0)  # a little more history in the chart
            height = driver.execute_script(
                "return document.documentElement.scrollHeight + window.outerHeight - window.innerHeight"
            )
            driver.set_window_size(1366, height)
            time.sleep(0.5)
            os.makedirs(args.screenshots, exist_ok=True)
            path = os.path.join(args.screenshots, "dashboard-pad-desktop.png")
            driver.save_screenshot(path)
            checks.append(f"screenshot {path}")

        # 4b. pad2 has no anemometer of its own and no field: its page shows the site's wind
        # (the sample the node used, the chart) and draws no field and gives no verdict.
        driver.get(base + "/pad/pad2")

        def site_wind_shown():
            return driver.execute_script(
                "const q = (s) => document.querySelector(s);"
                "const pts = (s) => (q(s) && q(s).getAttribute('points') || '').trim().split(' ').length;"
                "const row = [...document.querySelectorAll('#inputs tr')]"
                ".find((r) => r.firstChild.textContent === 'Wind sample');"
                "if (!row || pts('#chart-speed') < 3 || !q('#landing-point')) return null;"
                "return [row.lastChild.textContent, !!q('#field-outline'),"
                " q('#landing-summary').textContent];"
            )

        row, outline, text = wait_for("pad2's page with the site's wind", site_wind_shown)
        assert "browser-test-site on the site's key" in row, row
        assert not outline, "pad2's node has no field: none drawn"
        assert "inside the field" not in text and "OUTSIDE" not in text, text
        assert "has no field" in text, text
        checks.append(f"pad2's page: the site's wind ({row}); no field, no verdict ({text})")

        # 4c. What pad2's page says is true (issue 23, item 12): the chart's title names the span
        # its time axis covers, its axis tops every value drawn (the bins, the advice's gust),
        # the gauge draws the site limit the node applies (the dashboard has no --config), and
        # the wind arrow from due west leaves the compass's "W" clear.
        got = driver.execute_script(
            "const c = document.querySelector('#chart');"
            "const labels = [...c.querySelectorAll('text')].map((t) => t.textContent);"
            "const box = (e) => { const b = e.getBBox(); return [b.x, b.y, b.x + b.width, b.y + b.height]; };"
            "const w = document.querySelector(\"#compass text[data-point='W']\");"
            "return [document.querySelector('#chart-title').textContent, labels, c.dataset.ymaxMps,"
            " [...document.querySelectorAll('#gauge text')].map((t) => t.textContent),"
            " w ? box(w) : null, box(document.querySelector('#wind-arrow'))];"
        )
        title, labels, ymax, gauge, w_box, arrow_box = got
        with urllib.request.urlopen(f"{base}/api/pads/pad2", timeout=5) as r:
            d2 = json.loads(r.read())
        m = re.fullmatch(r"Wind, last (\d+) (s|minutes)", title)
        assert m, title
        span_s = int(m.group(1)) * (60 if m.group(2) == "minutes" else 1)
        left = f"-{span_s} s" if span_s <= 180 else f"-{span_s // 60} min"
        assert left in labels, (title, labels)
        tops = [b["gust_mps"] for b in d2["history"]] + [d2["gust_mps"]]
        assert float(ymax) >= max(tops), (ymax, max(tops))
        limit = d2["site_limit_mps"]
        assert limit and any(t == f"site limit {limit:.1f}" for t in gauge), (limit, gauge)
        assert w_box, "no W on the compass"
        clear = (w_box[2] < arrow_box[0] or arrow_box[2] < w_box[0]
                 or w_box[3] < arrow_box[1] or arrow_box[3] < w_box[1])
        assert clear, ("the wind arrow covers the W", w_box, arrow_box)
        checks.append(f"pad2's page: chart '{title}' over {left}..now, its axis to {ymax} m/s"
                      f" >= every gust drawn ({max(tops):.2f}); gauge 'site limit {limit:.1f}'"
                      f" (the node's); the wind arrow from 270 clear of the W")

        # 5. GO -> NO-GO on a gust above the critical wind.
        driver.set_window_size(412, 915)
        driver.get(base + "/")
        wait_for("pad1 GO again", lambda: tile_state(driver, "pad1") == "go")

        # 4d. A refused flight card on pad2 shows on its tile (the node's reason, as text) until
        # an accepted card clears it.
        card_pub = session.declare_publisher(f"tipoff/{SITE}/pad2/rocket",
                                             encoding=zenoh.Encoding.APPLICATION_JSON)
        card_bytes = list(open(xss_rocket, "rb").read())

        def card_note():
            return driver.execute_script(
                "const n = document.querySelector(\"article.tile[data-pad='pad2'] .card-note\");"
                "return n && !n.hidden ? n.textContent : '';"
            )

        def send_card(motor):
            card_pub.put(json.dumps({"flyer": "B. Flyer", "rocket_file": "xss.toml",
                                     "rocket": card_bytes, "motor": motor}))

        refused = wait_for("the refused card on pad2's tile",
                           lambda: send_card("Z9-99") or (card_note() if "Z9-99" in card_note() else None),
                           period=0.5)
        assert refused.startswith("Card refused: "), refused
        assert driver.find_elements(By.TAG_NAME, "img") == [], "an <img> element was created"
        # The accepted card clears the refusal; what the tile shows then is the accepted card's
        # own warning, if any (this rocket file names no motor mount, so the node warns that the
        # motor's size is not checked).
        cleared = wait_for("the accepted card clears it",
                           lambda: send_card("") or ("ok" if not card_note().startswith("Card refused")
                                                     else None),
                           period=0.5)
        assert cleared == "ok"
        after = card_note()
        assert "Card refused" not in after, after
        checks.append(f"pad2's tile: '{refused}' until an accepted card cleared it"
                      f" (then: '{after}')")
        wind.gust["pad1"] = critical + 1.0
        t0 = time.monotonic()
        wait_for("pad1 NO-GO after the gust", lambda: tile_state(driver, "pad1") == "no-go")
        reasons = driver.execute_script(
            "return document.querySelector(\"article.tile[data-pad='pad1'] .reasons\").textContent;"
        )
        assert "critical" in reasons, reasons
        checks.append(f"gust {critical + 1.0:.2f} m/s > critical {critical:.2f} m/s: GO -> NO-GO"
                      f" in {time.monotonic() - t0:.2f} s ({reasons})")
        if args.screenshots:
            time.sleep(1.0)
            path = os.path.join(args.screenshots, "dashboard-range-phone.png")
            driver.save_screenshot(path)
            checks.append(f"screenshot {path}")

        # 6. The node killed -> NO DATA within 2 s.
        procs["pad1"].send_signal(signal.SIGKILL)
        procs["pad1"].wait(timeout=10)
        t0 = time.monotonic()
        wait_for("pad1 NO DATA", lambda: tile_state(driver, "pad1") == "no-data",
                 timeout=NO_DATA_WITHIN_S, period=0.02)
        took = time.monotonic() - t0
        assert tile_state(driver, "pad2") == "go", "pad2 is unaffected"
        checks.append(f"pad1's node killed: NO DATA after {took:.2f} s (limit {NO_DATA_WITHIN_S} s)")

        # 7. The router stops -> within 2 s the badge and every tile say the dashboard lost its
        # router; no tile blames its node.
        wind.stop.set()
        wind.join(timeout=10)
        del advice_sub, preview_sub
        session.close()
        session = None
        t0 = time.monotonic()

        def router_lost():
            badge, states, reasons = driver.execute_script(
                "const ts = [...document.querySelectorAll('article.tile')];"
                "return [document.getElementById('conn').textContent,"
                " ts.map((t) => t.dataset.state), ts.map((t) => t.querySelector('.reasons').textContent)];"
            )
            ok = badge == "dashboard lost its router" and states == ["no-data", "no-data"] and all(
                "lost its router" in r for r in reasons)
            return (badge, reasons) if ok else None

        badge, reasons = wait_for("the router's loss on the page", router_lost,
                                  timeout=NO_DATA_WITHIN_S, period=0.02)
        assert all("node not heard from" not in r for r in reasons), reasons
        checks.append(f"router stopped: badge '{badge}' and both tiles NO DATA naming it after"
                      f" {time.monotonic() - t0:.2f} s ({reasons[1]})")

        # 8. The dashboard killed -> the badge says the page lost it within 2 s, every tile
        # NO DATA, by the page's own clock.
        procs["dashboard"].send_signal(signal.SIGKILL)
        procs["dashboard"].wait(timeout=10)
        t0 = time.monotonic()
        wait_for("the badge: connection lost",
                 lambda: driver.find_element(By.ID, "conn").text == "connection lost"
                 and tile_state(driver, "pad2") == "no-data",
                 timeout=NO_DATA_WITHIN_S, period=0.02)
        checks.append(f"dashboard killed: the page shows NO DATA and 'connection lost' after"
                      f" {time.monotonic() - t0:.2f} s")
    except Exception:
        for name, log in logs.items():
            log.seek(0)
            sys.stderr.write(f"--- {name} log ---\n{log.read()[-4000:]}\n")
        raise
    finally:
        if wind:
            wind.stop.set()
        if driver:
            driver.quit()
        for p in procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
        if session:
            session.close()
        shutil.rmtree(tmp, ignore_errors=True)
    for c in checks:
        print("ok:", c)
    print(f"dashboard_browser: {len(checks)} checks passed")


if __name__ == "__main__":
    main()
