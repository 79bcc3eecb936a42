#pragma once
/// @file One YAML file for a subcommand's options: keys are the options' long names (without
/// "--"), optionally grouped in one level of sections for readability; flags on the command line
/// override the file.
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
