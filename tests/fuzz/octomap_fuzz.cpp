// Fuzz target: a map file (`pptrack plan --map FILE.bt`), read through OctoMap's binary reader.
#include <cmath>

#include "mapping/occupancy.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pptrack::fuzz::WriteInput(data, size, ".bt");
  std::string error;
  auto map = pptrack::OccupancyMap::Load(path, pptrack::OccupancyConfig{}, &error);
  if (!map) {
    pptrack::fuzz::CheckError(error, path);
    return 0;
  }
  // What `pptrack plan` does with a map: the floor grid around the robot, a query.
  const pptrack::Grid2D grid = map->Project({-1.0f, -1.0f}, {1.0f, 1.0f});
  if (grid.geometry.width <= 0 || grid.geometry.height <= 0)
    pptrack::fuzz::Broken("an empty floor grid");
  (void)map->Query({0.0f, 0.0f, 0.5f});
  (void)map->Leaves();
  return 0;
}
