include(GoogleTest)

# Scratch files of the tests live in the build tree, so that two checkouts (or a build and its
# sanitized twin) testing at once do not share directories.
set(PPTRACK_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp/)
file(MAKE_DIRECTORY ${PPTRACK_TEST_TMPDIR})

# Everything the suite runs, and nothing else: `cmake --build B --target pptrack_tests`
# (scripts/test --sanitize, whose tests need neither the pptrack executable nor the benches).
add_custom_target(pptrack_tests)

# One executable per module; real data found through $PPTRACK_DATA or ../shared/data.
function(pptrack_test name)
  add_executable(${name} ${name}.cpp)
  add_dependencies(pptrack_tests ${name})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  pptrack_wiring(${name})
  target_compile_definitions(${name} PRIVATE
    PPTRACK_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    PPTRACK_BIN="$<TARGET_FILE:pptrack>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 300 ENVIRONMENT "TEST_TMPDIR=${PPTRACK_TEST_TMPDIR}"
    ${PPTRACK_TEST_PROPERTIES})
endfunction()

pptrack_test(voxel_grid_test pptrack_io pptrack_sim ${PCL_FILTERS_LIBRARIES})
pptrack_test(ground_plane_test pptrack_io pptrack_sim)
pptrack_test(euclidean_clustering_test pptrack_io pptrack_sim ${PCL_SEGMENTATION_LIBRARIES}
  ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES})
pptrack_test(subclustering_test pptrack_sim)
pptrack_test(camera_test pptrack_sim)
pptrack_test(hog_classifier_test pptrack_io pptrack_sim ${PCL_PEOPLE_LIBRARIES})
pptrack_test(dalal_triggs_hog_test pptrack_io pptrack_people opencv_core opencv_imgproc
  opencv_imgcodecs opencv_objdetect)
pptrack_test(pcd_source_test pptrack_io pptrack_sim ${PCL_IO_LIBRARIES})
pptrack_test(people_detector_test pptrack_io pptrack_sim pptrack_pcl_reference)
pptrack_test(people_tracking_test pptrack_io pptrack_sim)
pptrack_test(simulator_test pptrack_sim pptrack_io)
pptrack_test(tracking_test pptrack_people opencv_core opencv_imgproc)
pptrack_test(mot_eval_test pptrack_report)
pptrack_test(mapping_test pptrack_mapping pptrack_sim)
pptrack_test(navigation_test pptrack_navigation pptrack_sim)
pptrack_test(fault_injection_test pptrack_sim)
pptrack_test(tum_source_test pptrack_run pptrack_io pptrack_sim opencv_core opencv_imgcodecs)
pptrack_test(live_source_test pptrack_run pptrack_sim)
pptrack_test(run_test pptrack_run pptrack_report pptrack_sim)
pptrack_test(settings_test pptrack_run)
pptrack_test(files_test pptrack_core)
pptrack_test(image_sequence_test pptrack_io opencv_core opencv_imgcodecs)
pptrack_test(mean_shift_test pptrack_sim opencv_core opencv_imgproc opencv_video)
pptrack_test(thermal_detect_test pptrack_sim opencv_core opencv_imgcodecs)
pptrack_test(pose_test pptrack_sim opencv_core opencv_imgproc)
pptrack_test(thermal_plugin_test pptrack_plugins pptrack_sim opencv_core opencv_imgproc)
pptrack_test(fixed_camera_test pptrack_plugins pptrack_report pptrack_sim opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
pptrack_test(colour_target_test pptrack_people)
pptrack_test(surveillance_test pptrack_surveil)
pptrack_test(mqtt_test pptrack_surveil)
if(TARGET pptrack_ros_io)  # built with ROS
  pptrack_test(bag_source_test pptrack_run pptrack_ros_io pptrack_ros_bag pptrack_sim)
  pptrack_test(result_bag_test pptrack_run pptrack_ros_io pptrack_ros_bag pptrack_sim)
endif()

# The live OpenNI2 path through the virtual camera, one CTest test for the executable: it runs
# under scripts/openni2-sim (the build's OpenNI.ini bind-mounted in a private mount namespace;
# exit 77, a skip, where that is not allowed). CMake 3.25's gtest_discover_tests would run each
# case without the wrapper (it honours CROSSCOMPILING_EMULATOR only when cross-compiling).
if(TARGET pptrack_openni2_sim)
  add_executable(openni2_live_test openni2_live_test.cpp)
  add_dependencies(pptrack_tests openni2_live_test)
  add_dependencies(openni2_live_test pptrack_openni2_sim)
  target_link_libraries(openni2_live_test PRIVATE pptrack_run pptrack_io pptrack_report pptrack_sim
    ${PCL_IO_LIBRARIES} GTest::gtest_main)
  target_include_directories(openni2_live_test PRIVATE ${PROJECT_SOURCE_DIR})
  pptrack_wiring(openni2_live_test)
  target_compile_definitions(openni2_live_test PRIVATE PPTRACK_BIN="$<TARGET_FILE:pptrack>")
  if(PPTRACK_PROCESS_TESTS)
    add_dependencies(openni2_live_test pptrack)
  endif()
  add_test(NAME OpenNI2Live.VirtualCameraRecordPlaybackFaults
    COMMAND env PPTRACK_OPENNI2_INI=${PPTRACK_OPENNI2_DIR}/OpenNI.ini
      TEST_TMPDIR=${PPTRACK_TEST_TMPDIR} ${PROJECT_SOURCE_DIR}/scripts/openni2-sim
      $<TARGET_FILE:openni2_live_test>)
  set_tests_properties(OpenNI2Live.VirtualCameraRecordPlaybackFaults PROPERTIES
    TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

if(PPTRACK_PROCESS_TESTS)
  # The benches' measurements (PCL's app, whole simulated runs): what sanitizers look for is in
  # the unit and parser tests already, and under ASan these take minutes.
  pptrack_test(bench_test pptrack_bench)
  pptrack_test(cli_test pptrack_sim ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json
    opencv_core opencv_imgproc opencv_videoio opencv_imgcodecs)
  add_dependencies(cli_test pptrack)
  # Its broker tests run three processes each, paced by the wall clock: never two of them at once.
  set(PPTRACK_TEST_PROPERTIES RESOURCE_LOCK surveil_processes)
  pptrack_test(surveil_sim_test pptrack_surveil nlohmann_json::nlohmann_json opencv_core)
  unset(PPTRACK_TEST_PROPERTIES)
  add_dependencies(surveil_sim_test pptrack)
  if(TARGET pptrack_ros_io)
    pptrack_test(bag_cli_test)
    add_dependencies(bag_cli_test pptrack)
  endif()
  if(TARGET pptrack_ros)  # roscore, rosbag play, the node and this test as ROS nodes
    pptrack_test(ros_node_test pptrack_ros_live)
    add_dependencies(ros_node_test pptrack pptrack_ros)
    target_compile_definitions(ros_node_test PRIVATE
      PPTRACK_ROS_PACKAGE_PATH="${CMAKE_BINARY_DIR}/ros")
  endif()
endif()
