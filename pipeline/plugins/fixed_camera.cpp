#include "pipeline/plugins/fixed_camera.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace pptrack {

bool ReadCalibration(const std::string& path, std::vector<CameraCalibration>* cameras,
                     std::string* error) {
  cameras->clear();
  YAML::Node root;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a folder, not a calibration file";
    return false;
  }
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    *error = path + ": cannot open";
    return false;
  } catch (const YAML::Exception& e) {
    *error = path + ": not YAML (" + e.msg + ", line " + std::to_string(e.mark.line + 1) + ")";
    return false;
  } catch (const std::exception& e) {
    *error = path + ": cannot read (" + e.what() + ")";
    return false;
  }
  const YAML::Node list = root.IsMap() ? root["cameras"] : YAML::Node();
  if (!list || !list.IsSequence() || list.size() == 0) {
    *error = path + ": no `cameras:` list";
    return false;
  }
  std::set<std::string> names;
  for (std::size_t c = 0; c < list.size(); ++c) {
    const YAML::Node cam = list[c];
    CameraCalibration calib;
    try {
      calib.name = cam["name"] ? cam["name"].as<std::string>() : "camera" + std::to_string(c + 1);
    } catch (const YAML::Exception&) {
      *error = path + ": camera " + std::to_string(c + 1) + ": its name is not a string";
      return false;
    }
    const std::string where = path + ": camera '" + calib.name + "'";
    if (!names.insert(calib.name).second) {
      *error = where + " is listed twice";
      return false;
    }
    const YAML::Node pairs = cam["pairs"];
    if (!pairs || !pairs.IsSequence()) {
      *error = where + ": no `pairs:` list of [u, v, x, y]";
      return false;
    }
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      double v[4];
      bool ok = pairs[i].IsSequence() && pairs[i].size() == 4;
      for (std::size_t k = 0; ok && k < 4; ++k) {
        try {
          v[k] = pairs[i][k].as<double>();
          ok = std::isfinite(v[k]);
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
      if (!ok) {
        *error = where + ": pair " + std::to_string(i + 1) + " is not 4 finite numbers u, v, x, y";
        return false;
      }
      calib.image.emplace_back(float(v[0]), float(v[1]));
      calib.map.emplace_back(float(v[2]), float(v[3]));
    }
    std::string why;
    if (!FloorHomography::Fit(calib.image, calib.map, &calib.homography, &why)) {
      *error = where + ": " + why;
      return false;
    }
    cameras->push_back(calib);
  }
  return true;
}

bool FixedCameraPlugin::DoProcess(const ImageFrame& frame, ImageResult* result,
                                  std::string* error) {
  if (!checked_ && !config_.IsValid(error)) return false;  // once: it does not change
  checked_ = true;
  for (const ImageBox& b : blobs_.Apply(frame.image)) {
    ImageDetection d;
    d.box = b;
    result->detections.push_back(d);
  }
  result->state = "watching";
  return true;
}

}  // namespace pptrack
