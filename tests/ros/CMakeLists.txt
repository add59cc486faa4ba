# The ROS front end: the frame maps everywhere (no ROS needed), and, when the node is built, the
# tests with real parts (a rosmaster on a free port, the node, a rospy client; docs/ros.md "Tests").
swan_add_test(ros_frames_test SOURCES ros_frames_test.cpp LIBS swan_ros_frames swan_ros_bridge swan::control)
target_compile_definitions(ros_frames_test PRIVATE SWAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(NOT TARGET swan_ros)
  return()
endif()
# In the sanitizer build the node runs under ASan + UBSan (with leak detection) in these tests too.
# Debian's rospy lives with /usr/bin/python3 (as numpy and pytest do).
find_program(SWAN_ROS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
execute_process(COMMAND ${SWAN_ROS_PYTHON} -c "import rospy, rosbag, rosmaster, roslaunch, pytest, sensor_msgs.msg, nav_msgs.msg, geometry_msgs.msg, std_msgs.msg, rosgraph_msgs.msg"
                RESULT_VARIABLE swan_ros_python_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT swan_ros_python_rc EQUAL 0)
  message(WARNING "swan_ros: rospy, rosbag, rosmaster or pytest missing for ${SWAN_ROS_PYTHON}; "
                  "the ROS integration tests are not registered (scripts/deps.sh installs them)")
  return()
endif()
foreach(case mission_waypoints mission_dock_goal client_killed interrupted bad_commands goal_refused roslaunch)
  add_test(NAME ros_${case}
    COMMAND ${SWAN_ROS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_ros_node.py -k test_${case})
  set_tests_properties(ros_${case} PROPERTIES LABELS ros TIMEOUT 1500
    ENVIRONMENT "SWAN_ROS_NODE=$<TARGET_FILE:swan_ros>;SWAN_ROS_PACKAGE_PATH=${PROJECT_BINARY_DIR}/ros;SWAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
