"""NMEA 0183 wind sentences built by pynmea2, an encoder independent of tipoff's decoder.

Prints one JSON object per line: the rendered sentence (pynmea2 computes the checksum) and the
wind it means, converted here (not by tipoff): speed in m/s and direction from true north in
degrees, for a sensor whose north mark points at NORTH_OFFSET_DEG and a magnetic declination of
DECLINATION_DEG. Used by tests/tests/integration/anemometer.rs.
"""

import json
import sys

import pynmea2

NORTH_OFFSET_DEG = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
DECLINATION_DEG = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0

# Exact unit definitions: the knot is 1852 m/h, the statute mile 1609.344 m.
TO_MPS = {"M": 1.0, "K": 1000.0 / 3600.0, "N": 1852.0 / 3600.0, "S": 1609.344 / 3600.0}

out = []
for talker, angle, ref, speed, unit in [
    ("WI", "041.1", "R", "01.0", "N"),
    ("II", "338", "R", "16.36", "N"),
    ("WI", "39", "R", "1.3", "M"),
    ("WI", "200.5", "T", "7.2", "K"),
    ("ML", "359.9", "R", "3.5", "S"),
    ("WI", "0", "R", "0.0", "M"),
]:
    msg = pynmea2.MWV(talker, "MWV", (angle, ref, speed, unit, "A"))
    out.append(
        {
            "sentence": msg.render(),
            "speed_mps": float(speed) * TO_MPS[unit],
            "from_deg": (float(angle) + NORTH_OFFSET_DEG) % 360.0,
        }
    )
for dir_t, dir_m, kn, mps in [("270.0", "268.5", "12.4", "6.4"), ("", "10.0", "5.0", "")]:
    msg = pynmea2.MWD("WI", "MWD", (dir_t, "T", dir_m, "M", kn, "N", mps, "M"))
    from_deg = float(dir_t) if dir_t else (float(dir_m) + DECLINATION_DEG) % 360.0
    speed = float(mps) if mps else float(kn) * TO_MPS["N"]
    out.append({"sentence": msg.render(), "speed_mps": speed, "from_deg": from_deg})

# Not samples: status V and a wrong checksum (pynmea2's sentence with its last digit changed).
bad = pynmea2.MWV("WI", "MWV", ("100", "R", "60.0", "M", "V")).render()
out.append({"sentence": bad, "speed_mps": None, "from_deg": None, "reject": "invalid"})
good = pynmea2.MWV("WI", "MWV", ("100", "R", "60.0", "M", "A")).render()
flipped = good[:-1] + ("0" if good[-1] != "0" else "1")
out.append({"sentence": flipped, "speed_mps": None, "from_deg": None, "reject": "bad_checksum"})

for o in out:
    print(json.dumps(o))
