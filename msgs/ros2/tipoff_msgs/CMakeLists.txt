cmake_minimum_required(VERSION 3.8)
project(tipoff_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/WindSample.msg"
  "msg/MotorSelection.msg"
  "msg/FlightCard.msg"
  "msg/LaunchAdvice.msg"
  "msg/TrajectorySample.msg"
  "msg/TrajectorySummary.msg"
  "msg/TrajectoryPreview.msg"
  "msg/NodeStatus.msg"
  "msg/WindSourceStatus.msg"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
