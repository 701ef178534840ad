# shoal_msgs — a ROS 2 interface package, built by colcon in a ROS 2 workspace (README.md,
# "Use with ROS 2 and Foxglove"). shoal's own CMake build never enters this directory.
cmake_minimum_required(VERSION 3.8)
project(shoal_msgs)

find_package(ament_cmake REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Waypoint.msg"
  "msg/VehicleState.msg"
  "msg/FleetState.msg"
  "msg/VehicleCommand.msg"
  "msg/FleetEvent.msg"
  DEPENDENCIES builtin_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
