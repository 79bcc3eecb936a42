# The subcommands, as a library: the `pptrack` executable and the config fuzz target share them.
add_library(pptrack_commands STATIC cli_common.cpp config_file.cpp
  commands/detect.cpp commands/bench.cpp commands/simulate.cpp commands/track.cpp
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

# Google Benchmark micro-benchmarks of the hot stages beside PCL's (run on demand, not a test).
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT PPTRACK_SANITIZE)
  add_executable(pptrack_microbench microbench.cpp)
  target_link_libraries(pptrack_microbench PRIVATE pptrack_commands benchmark::benchmark
    opencv_objdetect ${PCL_SEGMENTATION_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ${PCL_SEARCH_LIBRARIES})
  target_include_directories(pptrack_microbench PRIVATE ${PCL_INCLUDE_DIRS})
endif()
