#include "tools/cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pptrack::cli {

std::optional<std::vector<float>> ParseNumberList(const std::string& text, std::size_t count) {
  std::vector<float> values;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      return std::nullopt;
    values.push_back(v);
  }
  if (values.size() != count || (!text.empty() && text.back() == ',')) return std::nullopt;
  return values;
}

std::string DataDir() {
  if (const char* env = std::getenv("PPTRACK_DATA"); env && *env) return env;
  return PPTRACK_DEFAULT_DATA_DIR;
}

const std::vector<std::string>& DetectorSections() {
  static const std::vector<std::string> kSections = {"camera",     "voxel",  "ground",
                                                     "clustering", "person", "hog"};
  return kSections;
}

void AddSettings(CLI::App* cmd, Settings* settings, const std::vector<std::string>& sections) {
  const Settings defaults;
  for (const SettingField& f : SettingFields()) {
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) continue;
    const std::string name = "--" + f.key;
    const SettingField* field = &f;
    CLI::Option* o = nullptr;
    if (f.flag) {
      o = cmd->add_flag_function(
          name,
          [settings, field](std::int64_t n) {
            std::string e;
            field->set(*settings, n > 0 ? "true" : "false", &e);
          },
          f.help);
    } else {
      o = cmd->add_option_function<std::string>(
          name,
          [settings, field, name](const std::string& v) {
            std::string e;
            if (!field->set(*settings, v, &e)) throw CLI::ValidationError(e);
          },
          f.help);
      const std::string d = f.get(defaults);
      if (!d.empty()) o->default_str(d);
    }
    o->group(f.section);
  }
}

}  // namespace pptrack::cli
