#pragma once
/// @file One configuration for every caller: the settings of a tracking run by stage, each with
/// its name, meaning and default, read from a YAML file (sections = stages, keys = the settings'
/// names) by library code. `pptrack` binds its flags to the same table, so a flag, a config-file
/// key and a ROS parameter of one setting are one name with one parser.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mapping/navigation.hpp"
#include "pipeline/people_tracking.hpp"

namespace pptrack {

/// @brief Everything a tracking run is configured by, as a user gives it: the stages' configs
/// (the voxel grid's leaf is the voxel size the derived settings follow) and the HOG
/// classifier's choice.
struct Settings {
  TrackingConfig tracking;  ///< detection (PipelineConfig), tracker, world-frame settings
  NavigationConfig navigation;
  /// auto: PCL's classifier when an SVM file is given, else OpenCV's; opencv | pcl | none.
  std::string classifier = "auto";

  /// @brief The configs these settings describe: the voxel rule applied (what is not given
  /// explicitly follows the voxel size), the classifier chosen, every stage validated. False +
  /// *error naming the first bad setting.
  bool Resolve(TrackingConfig* tracking, std::string* error) const;
};

/// @brief "a,b,c" → exactly `count` finite numbers (any number of them when `count` is 0);
/// nullopt otherwise. The parser of every list-valued setting and flag (intrinsics, ground
/// plane, HOG scales, `--from x,y`, `--init x,y,w,h`).
std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count);

/// @brief One setting: where it lives (its section, a stage), its name and meaning, how it
/// reads and writes its value as text.
struct SettingField {
  std::string section;  ///< run, camera, voxel, ground, clustering, person, hog, tracker, map,
                        ///< control
  std::string key;      ///< the flag without "--" and the config file's key
  std::string help;
  bool flag = false;  ///< true / false; a flag on the command line (given = true)
  /// The value as text ("" when it is unset and derived or automatic).
  std::function<std::string(const Settings&)> get;
  /// Sets it from text; false + *error ("'KEY': why") for a value it cannot take.
  std::function<bool(Settings&, const std::string&, std::string*)> set;
};

/// @brief Every setting, section by section in the pipeline's order.
const std::vector<SettingField>& SettingFields();
/// @brief The setting named `key`, or nullptr.
const SettingField* FindSetting(const std::string& key);
/// @brief The sections of a config file in the pipeline's order: run, camera, voxel, ground,
/// clustering, person, hog, tracker, map, control, output ("run" and "output" also hold a
/// caller's own keys: input, output files).
const std::vector<std::string>& SettingSections();

/// @brief One `key: value` of a config file (a list's items joined by commas).
struct ConfigEntry {
  std::string key, value;
  int line = 0;  ///< from 1
  bool is_scalar = true;
};

/// @brief The entries of a YAML config file, in file order: keys at the top level or in one
/// level of sections; a section left empty (all commented out) is skipped. False + *error
/// naming the file (and the line) when it cannot be opened, is bad YAML or no map.
bool ReadConfigEntries(const std::string& path, std::vector<ConfigEntry>* entries,
                       std::string* error);

/// @brief Applies the entries that are settings to `settings` (in order: a later one wins) and
/// hands back the others in *rest (a caller's own keys); false + *error "FILE:LINE: why" for a
/// value a setting cannot take.
bool ApplyConfigEntries(const std::string& path, const std::vector<ConfigEntry>& entries,
                        Settings* settings, std::vector<ConfigEntry>* rest, std::string* error);

/// @brief ReadConfigEntries + ApplyConfigEntries for a caller with no keys of its own: a key that
/// is no setting is an error naming it.
bool LoadSettingsFile(const std::string& path, Settings* settings, std::string* error);

}  // namespace pptrack
