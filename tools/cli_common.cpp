#include "tools/cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pptrack::cli {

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
