#include "tools/config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "pipeline/settings.hpp"

namespace pptrack::cli {
namespace {

bool Skipped(const CLI::Option* o) {
  return o->get_lnames().empty() || o->check_lname("help") || o->check_lname("config");
}

std::string Scalar(const std::string& v) {
  YAML::Emitter e;
  e << v;
  return e.c_str();
}

}  // namespace

bool ConfigTokens(const std::string& path, const CLI::App& cmd, std::vector<std::string>* tokens,
                  std::string* error) {
  std::vector<ConfigEntry> entries;
  if (!ReadConfigEntries(path, &entries, error)) return false;  // the library's reader
  for (const ConfigEntry& e : entries) {
    const std::string where = path + ":" + std::to_string(e.line);
    const CLI::Option* o = cmd.get_option_no_throw("--" + e.key);
    if (!o || Skipped(o)) {
      *error = where + ": unknown key '" + e.key + "' (no option --" + e.key + " of pptrack " +
               cmd.get_name() + "; `pptrack config dump` lists them)";
      return false;
    }
    // A setting's value is checked here, so that a wrong one is named with its file and line
    // (the flag's own check would name only the flag).
    if (const SettingField* f = FindSetting(e.key); f && !f->flag) {
      Settings scratch;
      std::string why;
      if (!f->set(scratch, e.value, &why)) {
        *error = where + ": " + why;
        return false;
      }
    }
    if (o->get_expected_min() == 0) {  // a flag
      bool on = false;
      if (!e.is_scalar || !YAML::convert<bool>::decode(YAML::Node(e.value), on)) {
        *error = where + ": '" + e.key + "' is a flag: true or false";
        return false;
      }
      if (on) tokens->push_back("--" + e.key);
      continue;
    }
    tokens->push_back("--" + e.key);
    tokens->push_back(e.value);
  }
  return true;
}

std::string ConfigYaml(const CLI::App& cmd, bool defaults_only) {
  std::ostringstream out;
  out << "# pptrack " << cmd.get_name()
      << ": every option (flags on the command line override this file), one section per "
         "stage\n";
  // Options in the order they were added, each under its group's section (first seen first);
  // options of no group stay at the top.
  std::vector<std::string> sections;
  std::map<std::string, std::vector<const CLI::Option*>> by_section;
  for (const CLI::Option* o : cmd.get_options()) {
    if (Skipped(o)) continue;
    const std::string& g = o->get_group();
    const std::string key = g == "Options" ? std::string() : g;
    if (!by_section.count(key)) sections.push_back(key);
    by_section[key].push_back(o);
  }
  // The pipeline's order: input, each detection stage, tracking, mapping, outputs.
  const std::vector<std::string>& order = SettingSections();
  auto rank = [&order](const std::string& k) {
    return k.empty() ? -1 : std::find(order.begin(), order.end(), k) - order.begin();
  };
  std::stable_sort(sections.begin(), sections.end(),
                   [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  for (const std::string& section : sections) {
    const std::string indent = section.empty() ? "" : "  ";
    if (!section.empty()) out << section << ":\n";
    for (const CLI::Option* o : by_section[section]) {
      const std::string& name = o->get_lnames().front();
      std::string value;
      if (o->get_expected_min() == 0) {
        const bool given = !defaults_only && o->count() > 0;
        value = given ? "true" : "false";
      } else if (!defaults_only && o->count() > 0) {
        value = Scalar(o->results().back());  // given twice (file, then flag): the last counts
      } else if (!o->get_default_str().empty()) {
        value = Scalar(o->get_default_str());
      }
      std::string description = o->get_description();
      for (char& c : description)
        if (c == '\n') c = ' ';
      // No default to show (unset by default): left as a comment, so that the file reads back.
      out << indent << (value.empty() ? "# " : "") << name << ": " << value << "  # " << description
          << "\n";
    }
  }
  return out.str();
}

bool ExpandConfig(const CLI::App& app, const std::string& subcommand,
                  std::vector<std::string>* args, std::string* error) {
  const std::size_t at = 0;  // the subcommand's name comes first (pptrack has no global options)
  if (args->empty() || (*args)[at] != subcommand) return true;
  const CLI::App* cmd = nullptr;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
    if (c->get_name() == subcommand) cmd = c;
  if (!cmd) return true;
  std::string path;
  for (std::size_t k = at + 1; k < args->size(); ++k) {
    const std::string& a = (*args)[k];
    if (a == "--config" && k + 1 < args->size()) path = (*args)[k + 1];
    if (a.rfind("--config=", 0) == 0) path = a.substr(9);
  }
  if (path.empty()) return true;
  std::vector<std::string> tokens;
  if (!ConfigTokens(path, *cmd, &tokens, error)) return false;
  args->insert(args->begin() + std::ptrdiff_t(at) + 1, tokens.begin(), tokens.end());
  return true;
}

}  // namespace pptrack::cli
