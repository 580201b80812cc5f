<?xml version="1.0"?>
<package format="2">
  <name>mazebot_ros</name>
  <version>0.1.0</version>
  <description>Launch files and RViz config of mazebot's ROS 1 nodes (written by `mazebot ros files`).</description>
  <maintainer email="mazebot@example.org">mazebot</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rviz</exec_depend>
</package>
