# The virtual OpenNI2 camera (issue 25): a driver libOpenNI2 loads from its driver repository,
# serving the simulator. Nothing links it; `scripts/openni2-sim CMD` runs CMD with OpenNI2
# reading build/openni2/OpenNI.ini, whose repository is build/openni2/Drivers: this driver and
# OpenNI2's own OniFile (.oni playback), linked from the system's driver folder.
find_path(OPENNI2_DRIVER_INCLUDE_DIR Driver/OniDriverAPI.h PATH_SUFFIXES openni2)
find_path(OPENNI2_SYSTEM_DRIVERS libOniFile.so.0
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/OpenNI2/Drivers /usr/lib/OpenNI2/Drivers)
if(NOT OPENNI2_DRIVER_INCLUDE_DIR OR NOT OPENNI2_SYSTEM_DRIVERS)
  message(STATUS "OpenNI2 driver API or OniFile driver not found: no virtual OpenNI2 camera")
  return()
endif()

set(PPTRACK_OPENNI2_DIR ${CMAKE_BINARY_DIR}/openni2 CACHE INTERNAL "")
add_library(pptrack_openni2_sim MODULE sim_driver.cpp)
# The static pptrack libraries are position-independent executables' code (Debian's GCC builds
# -fPIE); binding every symbol inside the module (only the oniDriver* entry points exported)
# lets them link into it as they are.
target_link_libraries(pptrack_openni2_sim PRIVATE pptrack_sim
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map -Wl,-Bsymbolic)
target_include_directories(pptrack_openni2_sim PRIVATE ${OPENNI2_DRIVER_INCLUDE_DIR})
# Debian's libOpenNI2 loads the repository's lib*.so.0.
set_target_properties(pptrack_openni2_sim PROPERTIES SUFFIX .so.0
  LIBRARY_OUTPUT_DIRECTORY ${PPTRACK_OPENNI2_DIR}/Drivers LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
file(MAKE_DIRECTORY ${PPTRACK_OPENNI2_DIR}/Drivers)
file(CREATE_LINK ${OPENNI2_SYSTEM_DRIVERS}/libOniFile.so.0
  ${PPTRACK_OPENNI2_DIR}/Drivers/libOniFile.so.0 SYMBOLIC)
file(WRITE ${PPTRACK_OPENNI2_DIR}/OpenNI.ini
  "; Written by pptrack's build: OpenNI2 with the virtual camera (scripts/openni2-sim)\n"
  "[Log]\nVerbosity=3\nLogToConsole=0\nLogToFile=0\n\n[Drivers]\n"
  "Repository=${PPTRACK_OPENNI2_DIR}/Drivers\n")
