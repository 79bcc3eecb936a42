# ROS 1 bags (issue 20): bag: input and results written into bags (track --bag-out);
# pptrack_ros_io is the only library that includes ROS headers.
#
# Debian's ROS packages are found by their headers and libraries, not by their CMake configs:
# those of the message packages (sensor_msgs, ...) need catkin, and rosbag_storage's pulls
# pluginlib and ament's CMake, which run a `python3` (a pyenv one first on PATH fails) and add
# targets of their own. The messages are headers only; reading a bag needs rosbag_storage and
# the three libraries under it.
set(PPTRACK_HAVE_ROS OFF PARENT_SCOPE)
if(PPTRACK_ROS STREQUAL "OFF")
  message(STATUS "ROS: off (PPTRACK_ROS=OFF): no bag: input")
  return()
endif()
find_path(PPTRACK_ROSBAG_INCLUDE rosbag/bag.h)
find_path(PPTRACK_ROS_MSGS_INCLUDE sensor_msgs/PointCloud2.h)
find_path(PPTRACK_TF2_MSGS_INCLUDE tf2_msgs/TFMessage.h)
# The results' messages (result_messages.hpp).
find_path(PPTRACK_RESULT_MSGS_INCLUDE visualization_msgs/MarkerArray.h nav_msgs/OccupancyGrid.h
  geometry_msgs/PoseArray.h)
# rosbag/bag.h includes pluginlib's and class_loader's headers, which Debian puts one level down.
find_path(PPTRACK_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(PPTRACK_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(PPTRACK_RCUTILS_INCLUDE rcutils/types.h PATH_SUFFIXES rcutils)
find_path(PPTRACK_RCPPUTILS_INCLUDE rcpputils/filesystem_helper.hpp PATH_SUFFIXES rcpputils)
find_path(PPTRACK_AMENT_INDEX_INCLUDE ament_index_cpp/get_resource.hpp PATH_SUFFIXES ament_index_cpp)
find_library(PPTRACK_ROSBAG_STORAGE_LIB rosbag_storage)
find_library(PPTRACK_ROSCPP_SERIALIZATION_LIB roscpp_serialization)
find_library(PPTRACK_ROSTIME_LIB rostime)
find_library(PPTRACK_CPP_COMMON_LIB cpp_common)
find_library(PPTRACK_CONSOLE_BRIDGE_LIB console_bridge)
set(_ros_parts PPTRACK_ROSBAG_INCLUDE PPTRACK_ROS_MSGS_INCLUDE PPTRACK_TF2_MSGS_INCLUDE
  PPTRACK_RESULT_MSGS_INCLUDE
  PPTRACK_PLUGINLIB_INCLUDE PPTRACK_CLASS_LOADER_INCLUDE PPTRACK_RCUTILS_INCLUDE
  PPTRACK_RCPPUTILS_INCLUDE PPTRACK_AMENT_INDEX_INCLUDE PPTRACK_ROSBAG_STORAGE_LIB
  PPTRACK_ROSCPP_SERIALIZATION_LIB PPTRACK_ROSTIME_LIB PPTRACK_CPP_COMMON_LIB
  PPTRACK_CONSOLE_BRIDGE_LIB)
set(_ros_missing "")
foreach(part ${_ros_parts})
  if(NOT ${part})
    list(APPEND _ros_missing ${part})
  endif()
endforeach()
if(_ros_missing)
  if(PPTRACK_ROS STREQUAL "ON")
    message(FATAL_ERROR "ROS: PPTRACK_ROS=ON but not found: ${_ros_missing} "
      "(scripts/setup installs Debian's ROS packages)")
  endif()
  message(STATUS "ROS: not found (${_ros_missing}): no bag: input; scripts/setup installs it")
  return()
endif()
message(STATUS "ROS: found (rosbag_storage ${PPTRACK_ROSBAG_STORAGE_LIB}): bag: input")

# The headers and libraries of a bag reader or writer (pptrack_ros_io; a test writing bags).
add_library(pptrack_ros_bag INTERFACE)
target_include_directories(pptrack_ros_bag SYSTEM INTERFACE ${PPTRACK_ROSBAG_INCLUDE}
  ${PPTRACK_ROS_MSGS_INCLUDE} ${PPTRACK_TF2_MSGS_INCLUDE} ${PPTRACK_RESULT_MSGS_INCLUDE}
  ${PPTRACK_PLUGINLIB_INCLUDE}
  ${PPTRACK_CLASS_LOADER_INCLUDE} ${PPTRACK_RCUTILS_INCLUDE} ${PPTRACK_RCPPUTILS_INCLUDE}
  ${PPTRACK_AMENT_INDEX_INCLUDE})
target_link_libraries(pptrack_ros_bag INTERFACE ${PPTRACK_ROSBAG_STORAGE_LIB}
  ${PPTRACK_ROSCPP_SERIALIZATION_LIB} ${PPTRACK_ROSTIME_LIB} ${PPTRACK_CPP_COMMON_LIB}
  ${PPTRACK_CONSOLE_BRIDGE_LIB})

add_library(pptrack_ros_io STATIC bag_source.cpp bag_bench.cpp transform_tree.cpp ros_convert.cpp
  result_messages.cpp result_bag.cpp)
target_link_libraries(pptrack_ros_io PUBLIC pptrack_core pptrack_navigation
  PRIVATE pptrack_io pptrack_ros_bag)
# The peer of `pptrack bench bag`: pcl_conversions (libpcl-conversions-dev; its header includes
# roscpp's ros/ros.h). Without it the bench measures pptrack's reader alone.
find_path(PPTRACK_PCL_CONVERSIONS_INCLUDE pcl_conversions/pcl_conversions.h)
find_path(PPTRACK_PCL_MSGS_INCLUDE pcl_msgs/PointIndices.h)
find_path(PPTRACK_ROSCPP_INCLUDE ros/ros.h)
if(PPTRACK_PCL_CONVERSIONS_INCLUDE AND PPTRACK_PCL_MSGS_INCLUDE AND PPTRACK_ROSCPP_INCLUDE)
  set_source_files_properties(bag_bench.cpp PROPERTIES
    COMPILE_DEFINITIONS PPTRACK_HAVE_PCL_CONVERSIONS=1)
  target_include_directories(pptrack_ros_io SYSTEM PRIVATE ${PPTRACK_PCL_CONVERSIONS_INCLUDE}
    ${PPTRACK_PCL_MSGS_INCLUDE} ${PPTRACK_ROSCPP_INCLUDE} ${PCL_INCLUDE_DIRS})
  message(STATUS "ROS: pcl_conversions found: bench bag has its peer")
endif()
target_compile_definitions(pptrack_ros_io INTERFACE PPTRACK_HAVE_ROS=1)
set(PPTRACK_HAVE_ROS ON PARENT_SCOPE)

# The pptrack_ros node's library (topics in, results out, parameters): roscpp, found as the rest
# (libroscpp-dev; ros/ros.h includes xmlrpcpp's headers by their bare names).
find_path(PPTRACK_XMLRPCPP_INCLUDE XmlRpcValue.h PATH_SUFFIXES xmlrpcpp)
find_library(PPTRACK_ROSCPP_LIB roscpp)
find_library(PPTRACK_ROSCONSOLE_LIB rosconsole)
find_library(PPTRACK_XMLRPCPP_LIB xmlrpcpp)
if(PPTRACK_ROSCPP_INCLUDE AND PPTRACK_XMLRPCPP_INCLUDE AND PPTRACK_ROSCPP_LIB AND
   PPTRACK_ROSCONSOLE_LIB AND PPTRACK_XMLRPCPP_LIB)
  add_library(pptrack_ros_live STATIC topic_source.cpp result_publisher.cpp ros_params.cpp)
  target_include_directories(pptrack_ros_live SYSTEM PUBLIC ${PPTRACK_ROSCPP_INCLUDE}
    ${PPTRACK_XMLRPCPP_INCLUDE})
  target_link_libraries(pptrack_ros_live PUBLIC pptrack_ros_io pptrack_ros_bag pptrack_run
    ${PPTRACK_ROSCPP_LIB} ${PPTRACK_ROSCONSOLE_LIB} ${PPTRACK_XMLRPCPP_LIB})
  message(STATUS "ROS: roscpp found: the pptrack_ros node")
else()
  message(STATUS "ROS: roscpp not found (libroscpp-dev): no pptrack_ros node")
endif()
