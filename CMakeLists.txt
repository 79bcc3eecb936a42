cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: Debian 12's VTK config (pulled in by PCL) needs MPI::MPI_C.
project(pptrack VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Position-independent code everywhere: the virtual OpenNI2 camera (pipeline/io/openni2_sim) is a
# driver module that links the simulator's static libraries. Without semantic interposition the
# compiler still inlines and calls directly within a library, as in a -fPIE build.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PPTRACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PPTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PPTRACK_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz) instead of the tests" OFF)
# The tests that run the pptrack executable (cli_test) or several processes and whole simulated
# trials (surveil_sim_test). The sanitized suite leaves them out: it holds what sanitizers find
# (unit, parser, fuzz-corpus and fault tests) and does not run the long trials a second time.
option(PPTRACK_PROCESS_TESTS
  "Build the tests that spawn pptrack processes, and the benches' measurement tests" ON)

# ROS 1 bags as input (`bag:FILE.bag`), from Debian's ROS packages (scripts/setup installs
# them). AUTO: on when they are found; a build without them builds everything else.
set(PPTRACK_ROS AUTO CACHE STRING "ROS 1 support (bag: input): ON, OFF or AUTO (when found)")
set_property(CACHE PPTRACK_ROS PROPERTY STRINGS AUTO ON OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths relative to the checkout in ccache's keys, so that a clone in another folder (CI's)
  # hits what this one compiled.
  set(PPTRACK_CCACHE ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PPTRACK_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${PPTRACK_CCACHE})
  # With debug info (the sanitized build's RelWithDebInfo) ccache hashes the build folder too,
  # as the objects name it, unless the source folder is mapped out of them: without the map a
  # clone elsewhere missed every object of that build.
  add_compile_options(
    "$<$<CONFIG:Debug,RelWithDebInfo>:-fdebug-prefix-map=${PROJECT_SOURCE_DIR}=.>")
endif()

# Only the PCL modules pptrack really uses, so that VTK & co. are not dragged into every target.
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus search kdtree segmentation people
  visualization)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect video videoio calib3d
  tracking)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap 1.9 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-deprecated-declarations -fno-semantic-interposition)
# GNU gold links the test executables 4x faster than ld.bfd (people_detector_test: 0.8 s vs 3.3 s),
# and a build links 60 of them.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=gold PPTRACK_HAVE_GOLD)
if(PPTRACK_HAVE_GOLD)
  add_link_options(-fuse-ld=gold)
endif()
# Flag binding, wiring and test code (tools/, tests/): their time is spent in the library they
# call, so a Release build compiles them at -O1, which halves what GCC spends on CLI11's and
# GoogleTest's inline code at -O3 (tools/cli_common.cpp: 26 s -> 15 s), and the sanitized build
# at -O0. pptrack_wiring(target).
function(pptrack_wiring target)
  if(PPTRACK_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  else()
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endfunction()
if(PPTRACK_SANITIZE)
  # Any finding fails the run: UBSan does not recover, ASan aborts by default.
  # -O1 with line tables only (-g1), after the build type's -O2 -g: the reports still name
  # file:line, and a translation unit compiles in half the time (tools/cli_common.cpp: 51 s at
  # -O2 -g, 27 s at -O1 -g1).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's malloc alignment under ASan and frees with its own scheme, which
  # breaks on clouds that the (uninstrumented) PCL libraries allocated: keep PCL's ABI.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(PPTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PPTRACK_FUZZ needs clang (libFuzzer): CXX=clang++ CC=clang")
  endif()
  # Coverage for libFuzzer in pptrack's own code; ASan + UBSan turn silent faults into findings.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  set(PPTRACK_BUILD_TESTS OFF)
endif()

add_subdirectory(filters)
add_subdirectory(people)
add_subdirectory(mapping)
add_subdirectory(pipeline)
add_subdirectory(tools)

if(PPTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PPTRACK_BUILD_TESTS OR PPTRACK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
