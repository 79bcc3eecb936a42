#pragma once
/// @file The one line reader of pptrack's text formats (poses, image lists, ground-truth boxes,
/// MOT files, tag streams, CSV): every reader opens, counts lines and reports an unreadable file
/// the same way.
#include <fstream>
#include <string>

namespace pptrack {

/// @brief Calls `on_line(number, line)` (numbers from 1, a trailing '\r' removed) for every line
/// of `path` until it returns false (the reader's own error then stands). False + *error
/// "PATH: cannot open" when the file cannot be opened.
template <typename OnLine>
bool ReadLines(const std::string& path, OnLine on_line, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!on_line(number, line)) return false;
  }
  return true;
}

/// @brief "PATH:LINE: what" — how every reader names a bad line.
inline std::string LineError(const std::string& path, int line, const std::string& what) {
  return path + ":" + std::to_string(line) + ": " + what;
}

}  // namespace pptrack
