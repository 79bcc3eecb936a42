# Results: the run's files as sinks (writers beside their readers), detection JSON, annotated
# images and video, plots, MOT evaluation, the HTML report.
add_library(pptrack_report STATIC output.cpp annotate.cpp report.cpp mot_eval.cpp mot_io.cpp
  track_outputs.cpp image_outputs.cpp recording.cpp)
target_link_libraries(pptrack_report PUBLIC pptrack_core pptrack_navigation
  PRIVATE pptrack_io nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio)

# `track --view` (PCLVisualizer, VTK) in a library of its own, so that only the command line
# links VTK.
add_library(pptrack_viewer STATIC viewer.cpp)
target_link_libraries(pptrack_viewer PUBLIC pptrack_core PRIVATE ${PCL_VISUALIZATION_LIBRARIES} X11)
target_include_directories(pptrack_viewer PRIVATE ${PCL_INCLUDE_DIRS})
