#pragma once
/// @file The control centre's part of cooperative surveillance (cooperative-surveillance.txt
/// §2.2–§2.3, §3): people seen by several fixed cameras merged on the map, identified against
/// the authorised people's tag positions (a person with no tag within R is an intruder), and
/// the hand-off message to the robot (time, map position, colour model; JSON with a version).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "people/camera.hpp"
#include "people/color_histogram.hpp"

namespace pptrack {

/// @brief One rough position of an authorised person's tag (the paper's Zigbee network).
struct TagFix {
  double t = 0;  ///< [s]
  std::string tag;
  Eigen::Vector2f xy{0, 0};  ///< map [m]
};

/// @brief Reads a tag stream: one `t, tag, x, y` line per fix (commas or white space; `#` starts
/// a comment), times not decreasing. False + *error naming the line.
bool ReadTagStream(const std::string& path, std::vector<TagFix>* fixes, std::string* error);

/// @brief Each tag's latest fix at or before `t` and not older than `max_age` [s].
std::vector<TagFix> TagsAt(const std::vector<TagFix>& fixes, double t, double max_age);

/// @brief A person in one camera's view, localised on the map.
struct CameraSighting {
  std::string camera;
  ImageBox box;
  Eigen::Vector2f xy{0, 0};
  ColorHistogram model;  ///< Eq. (4) over the blob
};

/// @brief A person on the map: the sightings merged, and who they are.
struct LocalisedPerson {
  Eigen::Vector2f xy{0, 0};  ///< mean of the sightings' positions
  std::vector<CameraSighting> sightings;
  std::string tag;        ///< the authorised person's tag, "" when none
  bool intruder = false;  ///< no tag within R
};

/// @brief Sightings of different cameras closer than `radius` [m] are one person (nearest pairs
/// first, at most one sighting per camera per person); sightings of one camera stay apart.
std::vector<LocalisedPerson> MergeSightings(const std::vector<CameraSighting>& sightings,
                                            float radius);

/// @brief §2.3: each tag claims the nearest unclaimed person within `radius` (nearest pairs
/// first); everyone left unclaimed is an intruder.
void IdentifyIntruders(std::vector<LocalisedPerson>* people, const std::vector<TagFix>& tags,
                       float radius);

/// @brief The message that hands an intruder over to the robot.
struct HandOff {
  static constexpr int kVersion = 1;
  double t = 0;
  Eigen::Vector2f xy{0, 0};
  std::string camera;  ///< the camera whose sighting gave the model
  ColorHistogram model;
};

std::string HandOffToJson(const HandOff& h);
/// @brief Parses a hand-off; false + *error for malformed JSON, a missing or wrong-typed field,
/// another schema version, non-finite numbers, or a model that is not a histogram (negative
/// bins, wrong count, sum not 1).
bool HandOffFromJson(const std::string& text, HandOff* h, std::string* error);

/// @brief One camera's frame of sightings, the `detections` topic's message.
struct SightingsMessage {
  static constexpr int kVersion = 1;
  std::string camera;
  long long frame = 0;
  double t = 0;
  std::vector<CameraSighting> sightings;
};
std::string SightingsToJson(const SightingsMessage& m);
/// @brief False + *error for malformed JSON, another version, a missing, wrong-typed or
/// non-finite field, a box without positive size, or a model that is not a histogram.
bool SightingsFromJson(const std::string& text, SightingsMessage* m, std::string* error);

/// @brief One tag fix as the `tags` topic carries it.
constexpr int kTagMessageVersion = 1;
std::string TagFixToJson(const TagFix& f);
bool TagFixFromJson(const std::string& text, TagFix* f, std::string* error);

}  // namespace pptrack
