"""The tipoff_msgs interface package read from its .msg files (msgs/ros2/tipoff_msgs/msg/).

A small reader of the ROS 2 .msg syntax the package uses: comments, constants, scalars, strings,
bounded and unbounded sequences, fixed arrays and nested types. It is independent of the Rust
code on purpose: the interop scripts build their types from the .msg files alone.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PACKAGE = "tipoff_msgs"
MSG_DIR = REPO / "msgs" / "ros2" / PACKAGE / "msg"


@dataclass(frozen=True)
class Field:
    name: str
    base: str  # e.g. "float64", "string", "tipoff_msgs/TrajectorySummary", "builtin_interfaces/Time"
    array: str | None  # None: scalar; "": unbounded sequence; "<=N": bounded; "N": fixed


_LINE = re.compile(r"^(?P<type>\S+)\s+(?P<name>[a-z][a-z0-9_]*)(?P<rest>.*)$")


def parse_msg(text: str, package: str = PACKAGE) -> list[Field]:
    fields = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = _LINE.match(line)
        if not m:
            raise ValueError(f"cannot parse line {raw!r}")
        if "=" in m.group("rest") or "=" in m.group("name"):
            continue  # a constant
        spelling = m.group("type")
        array = None
        am = re.match(r"^(.*)\[(.*)\]$", spelling)
        if am:
            spelling, array = am.group(1), am.group(2)
        if "/" not in spelling and spelling not in PRIMITIVES and not spelling.startswith("string<="):
            spelling = f"{package}/{spelling}"
        fields.append(Field(m.group("name"), spelling, array))
    return fields


PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
}


def definitions() -> dict[str, str]:
    """`tipoff_msgs/msg/<Name>` → .msg text, for every file of the package."""
    return {f"{PACKAGE}/msg/{p.stem}": p.read_text() for p in sorted(MSG_DIR.glob("*.msg"))}
