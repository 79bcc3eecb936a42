# Fuzz targets of every parser of outside data (issue 10). One source per target, built two ways:
# - normal build: linked with replay_main.cpp and run by CTest over the target's seed corpus and
#   the inputs of past findings (corpus/TARGET/), so every finding stays a regression test;
# - PPTRACK_FUZZ=ON (clang, scripts/fuzz): linked with libFuzzer.
set(PPTRACK_FUZZ_TARGETS pcd config poses ground_truth tracks octomap spec voc rects calib tags
    handoff mot_gt settings report)
set(fuzz_libs_pcd pptrack_io ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
set(fuzz_libs_config pptrack_commands)
set(fuzz_libs_poses pptrack_io)
set(fuzz_libs_ground_truth pptrack_report)
set(fuzz_libs_tracks pptrack_report)
set(fuzz_libs_octomap pptrack_mapping)
set(fuzz_libs_spec pptrack_run pptrack_sim)
set(fuzz_libs_voc pptrack_people)
set(fuzz_libs_rects pptrack_io)
set(fuzz_libs_calib pptrack_plugins)
set(fuzz_libs_tags pptrack_surveil)
set(fuzz_libs_handoff pptrack_surveil)
set(fuzz_libs_mot_gt pptrack_report)
set(fuzz_libs_settings pptrack_run)
set(fuzz_libs_report pptrack_report)

if(PPTRACK_SANITIZE)
  # The config target replays YAML through the track command's flags (tools/), which the
  # sanitized build leaves out; the library's reader of the same files is the settings target.
  list(REMOVE_ITEM PPTRACK_FUZZ_TARGETS config)
endif()
if(NOT PPTRACK_FUZZ)
  # The corpus runner, compiled once for all targets.
  add_library(pptrack_fuzz_replay OBJECT replay_main.cpp)
  pptrack_wiring(pptrack_fuzz_replay)
endif()
foreach(target IN LISTS PPTRACK_FUZZ_TARGETS)
  set(exe fuzz_${target})
  if(PPTRACK_FUZZ)
    add_executable(${exe} ${target}_fuzz.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} ${target}_fuzz.cpp $<TARGET_OBJECTS:pptrack_fuzz_replay>)
    add_dependencies(pptrack_tests ${exe})
    pptrack_wiring(${exe})
    add_test(NAME FuzzCorpus.${target}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(FuzzCorpus.${target} PROPERTIES TIMEOUT 120
                         ENVIRONMENT "TMPDIR=${CMAKE_BINARY_DIR}")
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_libs_${target}})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
endforeach()
