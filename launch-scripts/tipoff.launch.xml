<?xml version="1.0"?>
<!--
  ROS 2 launch file for one tipoff pad node:
    ros2 launch launch-scripts/tipoff.launch.xml pad:=pad2 namespace:=/pad2 config:=/etc/tipoff/pad2.toml
  The node is not a colcon package, so it is started as an executable; the remaps are passed as
  `ros2 launch` passes them to any node (`- -ros-args -r __ns:=… -r __node:=…`). The config should
  say transport = "ros2" or "both" (see config/ros2.toml); ROS_DOMAIN_ID comes from the
  environment unless the config sets [ros2] domain_id. The message package is msgs/ros2/tipoff_msgs.
-->
<launch>
  <arg name="tipoff" default="tipoff" description="the tipoff binary: a name on PATH or a path"/>
  <arg name="config" default="$(dirname)/../config/ros2.toml" description="node config (TOML)"/>
  <arg name="pad" default="pad1" description="pad name: topics /tipoff/PAD/{wind,motor,advice,preview,status}"/>
  <arg name="namespace" default="/" description="the node's namespace, e.g. /pad2"/>
  <arg name="node_name" default="tipoff_$(var pad)" description="the node's name"/>
  <arg name="wind_topic" default="/tipoff/$(var pad)/wind" description="where wind samples arrive"/>
  <arg name="log_level" default="info" description="RUST_LOG"/>

  <executable
      cmd="$(var tipoff) run --config $(var config) --pad $(var pad) --ros-args -r __ns:=$(var namespace) -r __node:=$(var node_name) -r /tipoff/$(var pad)/wind:=$(var wind_topic)"
      name="$(var node_name)"
      output="screen"
      sigterm_timeout="10">
    <env name="RUST_LOG" value="$(var log_level)"/>
  </executable>
</launch>
