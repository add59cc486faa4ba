# The ROS 1 front end (docs/ros.md).
#  - swan_ros_frames: the Y-up -> ENU/FLU maps (Eigen only), tested everywhere.
#  - swan_ros_bridge: the SWAN side of the node (C++20, no ROS): scenario, Simulation, outputs.
#  - swan_ros: the node, built only when Debian's roscpp, rosbag and message headers are found
#    (scripts/deps.sh installs them). It is C++17: Debian's ROS 1 message headers use
#    std::allocator<void>::rebind, which C++20 removed, so it sees SWAN only through
#    vehicle_bridge.hpp.
add_library(swan_ros_frames STATIC ros_frames.cpp)
target_include_directories(swan_ros_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swan_ros_frames PUBLIC swan::common PRIVATE swan_warnings)

add_library(swan_ros_bridge STATIC vehicle_bridge.cpp)
target_include_directories(swan_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swan_ros_bridge PRIVATE swan_ros_frames swan::io swan::sim swan::wrist
                      nlohmann_json::nlohmann_json swan_warnings)

# Debian's roscpp has a pkg-config file; its rosbag CMake config pulls in ROS 2's pluginlib and
# ament (which fail without ament_package), so rosbag is found by its header and libraries.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SWAN_ROSCPP QUIET IMPORTED_TARGET roscpp)
endif()
find_path(SWAN_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(SWAN_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(SWAN_CLASS_LOADER_INCLUDE_DIR class_loader/multi_library_class_loader.hpp PATH_SUFFIXES class_loader)
find_path(SWAN_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
find_path(SWAN_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(SWAN_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_library(SWAN_ROSBAG_LIBRARY rosbag)
find_library(SWAN_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(SWAN_CONSOLE_BRIDGE_LIBRARY console_bridge)
find_path(SWAN_ROS_MSG_INCLUDE_DIR sensor_msgs/Imu.h)
set(swan_ros_missing "")
foreach(var SWAN_ROSCPP_FOUND SWAN_ROSBAG_INCLUDE_DIR SWAN_PLUGINLIB_INCLUDE_DIR SWAN_CLASS_LOADER_INCLUDE_DIR
            SWAN_AMENT_INDEX_INCLUDE_DIR SWAN_RCPPUTILS_INCLUDE_DIR SWAN_RCUTILS_INCLUDE_DIR SWAN_ROSBAG_LIBRARY SWAN_ROSBAG_STORAGE_LIBRARY
            SWAN_CONSOLE_BRIDGE_LIBRARY SWAN_ROS_MSG_INCLUDE_DIR)
  if(NOT ${var})
    list(APPEND swan_ros_missing ${var})
  endif()
endforeach()
if(NOT swan_ros_missing)
  foreach(header sensor_msgs/Imu.h sensor_msgs/JointState.h nav_msgs/Odometry.h geometry_msgs/WrenchStamped.h
                 geometry_msgs/PoseStamped.h rosgraph_msgs/Clock.h std_msgs/Float64MultiArray.h std_msgs/String.h)
    if(NOT EXISTS ${SWAN_ROS_MSG_INCLUDE_DIR}/${header})
      list(APPEND swan_ros_missing ${header})
    endif()
  endforeach()
endif()
if(swan_ros_missing)
  message(STATUS "swan_ros: not building the ROS node (missing: ${swan_ros_missing}); scripts/deps.sh installs Debian's ROS 1")
  return()
endif()
message(STATUS "swan_ros: building the ROS node (roscpp ${SWAN_ROSCPP_VERSION})")

add_executable(swan_ros swan_ros.cpp)
set_target_properties(swan_ros PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# ROS's headers are system headers: SWAN's warning flags are not theirs.
target_include_directories(swan_ros SYSTEM PRIVATE ${SWAN_ROSBAG_INCLUDE_DIR} ${SWAN_PLUGINLIB_INCLUDE_DIR}
                           ${SWAN_CLASS_LOADER_INCLUDE_DIR} ${SWAN_AMENT_INDEX_INCLUDE_DIR} ${SWAN_RCPPUTILS_INCLUDE_DIR}
                           ${SWAN_RCUTILS_INCLUDE_DIR} ${SWAN_ROS_MSG_INCLUDE_DIR})
target_link_libraries(swan_ros PRIVATE swan_ros_bridge PkgConfig::SWAN_ROSCPP ${SWAN_ROSBAG_LIBRARY}
                      ${SWAN_ROSBAG_STORAGE_LIBRARY} ${SWAN_CONSOLE_BRIDGE_LIBRARY} swan_warnings)
install(TARGETS swan_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A ROS package in the build tree (ros/swan: package.xml, launch/, the node), so that with
# ROS_PACKAGE_PATH=<build>/ros `roslaunch swan swan.launch ...` finds the node (docs/ros.md).
set(SWAN_ROS_PACKAGE_DIR ${PROJECT_BINARY_DIR}/ros/swan)
configure_file(package.xml ${SWAN_ROS_PACKAGE_DIR}/package.xml COPYONLY)
configure_file(launch/swan.launch ${SWAN_ROS_PACKAGE_DIR}/launch/swan.launch COPYONLY)
add_custom_command(TARGET swan_ros POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:swan_ros> ${SWAN_ROS_PACKAGE_DIR}/swan_ros
  VERBATIM)
