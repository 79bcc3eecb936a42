#pragma once
/// @file `--config FILE` for a subcommand: the file is read by the library
/// (pipeline/settings.hpp, ReadConfigEntries: sections = stages, keys = the settings' names) and
/// its entries become the command's flags, placed before the user's own so that those win; the
/// command's own keys (input, outputs) ride along the same way.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pptrack::cli {

/// @brief The file's settings as command-line tokens for `cmd` ("--key", "value", ...), to be
/// placed before the user's own flags. false + *error naming the file, the line and the key for a
/// key that is no option of `cmd`, a flag whose value is not true / false, or bad YAML.
bool ConfigTokens(const std::string& path, const CLI::App& cmd, std::vector<std::string>* tokens,
                  std::string* error);

/// @brief Every option of `cmd` as YAML, each with its description as a comment: the values in
/// use after parsing (given, else the default), or only the defaults.
std::string ConfigYaml(const CLI::App& cmd, bool defaults_only);

/// @brief Inserts the tokens of `--config FILE` right after the subcommand's name when `args`
/// (argv without the program) runs `subcommand`. false + *error when the file is bad.
bool ExpandConfig(const CLI::App& app, const std::string& subcommand,
                  std::vector<std::string>* args, std::string* error);

}  // namespace pptrack::cli
