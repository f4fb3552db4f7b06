"""rosbags, an independent ROS 2 message implementation, on the tipoff_msgs package.

    python tests/python/rihs_check.py hashes
        Parses every .msg of the package with rosbags, registers the types in a Jazzy typestore
        and prints `{"tipoff_msgs/msg/<Name>": "RIHS01_…", …}` (rosbags' REP 2011 hashes), plus
        the standard types of the published test vectors.

    python tests/python/rihs_check.py decode TYPE HEXFILE
        Decodes a CDR payload (hex text, with its 4-byte encapsulation header) as TYPE with
        rosbags and prints it as JSON.
"""

from __future__ import annotations

import json
import math
import sys

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from msgdefs import definitions

STANDARD = [
    "std_msgs/msg/String",
    "std_msgs/msg/Int32",
    "std_msgs/msg/Float64",
    "geometry_msgs/msg/Vector3Stamped",
    "builtin_interfaces/msg/Time",
]


def typestore():
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name, text in definitions().items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def plain(value):
    """A decoded rosbags message as JSON-able data (NaN as a string)."""
    if hasattr(value, "__dataclass_fields__"):
        return {k: plain(getattr(value, k)) for k in value.__dataclass_fields__ if k != "__msgtype__"}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy arrays of numeric sequences
        return plain(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def main(argv: list[str]) -> int:
    store = typestore()
    if argv[:1] == ["hashes"]:
        names = list(definitions()) + STANDARD
        print(json.dumps({n: store.hash_rihs01(n) for n in names}, indent=1, sort_keys=True))
        return 0
    if len(argv) == 3 and argv[0] == "decode":
        data = bytes.fromhex(open(argv[2]).read().strip())
        msg = store.deserialize_cdr(data, argv[1])
        print(json.dumps(plain(msg)))
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
