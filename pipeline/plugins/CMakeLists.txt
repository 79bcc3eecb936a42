# The image-space plugins on the ImagePlugin interface: thermal (Fig. 3) and fixed cameras.
add_library(pptrack_plugins STATIC thermal_plugin.cpp fixed_camera.cpp)
target_link_libraries(pptrack_plugins PUBLIC pptrack_core PRIVATE yaml-cpp opencv_imgproc)
