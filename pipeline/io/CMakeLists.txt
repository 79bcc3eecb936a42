# Inputs: PCD files and directories, TUM RGB-D sequences, OpenNI2 devices and recordings (OpenNI2's
# own API; its recorder), image and video sequences; the virtual OpenNI2 camera.
add_library(pptrack_io STATIC pcd_source.cpp tum_source.cpp openni2_source.cpp openni2_record.cpp
  openni2_threads.cpp image_sequence.cpp depth_image.cpp)
target_link_libraries(pptrack_io PUBLIC pptrack_core
  PRIVATE ${PCL_IO_LIBRARIES} ${OPENNI2_LIBRARY} opencv_imgcodecs opencv_imgproc opencv_videoio)
# OpenNI2 itself (PCL's find_package found it): the sources and the recorder use its API.
target_include_directories(pptrack_io PRIVATE ${OPENNI2_INCLUDE_DIR})
add_subdirectory(openni2_sim)

# ROS 1 bags: their own library, so that nothing else sees a ROS header (ros/CMakeLists.txt).
add_subdirectory(ros)
set(PPTRACK_HAVE_ROS ${PPTRACK_HAVE_ROS} PARENT_SCOPE)
