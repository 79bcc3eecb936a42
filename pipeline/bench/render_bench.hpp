#pragma once
/// @file The simulator's rendering time per frame (`pptrack bench render`).
#include <cstddef>
#include <string>

namespace pptrack {

struct RenderFigures {
  std::size_t frames = 0, people = 0;
  double median_in_view = 0;                     ///< people with a box, median over the frames
  double median_ms = 0, min_ms = 0, max_ms = 0;  ///< render + colour image, per frame
};

/// @brief Renders `frames` frames of `scenario` (`real`: five_people.pcd's people instead of
/// procedural ones); false + *error when the scenario cannot be made.
bool MeasureRendering(const std::string& scenario, int frames, const std::string& real,
                      RenderFigures* figures, std::string* error);

}  // namespace pptrack
