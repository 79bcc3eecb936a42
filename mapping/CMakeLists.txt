# The map: OctoMap occupancy, its floor grid, BFS planning. Only this library sees OctoMap.
add_library(pptrack_mapping STATIC grid.cpp bfs.cpp occupancy.cpp controller.cpp)
target_link_libraries(pptrack_mapping PUBLIC pptrack_filters
  PRIVATE ${OCTOMAP_LIBRARIES} opencv_core opencv_imgproc)
target_include_directories(pptrack_mapping PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# The robot's navigation: the map from tracked frames, plans and commands.
add_library(pptrack_navigation STATIC navigation.cpp)
target_link_libraries(pptrack_navigation PUBLIC pptrack_mapping pptrack_core)
