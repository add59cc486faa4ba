<!-- swan_ros with its parameters (docs/ros.md "Parameters"):
       ROS_PACKAGE_PATH=build/release/ros roslaunch swan swan.launch scenario:=$PWD/scenarios/paper/fig8_dock_plus90.yaml control:=scenario out:=$PWD/out/ros
     The clients of the node run on the simulated clock (use_sim_time). -->
<launch>
  <arg name="scenario"/>
  <arg name="control" default="vehicle"/>
  <arg name="lockstep" default="true"/>
  <arg name="timeout" default="5.0"/>
  <arg name="start_timeout" default="30.0"/>
  <arg name="real_time_factor" default="0"/>
  <arg name="overrides" default=""/>
  <arg name="out" default=""/>
  <arg name="bag" default=""/>
  <param name="use_sim_time" value="true"/>
  <node pkg="swan" type="swan_ros" name="swan_ros" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="control" value="$(arg control)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="start_timeout" value="$(arg start_timeout)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="overrides" value="$(arg overrides)"/>
    <param name="out" value="$(arg out)"/>
    <param name="bag" value="$(arg bag)"/>
  </node>
</launch>
