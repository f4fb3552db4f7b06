#!/usr/bin/env python3
"""Flight to the ground: `tipoff simulate --json` against RocketPy with the same recovery device
in the same wind (issue 16).

The report's validation rocket (config/rockets/report-validation.toml, its constant-thrust 1/2A3,
0.914 m vertical rail, sea level, standard atmosphere, no airframe or thrust errors) flown twice
per wind: under the file's streamer (Cd 0.3 on 0.300 x 0.025 m, out at apogee) and under a
parachute (Cd 0.8 on a 0.30 m canopy, out at apogee; the same file with its [[recovery]] table
replaced, written to a temporary file). The wind is uniform with height in both (tipoff's
`--wind-profile uniform`, RocketPy's constant wind_u), blowing toward +x (east).

Compared, with the issue's goals: descent rate at the ground hit (within 3 %), flight time
(within 5 %) and landing distance from the pad (within 10 %). The script exits 1 when a goal is
missed. Needs RocketPy (bench/requirements.txt pins it) and a built `tipoff`:

    cargo build -p tipoff-node --bin tipoff      # or --release, then --tipoff target/release/tipoff
    .venv/bin/python bench/rocketpy_landing.py [--markdown]

The table and the reasons for the differences are in docs/validation.md.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rocketpy_compare import REPO, load_rocket, rocketpy_flight  # noqa: E402

GOALS = {"descent_rate_mps": 0.03, "landing_time_s": 0.05, "landing_distance_m": 0.10}
LABELS = {
    "descent_rate_mps": "descent rate (m/s)",
    "landing_time_s": "flight time (s)",
    "landing_distance_m": "landing distance (m)",
}
PARACHUTE = {"cd": 0.8, "diameter_m": 0.30}


def devices(rocket_file: dict) -> list[dict]:
    return rocket_file.get("recovery", [])


def cd_s(dev: dict) -> tuple[float, float]:
    """Cd·A (m²) and an equivalent radius (m) of a recovery device as the rocket file gives it."""
    if "area_m2" in dev:
        area = dev["area_m2"]
    elif dev["kind"] == "parachute":
        area = math.pi * dev["diameter_m"] ** 2 / 4
    else:
        area = dev["length_m"] * dev["width_m"]
    return dev["cd"] * area, math.sqrt(area / math.pi)


def parachute_variant(path: Path) -> Path:
    """The rocket file with its [[recovery]] table replaced by the parachute."""
    text = path.read_text()
    text = re.sub(r"\[\[recovery\]\].*?(?=\n\[|\Z)", "", text, flags=re.S)
    text += (
        "\n[[recovery]]\nkind = \"parachute\"\n"
        f"cd = {PARACHUTE['cd']}\ndiameter_m = {PARACHUTE['diameter_m']}\ndeploy = \"apogee\"\n"
    )
    f = tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False, dir=path.parent)
    f.write(text)
    f.close()
    return Path(f.name)


def ours(binary: Path, rocket: Path, wind_mps: float, rail_m: float) -> dict:
    cmd = [
        str(binary), "simulate", "--rocket", str(rocket), "--launcher", str(rail_m),
        "--wind", str(wind_mps), "--wind-from", "270", "--airframe-error", "0",
        "--thrust-misalignment", "0", "--wind-profile", "uniform", "--json",
    ]
    s = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["summary"]
    if s["outcome"]["kind"] != "landed":
        raise SystemExit(f"tipoff did not land: {s['outcome']}")
    return {k: s[k] for k in GOALS} | {"apogee_m": s["apogee_m"], "apogee_x_m": s["downrange_m"]}


def theirs(rk: dict, dev: dict, wind_mps: float, rail_m: float) -> dict:
    cds, radius = cd_s(dev)
    trigger = {"apogee": "apogee", "ejection": "apogee"}.get(dev.get("deploy", "ejection"))
    if trigger is None:
        trigger = float(dev["deploy_altitude_m"])
    chute = {
        "name": dev["kind"], "cd_s": cds, "trigger": trigger, "sampling_rate": 1000, "lag": 0,
        "radius": radius,
    }
    flight, _, _ = rocketpy_flight(rk, wind_mps, rail_m, parachute=chute)
    return {
        "descent_rate_mps": -flight.impact_velocity,
        "landing_time_s": flight.t_final,
        "landing_distance_m": math.hypot(flight.x_impact, flight.y_impact),
        "apogee_m": flight.apogee - flight.env.elevation,
        "apogee_x_m": flight.apogee_x,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tipoff", type=Path, default=REPO / "target" / "debug" / "tipoff")
    ap.add_argument("--rocket", type=Path, default=REPO / "config" / "rockets" / "report-validation.toml")
    ap.add_argument("--rail", type=float, default=0.914)
    ap.add_argument("--winds", type=float, nargs="+", default=[2.0, 5.0, 8.0])
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    try:
        import rocketpy  # noqa: F401
    except ImportError:
        print("RocketPy is not installed: pip install -r bench/requirements.txt", file=sys.stderr)
        return 2
    if not args.tipoff.exists():
        print(f"{args.tipoff} not found: cargo build -p tipoff-node --bin tipoff", file=sys.stderr)
        return 2

    variant = parachute_variant(args.rocket)
    missed = []
    try:
        cases = []
        for name, path in [("streamer", args.rocket), ("parachute", variant)]:
            rk = load_rocket(path)
            (dev,) = devices(rk["file"])
            for w in args.winds:
                cases.append((name, w, ours(args.tipoff, path, w, args.rail), theirs(rk, dev, w, args.rail)))
    finally:
        variant.unlink(missing_ok=True)

    if args.markdown:
        print("| device | wind (m/s) | quantity | tipoff | RocketPy | difference | goal |")
        print("|---|---:|---|---:|---:|---:|---:|")
    for name, w, a, b in cases:
        if not args.markdown:
            print(
                f"\n{name}, wind {w:g} m/s (apogee tipoff {a['apogee_m']:.1f} m at x {a['apogee_x_m']:+.1f} m, "
                f"RocketPy {b['apogee_m']:.1f} m at x {b['apogee_x_m']:+.1f} m)"
            )
        for key, goal in GOALS.items():
            d = (a[key] - b[key]) / abs(b[key])
            ok = abs(d) <= goal
            if not ok:
                missed.append(f"{name} {w:g} m/s {key}: {d * 100:+.1f} % (goal {goal * 100:.0f} %)")
            mark = "" if ok else " (missed)"
            if args.markdown:
                print(f"| {name} | {w:g} | {LABELS[key]} | {a[key]:.4g} | {b[key]:.4g} | {d * 100:+.2f} %{mark} | {goal * 100:.0f} % |")
            else:
                print(f"  {LABELS[key]:<22} {a[key]:>10.4g} {b[key]:>10.4g} {d * 100:>+8.2f} %{mark}")
    for m in missed:
        print("goal missed:", m, file=sys.stderr)
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
