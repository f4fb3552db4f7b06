"""Checks of launch-scripts/ that need no ROS installation:

- tipoff.launch.xml: its `<executable>` command, with the launch arguments' defaults substituted,
  starts `tipoff` as a ROS 2 node named as the remaps say, and it stops cleanly;
- tipoff.launch.py: builds the same command line (its `launch` imports are stubbed);
- tipoff.service: restart on failure, SIGINT stop, RUST_LOG, and an ExecStart of `tipoff run`;
- zenoh-router.sh: starts the node in Zenoh router mode and stops cleanly.

Opens DDS, so it refuses to run unless loopback is the only interface (tests/ros2.sh).

    python tests/python/launch_check.py --tipoff target/debug/tipoff
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import subprocess
import sys
import types
import xml.etree.ElementTree as ET
from pathlib import Path

from msgdefs import REPO

LAUNCH = REPO / "launch-scripts"
RESULTS: list[bool] = []


def check(name: str, ok: bool, detail: str = "") -> None:
    RESULTS.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {name}{': ' + detail if detail else ''}", flush=True)


def only_loopback() -> bool:
    lines = Path("/proc/self/net/dev").read_text().splitlines()[2:]
    return sorted(line.split(":")[0].strip() for line in lines) == ["lo"]


def xml_command(tipoff: str) -> list[str]:
    """The executable's command of tipoff.launch.xml with every argument at its default."""
    path = LAUNCH / "tipoff.launch.xml"
    root = ET.parse(path).getroot()
    values: dict[str, str] = {}

    def subst(text: str) -> str:
        text = text.replace("$(dirname)", str(path.parent))
        return re.sub(r"\$\(var (\w+)\)", lambda m: values[m.group(1)], text)

    for arg in root.findall("arg"):
        values[arg.get("name")] = subst(arg.get("default", ""))
    values["tipoff"] = tipoff
    (exe,) = root.findall("executable")
    return shlex.split(subst(exe.get("cmd")))


def py_command(tipoff: str) -> list[str]:
    """The command tipoff.launch.py builds with its defaults (ROS 2 launch modules stubbed)."""
    for name in ["launch", "launch.actions", "launch.substitutions"]:
        sys.modules.setdefault(name, types.ModuleType(name))
    launch = sys.modules["launch"]
    launch.LaunchDescription = list
    for attr in ["DeclareLaunchArgument", "ExecuteProcess", "OpaqueFunction"]:
        setattr(sys.modules["launch.actions"], attr, lambda *a, **k: (a, k))
    sys.modules["launch.substitutions"].LaunchConfiguration = lambda name: name
    ns: dict = {"__file__": str(LAUNCH / "tipoff.launch.py"), "__name__": "tipoff_launch"}
    exec(compile((LAUNCH / "tipoff.launch.py").read_text(), "tipoff.launch.py", "exec"), ns)
    defaults = {k: v for k, (v, _) in ns["ARGUMENTS"].items()}
    defaults["tipoff"] = tipoff
    assert len(ns["generate_launch_description"]()) == len(defaults) + 1
    return ns["command"](defaults.__getitem__)[1]


def run(cmd: list[str], env_extra: dict[str, str], timeout: float = 60) -> tuple[int, str]:
    env = dict(os.environ, RUST_LOG="info", NO_COLOR="1", **env_extra)
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tipoff", required=True)
    args = ap.parse_args()
    if not only_loopback():
        print("refusing to open DDS outside a loopback-only network namespace (tests/ros2.sh)", file=sys.stderr)
        return 2
    tipoff = str(Path(args.tipoff).resolve())

    cmd = xml_command(tipoff)
    check("launch.xml passes the ROS 2 remaps", "--ros-args" in cmd and "__ns:=/" in cmd and "__node:=tipoff_pad1" in cmd,
          shlex.join(cmd[1:]))
    py = py_command(tipoff)
    # launch.py adds the wind remap only when asked (launch.xml's default remaps it to itself).
    check("launch.py builds the command of launch.xml", py == cmd[:-2], shlex.join(py[1:]))
    # Run it for a moment: insert --duration-s before --ros-args (which takes the rest).
    i = cmd.index("--ros-args")
    code, out = run(cmd[:i] + ["--duration-s", "2"] + cmd[i:], {"ROS_DOMAIN_ID": "43"})
    named = re.search(r"ROS 2 node running.*node=/tipoff_pad1", out) is not None
    check("the launch command starts the ROS 2 node /tipoff_pad1", named, "" if named else out[-2000:])
    check("and it stops cleanly", code == 0, f"exit code {code}")
    code, out = run(cmd[:i] + ["--duration-s", "2", "--ros-args", "-r", "__ns:=/pad2", "-r", "__node:=tipoff_pad2"],
                    {"ROS_DOMAIN_ID": "43"})
    check("remapped from the command line: /pad2/tipoff_pad2",
          code == 0 and re.search(r"ROS 2 node running.*node=/pad2/tipoff_pad2", out) is not None, out[-800:] if code else "")

    unit = (LAUNCH / "tipoff.service").read_text()
    keys = dict(re.findall(r"^(\w+)=(.*)$", unit, re.M))
    check("tipoff.service: Restart=on-failure, KillSignal=SIGINT, RUST_LOG=info",
          keys.get("Restart") == "on-failure" and keys.get("KillSignal") == "SIGINT"
          and "Environment=RUST_LOG=info" in unit)
    exec_start = shlex.split(keys.get("ExecStart", ""))
    check("tipoff.service runs `tipoff run --config ...`", exec_start[1:3] == ["run", "--config"], keys.get("ExecStart", ""))

    router = [str(LAUNCH / "zenoh-router.sh"), "--duration-s", "1"]
    code, out = run(router, {"TIPOFF": tipoff, "TIPOFF_ROUTER_LISTEN": "tcp/127.0.0.1:0"})
    check("zenoh-router.sh runs the node in router mode and stops", code == 0 and "--mode router" in out,
          "" if code == 0 else out[-1500:])

    passed = sum(RESULTS)
    print(f"launch_check: {passed} passed, {len(RESULTS) - passed} failed")
    return 0 if passed == len(RESULTS) else 1


if __name__ == "__main__":
    sys.exit(main())
