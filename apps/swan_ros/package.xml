<?xml version="1.0"?>
<!-- The ROS package manifest of swan_ros, so that rospack and roslaunch find the node as
     pkg="swan" type="swan_ros". The build lays the package out in build/<preset>/ros/swan
     (this file, launch/, and the node); put that ros/ directory on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>swan</name>
  <version>0.1.0</version>
  <description>SWAN's vectored-thruster AUV simulation as a ROS 1 node (docs/ros.md)</description>
  <maintainer email="swan@invalid.example">SWAN</maintainer>
  <license>see the SWAN repository</license>
</package>
