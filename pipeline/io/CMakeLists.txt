# Inputs: PCD files and directories, TUM RGB-D sequences, OpenNI2 devices and recordings (PCL's
# grabber), image and video sequences.
add_library(pptrack_io STATIC pcd_source.cpp tum_source.cpp openni2_source.cpp image_sequence.cpp)
target_link_libraries(pptrack_io PUBLIC pptrack_core
  PRIVATE ${PCL_IO_LIBRARIES} opencv_imgcodecs opencv_imgproc opencv_videoio)
