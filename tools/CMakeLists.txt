# The subcommands, as a library: the `pptrack` executable and the config fuzz target share them.
add_library(pptrack_commands STATIC cli_common.cpp config_file.cpp
  commands/detect.cpp commands/bench.cpp commands/simulate.cpp commands/record.cpp commands/bag.cpp
  commands/track.cpp
  commands/map.cpp commands/report.cpp commands/thermal.cpp commands/thermal_pose.cpp
  commands/fixedcam.cpp commands/surveil.cpp
  bench/scenarios.cpp bench/clustering.cpp bench/thermal.cpp)
target_link_libraries(pptrack_commands PUBLIC pptrack_pipeline pptrack_viewer pptrack_bench CLI11::CLI11
  yaml-cpp PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_video
  ${PCL_IO_LIBRARIES})
target_include_directories(pptrack_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(pptrack_commands PRIVATE
  PPTRACK_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
pptrack_wiring(pptrack_commands)

add_executable(pptrack pptrack.cpp)
target_link_libraries(pptrack PRIVATE pptrack_commands ${PCL_IO_LIBRARIES})
pptrack_wiring(pptrack)

# The ROS node (issue 20), when roscpp is found (pipeline/io/ros/CMakeLists.txt).
if(TARGET pptrack_ros_live)
  add_executable(pptrack_ros ros/pptrack_ros.cpp)
  target_link_libraries(pptrack_ros PRIVATE pptrack_ros_live pptrack_run pptrack_navigation)
  target_include_directories(pptrack_ros PRIVATE ${PROJECT_SOURCE_DIR})
  pptrack_wiring(pptrack_ros)
  # A ROS package in the build tree (no catkin): `ROS_PACKAGE_PATH=build/ros roslaunch pptrack
  # pptrack.launch` finds the node and the launch folder (with the .rviz view) through it.
  set(_pkg ${CMAKE_BINARY_DIR}/ros/pptrack)
  file(MAKE_DIRECTORY ${_pkg})
  file(WRITE ${_pkg}/package.xml "<?xml version=\"1.0\"?>\n<package format=\"2\">\n"
    "  <name>pptrack</name>\n  <version>0.1.0</version>\n"
    "  <description>pptrack's people tracking node (build tree)</description>\n"
    "  <maintainer email=\"pptrack@localhost\">pptrack</maintainer>\n"
    "  <license>BSD</license>\n</package>\n")
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/ros/launch ${_pkg}/launch SYMBOLIC)
  add_custom_command(TARGET pptrack_ros POST_BUILD COMMAND ${CMAKE_COMMAND} -E create_symlink
    $<TARGET_FILE:pptrack_ros> ${_pkg}/pptrack_ros)
endif()

# Google Benchmark micro-benchmarks of the hot stages beside PCL's (run on demand, not a test).
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT PPTRACK_SANITIZE)
  add_executable(pptrack_microbench microbench.cpp)
  target_link_libraries(pptrack_microbench PRIVATE pptrack_commands benchmark::benchmark
    opencv_objdetect ${PCL_SEGMENTATION_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ${PCL_SEARCH_LIBRARIES})
  target_include_directories(pptrack_microbench PRIVATE ${PCL_INCLUDE_DIRS})
endif()
