add_library(pptrack_people STATIC
  camera.cpp person.cpp euclidean_clustering.cpp subclustering.cpp
  hog_classifier.cpp opencv_hog.cpp dalal_triggs_hog.cpp area_resize.cpp pcl_hog.cpp
  particle_filter.cpp hungarian.cpp color_histogram.cpp search.cpp tracker.cpp mean_shift.cpp thermal_detect.cpp pose.cpp
  fixed_camera_detect.cpp colour_target.cpp)
target_link_libraries(pptrack_people PUBLIC pptrack_filters
  PRIVATE opencv_core opencv_imgproc opencv_objdetect opencv_video ${PCL_PEOPLE_LIBRARIES})
target_include_directories(pptrack_people PRIVATE ${OpenCV_INCLUDE_DIRS})
# pptrack's HOG: -O3 for GCC's full loop vectoriser (at -O2 it keeps to the cheapest loops); no
# errno from sqrt, so that it vectorises; and no fused multiply-adds, so that magnitudes and
# orientation votes round as in OpenCV's HOG (with FMA a pixel may pick another colour channel and
# its block move by 2e-3).
set_source_files_properties(dalal_triggs_hog.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off")
# The area resizing: OpenCV's float arithmetic in its order, so no fused multiply-adds either.
set_source_files_properties(area_resize.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off")
# The colour bins of a row at once: -O3 and no floating-point traps (none is ever enabled), so that
# GCC if-converts and vectorises BinsOf's loop; no fused multiply-adds, so that the kernel weights
# round as before.
set_source_files_properties(color_histogram.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-trapping-math;-ffp-contract=off")
