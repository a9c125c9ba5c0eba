#pragma once
// Minimal option parsing: `--name value`, `--flag`, and positional arguments.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tl/expected.hpp>
#include <vector>

namespace umf::cli {

struct Options {
  std::map<std::string, std::string> values;  ///< "--out DIR" -> values["out"] = "DIR"
  std::vector<std::string> flags;             ///< "--quiet" -> "quiet"
  std::vector<std::string> positional;

  bool has(const std::string& flag) const;
  std::optional<std::string> value(const std::string& name) const;
  std::string valueOr(const std::string& name, const std::string& fallback) const;
  /// A numeric option's value; parseOptions has already checked it, so these never throw.
  int64_t integerOr(const std::string& name, int64_t fallback) const;
  double numberOr(const std::string& name, double fallback) const;
};

/// Options that take a value; every other `--x` is a flag. Numeric options (--seed, --stride,
/// --count, ...) are checked here, before any work starts: "--stride abc" is a usage error.
tl::expected<Options, std::string> parseOptions(const std::vector<std::string>& args);

}  // namespace umf::cli
