add_library(pptrack_pcl_reference STATIC pcl_reference.cpp)
target_link_libraries(pptrack_pcl_reference PUBLIC pptrack_filters pptrack_people
  PRIVATE ${PCL_LIBRARIES})

add_executable(pptrack pptrack.cpp cli_common.cpp detect_command.cpp bench_command.cpp
  simulate_command.cpp track_command.cpp scenarios_bench.cpp map_command.cpp config_file.cpp)
target_link_libraries(pptrack PRIVATE pptrack_pipeline pptrack_pcl_reference CLI11::CLI11 yaml-cpp
  nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_video
  ${PCL_IO_LIBRARIES})
target_compile_definitions(pptrack PRIVATE
  PPTRACK_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
