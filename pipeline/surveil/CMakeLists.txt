# Cooperative surveillance: the camera station, the control centre, the robot, their messages and
# MQTT link, and the simulated trial.
add_library(pptrack_surveil STATIC surveillance.cpp mqtt_link.cpp surveil_sim.cpp processes.cpp)
target_link_libraries(pptrack_surveil PUBLIC pptrack_plugins pptrack_sim pptrack_mapping
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::MOSQUITTO opencv_imgcodecs opencv_imgproc)
