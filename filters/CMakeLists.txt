add_library(pptrack_filters STATIC voxel_grid.cpp ground_plane.cpp)
target_include_directories(pptrack_filters PUBLIC ${PROJECT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
target_link_libraries(pptrack_filters PUBLIC Eigen3::Eigen ${PCL_COMMON_LIBRARIES})
target_compile_definitions(pptrack_filters PUBLIC ${PCL_DEFINITIONS})
