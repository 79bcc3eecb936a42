# The pipeline, one static library per concern (a test links only the one it needs):
#   pptrack_core     frame, frame-source interface and its wrappers, detection, tracking,
#                    the image-plugin interface
#   pptrack_io       recorded and live inputs (PCD, TUM RGB-D, OpenNI2, image sequences)
#   pptrack_ros_io   ROS 1 bags (when ROS is found; the only library with ROS headers)
#   pptrack_sim      the simulator, its scenarios and renderers, synthetic thermal sequences
#   pptrack_plugins  the image-space plugins (thermal, fixed camera)
#   pptrack_surveil  the surveillance roles (camera station, centre, robot) and their MQTT link
#   pptrack_report   result files (writers beside their readers), evaluation, report, images
#   pptrack_run      composition: a spec → its source, the run loops, the settings (one table
#                    of every stage's settings, the YAML config file)
#   pptrack_bench    the trials and measurements behind `pptrack bench`, PCL's detector as peer
add_library(pptrack_core STATIC frame.cpp config.cpp people_detector.cpp people_tracking.cpp
  source.cpp image_plugin.cpp image_run.cpp files.cpp stop.cpp)
target_link_libraries(pptrack_core PUBLIC pptrack_people pptrack_filters Threads::Threads
  opencv_core PRIVATE opencv_calib3d opencv_imgproc)
target_include_directories(pptrack_core PUBLIC ${OpenCV_INCLUDE_DIRS})

add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(plugins)
add_subdirectory(surveil)
add_subdirectory(report)

add_library(pptrack_run STATIC open_source.cpp run.cpp settings.cpp)
target_link_libraries(pptrack_run PUBLIC pptrack_core pptrack_navigation
  PRIVATE pptrack_io pptrack_sim yaml-cpp)
if(PPTRACK_HAVE_ROS)  # bag: inputs (pipeline/io/ros)
  target_link_libraries(pptrack_run PRIVATE pptrack_ros_io)
  target_compile_definitions(pptrack_run PRIVATE PPTRACK_HAVE_ROS=1)
endif()

add_subdirectory(bench)

# All of it, for the command line.
add_library(pptrack_pipeline INTERFACE)
target_link_libraries(pptrack_pipeline INTERFACE pptrack_run pptrack_io pptrack_sim
  pptrack_plugins pptrack_surveil pptrack_report pptrack_bench)
if(PPTRACK_HAVE_ROS)
  target_link_libraries(pptrack_pipeline INTERFACE pptrack_ros_io)  # and PPTRACK_HAVE_ROS=1
endif()
