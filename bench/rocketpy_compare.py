#!/usr/bin/env python3
"""Cross-check of `tipoff simulate` against RocketPy (an independent 6-DOF simulator).

The report's validation rocket (Table 1, config/rockets/report-validation.toml) with its
constant-thrust 1/2A3 (3.8 N for 0.325 s), a 0.914 m vertical rail, sea level, standard
atmosphere, no airframe or thrust errors, and a constant wind of 0, 5 and 10 m/s blowing toward
+x (east). For each wind: apogee, tip-off velocity, peak angle of attack after tip-off, and the
horizontal velocity and flight-path angle at burnout, from both; then both are timed side by
side, in-process (`tipoff simulate --repeat N` times its own flights, RocketPy is timed around
`Flight(...)`), and the ratio printed.

RocketPy is not part of CI. Set it up once:

    python3 -m venv .venv && .venv/bin/pip install rocketpy
    cargo build --release -p tipoff-node
    .venv/bin/python bench/rocketpy_compare.py [--markdown]

Differences and their reasons are discussed in docs/validation.md.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import time
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
G0 = 9.80665


def load_rocket(path: Path) -> dict:
    """The rocket file's numbers, with the airframe CG and inertia derived from the pinned
    loaded values the way estimator/src/rocket.rs does (motor = uniform cylinder ending at the
    nozzle station)."""
    r = tomllib.loads(path.read_text())
    m = r["motor"]["constant"]
    mass = r["mass"]
    motor_aft = mass["motor_aft_m"]
    motor_cg = motor_aft - m["length_m"] / 2
    mm = m["total_mass_kg"]
    rad = m["diameter_m"] / 2
    mi = mm * (3 * rad**2 + m["length_m"] ** 2) / 12
    ma = mass["airframe_mass_kg"]
    lcg = mass["loaded_cg_m"]
    li = mass["loaded_inertia_kg_m2"]
    acg = ((ma + mm) * lcg - mm * motor_cg) / ma
    ai = li - mi - mm * (motor_cg - lcg) ** 2 - ma * (acg - lcg) ** 2
    drag = r["aero"]["drag"]
    span = r["fins"]["span_m"]
    cd0 = drag.get("cd0", drag.get("base", 0.0) + drag.get("per_span_per_m", 0.0) * span)
    sweep = r["fins"].get("sweep_m")
    if sweep is None:
        sweep = span * math.tan(math.radians(r["fins"].get("sweep_angle_deg", 0.0)))
    return {
        "file": r,
        "motor": m,
        "airframe_cg_m": acg,
        "airframe_inertia_kg_m2": ai,
        "cd0": cd0,
        "sweep_m": sweep,
    }


def rocketpy_flight(rk: dict, wind_mps: float, rail_m: float, parachute: dict | None = None):
    """Builds and flies the rocket in RocketPy; returns (flight, seconds taken by Flight()).
    With `parachute` (name, cd_s, trigger, radius) it flies on to the ground under it
    (bench/rocketpy_landing.py), else it stops at apogee."""
    from rocketpy import Environment, Flight, GenericMotor, Rocket

    r = rk["file"]
    m = rk["motor"]
    env = Environment(latitude=0, longitude=0, elevation=0, gravity=G0)
    # Standard atmosphere (pressure and temperature None) with a constant wind toward east.
    env.set_atmospheric_model(
        type="custom_atmosphere",
        pressure=None,
        temperature=None,
        wind_u=[(0, wind_mps), (10000, wind_mps)],
        wind_v=[(0, 0.0), (10000, 0.0)],
    )
    length = m["length_m"]
    rad = m["diameter_m"] / 2
    casing = m["total_mass_kg"] - m["propellant_mass_kg"]
    casing_i = casing * (3 * rad**2 + length**2) / 12
    motor = GenericMotor(
        thrust_source=m["thrust_n"],
        burn_time=m["burn_time_s"],
        chamber_radius=rad,
        chamber_height=length,
        chamber_position=length / 2,
        propellant_initial_mass=m["propellant_mass_kg"],
        nozzle_radius=rad / 3,
        dry_mass=casing,
        center_of_dry_mass_position=length / 2,
        dry_inertia=(casing_i, casing_i, casing * rad**2 / 2),
        nozzle_position=0,
        coordinate_system_orientation="nozzle_to_combustion_chamber",
    )
    rocket = Rocket(
        radius=r["nose"]["diameter_m"] / 2,
        mass=r["mass"]["airframe_mass_kg"],
        inertia=(rk["airframe_inertia_kg_m2"], rk["airframe_inertia_kg_m2"], 1e-7),
        power_off_drag=rk["cd0"],
        power_on_drag=rk["cd0"],
        center_of_mass_without_motor=rk["airframe_cg_m"],
        coordinate_system_orientation="nose_to_tail",
    )
    rocket.add_motor(motor, position=r["mass"]["motor_aft_m"])
    # Barrowman's "parabola" r = R·sqrt(x/L) is RocketPy's power series with n = 1/2.
    rocket.add_nose(length=r["nose"]["length_m"], kind="powerseries", power=0.5, position=0.0)
    f = r["fins"]
    rocket.add_trapezoidal_fins(
        n=f["count"],
        root_chord=f["root_chord_m"],
        tip_chord=f["tip_chord_m"],
        span=f["span_m"],
        position=f["position_m"],
        sweep_length=rk["sweep_m"],
    )
    if parachute is not None:
        rocket.add_parachute(**parachute)
    t0 = time.perf_counter()
    flight = Flight(
        rocket=rocket,
        environment=env,
        rail_length=rail_m,
        inclination=90,
        heading=90,
        terminate_on_apogee=parachute is None,
    )
    return flight, time.perf_counter() - t0, rocket


def rocketpy_figures(flight, burn_s: float) -> dict:
    """The figures `tipoff simulate` reports, read off RocketPy's solution. The α window is
    the 3DOF's: from tip-off until, after burnout, the air speed falls below the tip-off speed."""
    t_tip = flight.out_of_rail_time
    v_tip = flight.out_of_rail_velocity
    a_peak, t_peak = 0.0, t_tip
    t = t_tip
    while t < flight.apogee_time:
        if t > burn_s and flight.free_stream_speed(t) < v_tip:
            break
        a = math.radians(abs(flight.angle_of_attack(t)))
        if a > a_peak:
            a_peak, t_peak = a, t
        t += 0.0002
    vx = flight.vx(burn_s)
    vz = flight.vz(burn_s)
    return {
        "apogee_m": flight.apogee - flight.env.elevation,
        "time_to_apogee_s": flight.apogee_time,
        "downrange_m": flight.apogee_x,
        "v_tip_mps": v_tip,
        "t_tip_s": t_tip,
        "alpha_peak_rad": a_peak,
        "t_alpha_peak_s": t_peak,
        "vx_burnout_mps": vx,
        "gamma_burnout_rad": math.atan2(vx, vz),
    }


def tipoff(binary: Path, rocket: Path, wind_mps: float, rail_m: float, repeat: int) -> tuple[dict, dict, float]:
    cmd = [
        str(binary),
        "simulate",
        "--rocket",
        str(rocket),
        "--launcher",
        str(rail_m),
        "--wind",
        str(wind_mps),
        "--wind-from",
        "270",  # blowing toward 90° = east = +x, as RocketPy's wind_u
        "--airframe-error",
        "0",
        "--thrust-misalignment",
        "0",
        # The ascent only, in RocketPy's constant wind (this script predates the landing).
        "--wind-profile",
        "uniform",
        "--to-apogee",
        "--json",
        "--repeat",
        str(repeat),
    ]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - t0
    doc = json.loads(out)
    return doc["summary"], doc.get("timing", {}), wall


# (key, label, scale below which the difference is shown absolute rather than relative)
KEYS = [
    ("apogee_m", "apogee (m)", 1.0),
    ("v_tip_mps", "tip-off speed (m/s)", 0.1),
    ("alpha_peak_rad", "α peak (rad)", 0.01),
    ("vx_burnout_mps", "Vx at burnout (m/s)", 0.5),
    ("gamma_burnout_rad", "γ at burnout (rad)", 0.005),
    ("downrange_m", "downrange at apogee (m)", 1.0),
]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tipoff", type=Path, default=REPO / "target" / "release" / "tipoff")
    ap.add_argument("--rocket", type=Path, default=REPO / "config" / "rockets" / "report-validation.toml")
    ap.add_argument("--rail", type=float, default=0.914)
    ap.add_argument("--winds", type=float, nargs="+", default=[0.0, 5.0, 10.0])
    ap.add_argument("--repeat-rocketpy", type=int, default=3, help="RocketPy flights timed per wind")
    ap.add_argument("--repeat-tipoff", type=int, default=500, help="tipoff flights timed per wind")
    ap.add_argument("--markdown", action="store_true", help="print Markdown tables for docs/")
    args = ap.parse_args()

    try:
        import rocketpy  # noqa: F401
    except ImportError:
        print("RocketPy is not installed: .venv/bin/pip install rocketpy", file=sys.stderr)
        return 2
    if not args.tipoff.exists():
        print(f"{args.tipoff} not found: cargo build --release -p tipoff-node", file=sys.stderr)
        return 2

    rk = load_rocket(args.rocket)
    burn_s = rk["motor"]["burn_time_s"]
    rows, timings = [], []
    for w in args.winds:
        rp_times, flight = [], None
        for _ in range(max(1, args.repeat_rocketpy)):
            flight, dt, rocket = rocketpy_flight(rk, w, args.rail)
            rp_times.append(dt)
        rp = rocketpy_figures(flight, burn_s)
        ours, timing, wall = tipoff(args.tipoff, args.rocket, w, args.rail, args.repeat_tipoff)
        rows.append((w, rp, ours))
        t_rp = statistics.median(rp_times)
        t_ours = timing.get("median_s", float("nan"))
        timings.append((w, t_rp, t_ours, wall))
        if w == args.winds[0]:
            print(
                f"RocketPy rocket: static margin {rocket.static_margin(0):.3f} cal at lift-off, "
                f"{rocket.static_margin(burn_s):.3f} at burnout; CNα {rocket.total_lift_coeff_der(0):.3f}; "
                f"CG {rocket.center_of_mass(0):.4f} → {rocket.center_of_mass(burn_s):.4f} m",
                file=sys.stderr,
            )

    if args.markdown:
        print("| wind (m/s) | quantity | tipoff 3DOF | RocketPy 6DOF | difference |")
        print("|---:|---|---:|---:|---:|")
    for w, rp, ours in rows:
        if not args.markdown:
            print(f"\nwind {w:g} m/s toward +x")
            print(f"  {'quantity':<26} {'tipoff':>11} {'RocketPy':>11} {'diff':>9}")
        for key, label, scale in KEYS:
            a, b = ours[key], rp[key]
            if a is None:
                a = float("nan")
            if abs(b) >= scale:
                dtext = f"{(a - b) / abs(b) * 100:+.1f} %"
            else:
                dtext = f"{a - b:+.2g}"
            if args.markdown:
                print(f"| {w:g} | {label} | {a:.4g} | {b:.4g} | {dtext} |")
            else:
                print(f"  {label:<26} {a:>11.4g} {b:>11.4g} {dtext:>9}")

    print()
    if args.markdown:
        print("| wind (m/s) | RocketPy per flight | tipoff per flight | ratio | tipoff process (wall) |")
        print("|---:|---:|---:|---:|---:|")
    else:
        print(f"  {'wind':>5} {'RocketPy':>12} {'tipoff':>12} {'ratio':>9} {'tipoff process':>15}")
    for w, t_rp, t_ours, wall in timings:
        ratio = t_rp / t_ours if t_ours > 0 else float("nan")
        if args.markdown:
            print(f"| {w:g} | {t_rp * 1e3:.0f} ms | {t_ours * 1e6:.0f} µs | {ratio:.0f}× | {wall * 1e3:.0f} ms |")
        else:
            print(f"  {w:>5g} {t_rp * 1e3:>10.0f} ms {t_ours * 1e6:>10.0f} µs {ratio:>8.0f}× {wall * 1e3:>12.0f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
