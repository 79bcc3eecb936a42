# The simulator: scenarios, the RGB-D renderer, people from a real recording, synthetic thermal
# sequences and body poses.
add_library(pptrack_sim STATIC simulator.cpp scenario.cpp sim_render.cpp synthetic_scene.cpp
  real_people.cpp thermal_synth.cpp pose_synth.cpp)
target_link_libraries(pptrack_sim PUBLIC pptrack_core PRIVATE pptrack_io opencv_imgproc
  nlohmann_json::nlohmann_json)
if(PPTRACK_SANITIZE)
  # The sanitized build instruments all of pptrack but the renderer: it reads no outside data,
  # and instrumented it took most of the simulated runs' time (perf: 72 % of
  # FaultInjection.Baseline was SimRenderer::Render; 98 s -> 18 s). The normal suite tests it.
  set_source_files_properties(sim_render.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-O2")
endif()
