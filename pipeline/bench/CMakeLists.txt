# PCL's own people detector, the peer pptrack is tested and measured against. One translation
# unit instantiates its templates; everything else sees a small interface.
add_library(pptrack_pcl_reference STATIC pcl_reference.cpp)
target_link_libraries(pptrack_pcl_reference PUBLIC pptrack_filters pptrack_people
  PRIVATE ${PCL_LIBRARIES})

# The trials and measurements behind `pptrack bench`: the commands print what these return.
add_library(pptrack_bench STATIC scenario_trial.cpp follow_trial.cpp map_bench.cpp
  clustering_measure.cpp camera_speed.cpp thermal_eval.cpp tracker_bench.cpp
  render_bench.cpp detect_bench.cpp)
target_link_libraries(pptrack_bench PUBLIC pptrack_run pptrack_report pptrack_pcl_reference pptrack_surveil pptrack_sim
  pptrack_io
  PRIVATE opencv_imgproc opencv_video opencv_tracking)
