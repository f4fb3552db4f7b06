#!/usr/bin/env python3
"""Mutual TLS and access by certificate name, from an independent client: eclipse-zenoh (PyPI).

Makes certificates with `tipoff certs` (a field CA; another CA; an old CA whose device
certificate expired in 2020), starts `tipoff run` on a free loopback tls/ port with the shipped
config/zenoh/field-acl.json5 and --tls-* flags (the node trusts the field CA and the old one, so
the old certificate is refused for its date only), then checks, with Python sessions and their
own TLS config:
  1. anemometer-1 (field CA) moves the advice;
  2. intruder (field CA, a name the ACL does not know) reads the advice but its wind and motor
     never reach the advisor (the advice and the node's status counters are unchanged);
  3. no certificate, another CA's anemometer-1, and an expired anemometer-1 cannot connect,
     while the valid one connects in the same client mode;
  4. usrpwd (config/zenoh/usrpwd.json5 on a second node): a wrong password is refused, the
     right one admitted.
Every wait is bounded; multicast scouting off. Exit code 0 when every check passes.

Usage: zenoh_tls_client.py --tipoff target/debug/tipoff [--config config/node.toml]
"""

import argparse
import json
import os
import subprocess
import tempfile
import time

import zenoh

from tipoff_node import WAIT_S, connect_config, free_port, next_json, show_log, start_node, stop_node, wait_for

SITE = "field"
PAD = "pad1"  # the field ACL lets node-pad1 publish pad1's advice
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def key(topic):
    return f"tipoff/{SITE}/{PAD}/{topic}"


def certs(tipoff, out, ca, devices, *extra):
    cmd = [tipoff, "certs", "--out", out, "--ca", ca, "--device", *devices, "--json", *extra]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, f"{cmd}: {done.stderr}"
    return json.loads(done.stdout)


def tls_config(mode, endpoint, ca, cert=None, key_file=None):
    """A Python zenoh config for a TLS client or peer; no cert: mutual TLS off on our side."""
    conf = connect_config(mode, endpoint)
    conf.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(ca))
    if cert is not None:
        conf.insert_json5("transport/link/tls/connect_certificate", json.dumps(cert))
        conf.insert_json5("transport/link/tls/connect_private_key", json.dumps(key_file))
        conf.insert_json5("transport/link/tls/enable_mtls", "true")
    else:
        conf.insert_json5("transport/link/tls/enable_mtls", "false")
    return conf


def refused(what, conf):
    """Opening a client session with `conf` fails: the node refused the link."""
    t0 = time.monotonic()
    try:
        s = zenoh.open(conf)
    except Exception as e:  # zenoh.ZError
        assert time.monotonic() - t0 < WAIT_S, f"{what}: refused only after {time.monotonic() - t0:.0f} s"
        return str(e)
    s.close()
    raise AssertionError(f"{what}: the session opened, the node should have refused it")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tipoff", required=True, help="path of the tipoff binary")
    ap.add_argument("--config", default="config/node.toml", help="node config file")
    args = ap.parse_args()
    tipoff = os.path.abspath(args.tipoff)

    tmp = tempfile.TemporaryDirectory(prefix="tipoff-tls-py-")
    d = tmp.name
    field = certs(tipoff, f"{d}/field", "field-ca", ["node-pad1", "anemometer-1", "intruder", "range-safety"])
    other = certs(tipoff, f"{d}/other", "other-ca", ["anemometer-1"])
    old = certs(tipoff, f"{d}/old", "old-ca", ["anemometer-1"], "--valid-from", "2020-01-01", "--days", "30", "--ca-days", "36500")
    dev = {d_["name"]: (d_["cert"], d_["key"]) for d_ in field["devices"]}
    for k in [field["ca_key"], dev["anemometer-1"][1]]:
        mode = os.stat(k).st_mode & 0o777
        assert mode == 0o600, f"{k}: mode {mode:o}"
    # The node trusts the field CA and the old one (a bundle), so the old certificate is refused
    # for having expired, not for its CA.
    trust = f"{d}/trust.pem"
    with open(trust, "w") as f:
        for ca in (field["ca_cert"], old["ca_cert"]):
            f.write(open(ca).read())

    endpoint = f"tls/127.0.0.1:{free_port()}"
    log = tempfile.TemporaryFile(mode="w+")
    node = start_node(tipoff, [
        "--config", args.config, "--pad", PAD, "--listen", endpoint,
        "--zenoh-config", os.path.join(REPO, "config/zenoh/field-acl.json5"),
        "--tls-ca", trust, "--tls-cert", dev["node-pad1"][0], "--tls-key", dev["node-pad1"][1],
    ], log)
    checks = []
    sessions = []
    pw_node = None
    try:
        def peer(name):
            s = zenoh.open(tls_config("peer", endpoint, field["ca_cert"], *dev[name]))
            sessions.append(s)
            return s

        # Wait until the node listens (the first client open that succeeds).
        def probe():
            try:
                s = zenoh.open(tls_config("client", endpoint, field["ca_cert"], *dev["range-safety"]))
            except Exception:
                return None
            s.close()
            return True

        wait_for("the TLS node to listen", probe)
        anemometer = peer("anemometer-1")
        intruder = peer("intruder")
        station = peer("range-safety")
        advice = intruder.declare_subscriber(key("advice"))
        status = intruder.declare_subscriber(key("status"))

        def put_until(session, topic, msg, what, pred):
            def poll():
                session.put(key(topic), json.dumps(msg), encoding=zenoh.Encoding.APPLICATION_JSON)
                try:
                    return next_json(advice, what, pred, timeout=0.3)
                except AssertionError:
                    return None
            return wait_for(what, poll)

        # 1. anemometer-1 moves the advice
        a1 = put_until(anemometer, "wind", {"speed_mps": 2.0, "direction_from_deg": 90.0, "source": "anemometer-1"},
                       "advice with anemometer-1's 2 m/s", lambda m: m["wind_speed_mps"] == 2.0)
        a2 = put_until(anemometer, "wind", {"speed_mps": 3.5, "direction_from_deg": 270.0, "source": "anemometer-1"},
                       "advice with anemometer-1's 3.5 m/s", lambda m: m["wind_speed_mps"] == 3.5)
        assert abs(a2["tilt_azimuth_deg"] - 90.0) < 1e-9, a2["tilt_azimuth_deg"]
        checks.append(f"anemometer-1 moves the advice: {a1['wind_speed_mps']} -> {a2['wind_speed_mps']} m/s, "
                      f"tilt toward {a2['tilt_azimuth_deg']:.0f} deg")

        # 2. intruder: reads, but its wind and motor never reach the advisor
        time.sleep(0.3)
        while status.try_recv() is not None:
            pass
        st0 = next_json(status, "a status before the intruder")
        for _ in range(10):
            intruder.put(key("wind"), json.dumps({"speed_mps": 9.0, "direction_from_deg": 0.0}),
                         encoding=zenoh.Encoding.APPLICATION_JSON)
            intruder.put(key("motor"), json.dumps({"motor": "A8", "source": "range-safety"}),
                         encoding=zenoh.Encoding.APPLICATION_JSON)
            time.sleep(0.1)
        time.sleep(0.5)
        while advice.try_recv() is not None:
            pass
        while status.try_recv() is not None:
            pass
        a3 = next_json(advice, "advice after the intruder")
        st1 = next_json(status, "a status after the intruder")
        assert a3["wind_speed_mps"] == 3.5 and a3["motor"] == a2["motor"], a3
        assert st1["wind_received"] == st0["wind_received"], (st0["wind_received"], st1["wind_received"])
        assert st1["motor_received"] == 0, st1["motor_received"]
        checks.append(f"intruder (field CA) reads advice #{a3['seq']}, but its 10 winds and 10 motors "
                      f"never reached the advisor (wind_received {st1['wind_received']}, motor_received 0)")
        # range-safety may select the motor: the refusal above is the ACL's, by name
        a4 = put_until(station, "motor", {"motor": "A8", "source": "range-safety"},
                       "advice with range-safety's A8", lambda m: m["motor"].startswith("A8"))
        checks.append(f"range-safety selects the motor: {a2['motor']} -> {a4['motor']}")

        # 3. no certificate, another CA, expired: refused; the valid one connects as a client
        refused("no certificate", tls_config("client", endpoint, field["ca_cert"]))
        oc = other["devices"][0]
        refused("another CA's anemometer-1", tls_config("client", endpoint, field["ca_cert"], oc["cert"], oc["key"]))
        xc = old["devices"][0]
        refused("an expired anemometer-1", tls_config("client", endpoint, field["ca_cert"], xc["cert"], xc["key"]))
        ok = zenoh.open(tls_config("client", endpoint, field["ca_cert"], *dev["anemometer-1"]))
        ok.close()
        checks.append("no certificate, another CA's and an expired (2020) certificate refused; "
                      "the valid one admitted in the same client mode")

        # 4. usrpwd on a second node: wrong password refused, right one admitted
        dictionary = f"{d}/usrpwd.txt"
        with open(dictionary, "w") as f:
            f.write("anemometer-1:right-horse-battery\n")
        os.chmod(dictionary, 0o600)
        pw_port = free_port()
        # usrpwd.json5 names its dictionary relative to where the node runs: run it in `d`.
        pw_log = tempfile.TemporaryFile(mode="w+")
        pw_node = start_node(tipoff, [
            "--config", os.path.abspath(args.config), "--pad", "pwpad",
            "--zenoh-config", os.path.join(REPO, "config/zenoh/usrpwd.json5"),
            "--listen", f"tcp/127.0.0.1:{pw_port}",
        ], pw_log, cwd=d)

        def usrpwd(password):
            conf = zenoh.Config.from_file(os.path.join(REPO, "config/zenoh/usrpwd-client.json5"))
            conf.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{pw_port}"]))
            conf.insert_json5("transport/auth/usrpwd/password", json.dumps(password))
            return conf

        def pw_probe():
            try:
                s = zenoh.open(usrpwd("right-horse-battery"))
            except Exception:
                return None
            s.close()
            return True

        wait_for("the usrpwd node to admit the right password", pw_probe)
        refused("a wrong password", usrpwd("change-me"))
        checks.append("usrpwd: a wrong password refused, the right one admitted")

        for s in sessions:
            s.close()
        sessions.clear()
        code = stop_node(node)
        assert code == 0, f"exit code {code}"
    except BaseException:
        show_log(log)
        raise
    finally:
        for s in sessions:
            s.close()
        stop_node(node)
        if pw_node is not None:
            stop_node(pw_node)
        tmp.cleanup()
    for c in checks:
        print(f"ok: {c}")
    print(f"python eclipse-zenoh TLS client: all {len(checks)} checks passed")


if __name__ == "__main__":
    main()
