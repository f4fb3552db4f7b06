"""Cross-check of the validation rocket's Barrowman Cp and static margin against RocketPy.

Run from the repo root with RocketPy installed (`pip install rocketpy`):
    .venv/bin/python bench/rocketpy_stability.py
    TIPOFF_BIN=target/release/tipoff .venv/bin/python bench/rocketpy_stability.py
It prints RocketPy's and tipoff's CNα, Cp and static margin side by side (docs/physics.md).
Not part of CI: RocketPy pulls in numpy/scipy/matplotlib.
"""

import json
import os
import subprocess
import sys

from rocketpy import Rocket

D = 0.013818
R = D / 2.0


def rocketpy_rocket(nose_kind: str) -> Rocket:
    # Table 1, stations from the nose tip ("nose_to_tail"). Mass and inertia are the loaded
    # values; RocketPy wants the motor-less mass, but with no motor added the loaded values are
    # the right ones to compare a static margin at the printed Cg.
    rocket = Rocket(
        radius=R,
        mass=0.00986,
        inertia=(1.3e-5, 1.3e-5, 1e-7),
        power_off_drag=0.38,
        power_on_drag=0.38,
        center_of_mass_without_motor=0.0832,
        coordinate_system_orientation="nose_to_tail",
    )
    rocket.add_nose(length=0.031, kind=nose_kind, position=0.0)
    rocket.add_trapezoidal_fins(
        n=3,
        root_chord=0.012,
        tip_chord=0.012,
        span=0.020,
        position=0.094,
        sweep_length=0.01154,
    )
    return rocket


def tipoff():
    # TIPOFF_BIN: a built binary (e.g. target/release/tipoff); default: cargo run.
    binary = os.environ.get("TIPOFF_BIN")
    cmd = [binary] if binary else ["cargo", "run", "--quiet", "--release", "-p", "tipoff-node", "--"]
    out = subprocess.run(
        cmd + ["stability", "--rocket", "config/rockets/report-validation.toml", "--json"],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout)


def main() -> int:
    ours = tipoff()
    print(f"{'':28} {'CNα (1/rad)':>12} {'Cp (mm)':>9} {'margin (cal)':>13}")
    print(
        f"{'tipoff (Barrowman)':28} {ours['cna_per_rad']:>12.3f} {ours['cp_m'] * 1e3:>9.2f}"
        f" {ours['static_margin_cal']:>13.3f}"
    )
    # RocketPy's "parabolic" nose puts its Cp at L/2, Barrowman's parabola, as ours does.
    for kind in ["parabolic"]:
        try:
            rocket = rocketpy_rocket(kind)
        except Exception as exc:  # a kind this RocketPy version lacks
            print(f"RocketPy nose '{kind}': {exc}")
            continue
        cna = rocket.total_lift_coeff_der(0.0)
        cp = rocket.cp_position(0.0)
        margin = rocket.static_margin(0.0)
        print(f"{'RocketPy nose ' + kind:28} {cna:>12.3f} {cp * 1e3:>9.2f} {margin:>13.3f}")
        for surface, position in rocket.aerodynamic_surfaces:
            print(f"    {surface.name:24} CNα {surface.clalpha(0.0):7.3f}  cp {surface.cpz * 1e3 + position.z * 1e3:7.2f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
