# The simulator: scenarios, the RGB-D renderer, people from a real recording, synthetic thermal
# sequences and body poses.
add_library(pptrack_sim STATIC simulator.cpp scenario.cpp sim_render.cpp synthetic_scene.cpp
  real_people.cpp thermal_synth.cpp pose_synth.cpp)
target_link_libraries(pptrack_sim PUBLIC pptrack_core PRIVATE pptrack_io opencv_imgproc
  nlohmann_json::nlohmann_json)
