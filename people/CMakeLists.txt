add_library(pptrack_people STATIC
  camera.cpp person.cpp euclidean_clustering.cpp subclustering.cpp
  hog_classifier.cpp opencv_hog.cpp pcl_hog.cpp
  particle_filter.cpp hungarian.cpp color_histogram.cpp search.cpp tracker.cpp mean_shift.cpp thermal_detect.cpp pose.cpp
  fixed_camera_detect.cpp colour_target.cpp)
target_link_libraries(pptrack_people PUBLIC pptrack_filters
  PRIVATE opencv_core opencv_imgproc opencv_objdetect opencv_video ${PCL_PEOPLE_LIBRARIES})
target_include_directories(pptrack_people PRIVATE ${OpenCV_INCLUDE_DIRS})
