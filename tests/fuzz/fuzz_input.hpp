#pragma once
/// @file Helpers of the fuzz targets: pptrack's parsers read files, so each input is written to a
/// file of its own (one per process) and read back through the same function the tool uses.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace pptrack::fuzz {

/// @brief Writes the input to a per-process file in $TMPDIR (or /tmp) with the given extension
/// and returns its path; the file is overwritten by the next input.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const char* ext) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir && *dir ? dir : "/tmp") + "/pptrack-fuzz-" + std::to_string(getpid()) + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

/// @brief With PPTRACK_FUZZ_KEEP=DIR, the last 4096 inputs are kept in DIR (input-NNNN, a ring):
/// a fault that shows only later (heap metadata corrupted by uninstrumented library code, seen by
/// ASan at a later free) can then be looked for in them with valgrind.
inline void KeepInput(const std::uint8_t* data, std::size_t size) {
  static const char* dir = std::getenv("PPTRACK_FUZZ_KEEP");
  static unsigned n = 0;
  if (!dir) return;
  std::ofstream out(std::string(dir) + "/input-" + std::to_string(n++ % 4096), std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

/// @brief A broken promise of a parser (not a crash): reported and turned into one, so that the
/// fuzzer keeps the input.
[[noreturn]] inline void Broken(const char* what) {
  std::fprintf(stderr, "fuzz target invariant broken: %s\n", what);
  std::abort();
}

/// @brief A parser's error must name the file it read (users see only that line).
inline void CheckError(const std::string& error, const std::string& path) {
  if (error.empty()) Broken("false without an error message");
  if (error.find(path) == std::string::npos) Broken("the error does not name the file");
}

}  // namespace pptrack::fuzz
