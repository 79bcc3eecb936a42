add_library(pptrack_pipeline STATIC
  frame.cpp pcd_source.cpp config.cpp people_detector.cpp output.cpp annotate.cpp
  synthetic_scene.cpp sim_render.cpp scenario.cpp simulator.cpp real_people.cpp source.cpp
  people_tracking.cpp mot_eval.cpp mot_io.cpp navigation.cpp tum_source.cpp report.cpp
  openni2_source.cpp thermal_synth.cpp image_sequence.cpp pose_synth.cpp
  image_plugin.cpp thermal_plugin.cpp fixed_camera.cpp surveillance.cpp
  mqtt_link.cpp surveil_sim.cpp run.cpp track_outputs.cpp open_source.cpp)
target_link_libraries(pptrack_pipeline PUBLIC pptrack_mapping pptrack_people pptrack_filters
  Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp PkgConfig::MOSQUITTO opencv_core opencv_imgproc opencv_imgcodecs
          opencv_videoio opencv_calib3d
          ${PCL_IO_LIBRARIES})
target_include_directories(pptrack_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})

# `track --view` (PCLVisualizer, VTK) in a library of its own, so that only the command line
# links VTK.
add_library(pptrack_viewer STATIC viewer.cpp)
target_link_libraries(pptrack_viewer PUBLIC pptrack_pipeline PRIVATE ${PCL_VISUALIZATION_LIBRARIES} X11)
target_include_directories(pptrack_viewer PRIVATE ${PCL_INCLUDE_DIRS})
