#include "pipeline/io/ros/ros_params.hpp"

#include <ros/ros.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <vector>

namespace pptrack {
namespace {

// A parameter's value as the settings' parsers read text.
bool ToText(XmlRpc::XmlRpcValue& v, std::string* text) {
  std::ostringstream s;
  s.precision(9);
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      *text = bool(v) ? "true" : "false";
      return true;
    case XmlRpc::XmlRpcValue::TypeInt:
      *text = std::to_string(int(v));
      return true;
    case XmlRpc::XmlRpcValue::TypeDouble:
      s << double(v);
      *text = s.str();
      return true;
    case XmlRpc::XmlRpcValue::TypeString:
      *text = std::string(v);
      return true;
    case XmlRpc::XmlRpcValue::TypeArray:  // a list: its items joined by commas
      for (int i = 0; i < v.size(); ++i) {
        std::string item;
        if (!ToText(v[i], &item)) return false;
        *text += (i ? "," : "") + item;
      }
      return true;
    default:
      return false;
  }
}

std::string Key(std::string name) {
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

}  // namespace

bool SettingsFromRosParams(const ros::NodeHandle& pnh, const std::set<std::string>& own,
                           Settings* settings, std::string* error) {
  const std::string ns = pnh.getNamespace();
  std::string config;
  if (pnh.getParam("config", config) && !config.empty()) {
    std::vector<ConfigEntry> entries, rest;
    if (!ReadConfigEntries(config, &entries, error) ||
        !ApplyConfigEntries(config, entries, settings, &rest, error))
      return false;
  }
  XmlRpc::XmlRpcValue all;
  if (!ros::param::get(ns, all) || all.getType() != XmlRpc::XmlRpcValue::TypeStruct) return true;
  const auto& sections = SettingSections();
  std::vector<std::pair<std::string, XmlRpc::XmlRpcValue>> params;  // (name, value)
  for (auto& [name, value] : all) {
    if (own.count(name) || name == "config") continue;
    if (value.getType() == XmlRpc::XmlRpcValue::TypeStruct &&
        std::find(sections.begin(), sections.end(), name) != sections.end()) {
      for (auto& [inner, v] : value) params.emplace_back(name + "/" + inner, v);
    } else {
      params.emplace_back(name, value);
    }
  }
  for (auto& [name, value] : params) {
    const std::string leaf = name.substr(name.rfind('/') + 1);
    const SettingField* f = FindSetting(Key(leaf));
    const std::string where = "parameter " + ns + "/" + name;
    if (!f) {
      *error = where + ": no setting '" + Key(leaf) +
               "' of pptrack (`pptrack config dump` lists them; ROS names take '_' for '-')";
      return false;
    }
    std::string text, why;
    if (!ToText(value, &text)) {
      *error = where + ": a value of a type no setting takes";
      return false;
    }
    if (!f->set(*settings, text, &why)) {
      *error = where + ": " + why;
      return false;
    }
  }
  return true;
}

std::string InRosParamTerms(const std::string& error) {
  std::string out;
  for (std::size_t i = 0; i < error.size();) {
    const bool flag = error.compare(i, 2, "--") == 0 && i + 2 < error.size() &&
                      std::islower(static_cast<unsigned char>(error[i + 2])) &&
                      (i == 0 || !std::isalnum(static_cast<unsigned char>(error[i - 1])));
    if (!flag) {
      out += error[i++];
      continue;
    }
    out += '~';
    for (i += 2; i < error.size() &&
                 (std::isalnum(static_cast<unsigned char>(error[i])) || error[i] == '-');
         ++i)
      out += error[i] == '-' ? '_' : error[i];
  }
  return out;
}

}  // namespace pptrack
