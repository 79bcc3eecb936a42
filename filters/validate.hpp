#pragma once
/// @file How every config's IsValid reports a violated constraint (the ceres-solver style).
#include <string>

namespace pptrack {

/// @brief Sets *error to "Violated constraint: <what>" (when error is given); returns false.
inline bool Violation(std::string* error, const std::string& what) {
  if (error) *error = "Violated constraint: " + what;
  return false;
}

}  // namespace pptrack
