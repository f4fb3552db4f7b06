"""ROS 2 launch description for one tipoff pad node (the Python twin of tipoff.launch.xml).

    ros2 launch launch-scripts/tipoff.launch.py pad:=pad2 namespace:=/pad2

tipoff is not a colcon package, so it runs as a process with the remaps `ros2 launch` would give
a node (`--ros-args -r __ns:=... -r __node:=...`). SIGINT stops it cleanly: it drops its ROS
node before the context, so peers see it leave.
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration

HERE = os.path.dirname(os.path.abspath(__file__))

ARGUMENTS = {
    "tipoff": ("tipoff", "the tipoff binary: a name on PATH or a path"),
    "config": (os.path.join(HERE, "..", "config", "ros2.toml"), "node config (TOML)"),
    "pad": ("pad1", "pad name: topics /tipoff/PAD/{wind,motor,rocket,advice,preview,status}"),
    "namespace": ("/", "the node's namespace, e.g. /pad2"),
    "node_name": ("", "the node's name (empty: tipoff_PAD)"),
    "wind_topic": ("", "where wind samples arrive (empty: /tipoff/PAD/wind)"),
    "log_level": ("info", "RUST_LOG"),
}


def command(get):
    """The command line for the argument values `get(name)`."""
    pad = get("pad")
    name = get("node_name") or f"tipoff_{pad}"
    cmd = [get("tipoff"), "run", "--config", get("config"), "--pad", pad,
           "--ros-args", "-r", f"__ns:={get('namespace')}", "-r", f"__node:={name}"]
    if get("wind_topic"):
        cmd += ["-r", f"/tipoff/{pad}/wind:={get('wind_topic')}"]
    return name, cmd


def _node(context):
    name, cmd = command(lambda k: LaunchConfiguration(k).perform(context))
    env = {"RUST_LOG": LaunchConfiguration("log_level").perform(context)}
    return [ExecuteProcess(cmd=cmd, name=name, additional_env=env, output="screen", sigterm_timeout="10")]


def generate_launch_description():
    declared = [DeclareLaunchArgument(k, default_value=v, description=d) for k, (v, d) in ARGUMENTS.items()]
    return LaunchDescription(declared + [OpaqueFunction(function=_node)])
