#include "cli_options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace umf::cli {

bool Options::has(const std::string& flag) const {
  return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::optional<std::string> Options::value(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

std::string Options::valueOr(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

int64_t Options::integerOr(const std::string& name, int64_t fallback) const {
  const auto text = value(name);
  return text ? std::strtoll(text->c_str(), nullptr, 10) : fallback;
}

double Options::numberOr(const std::string& name, double fallback) const {
  const auto text = value(name);
  return text ? std::strtod(text->c_str(), nullptr) : fallback;
}

namespace {

struct NumericRange {
  bool integer;
  double min, max;
};

// Every numeric option and the values it accepts.
const std::map<std::string, NumericRange>& numericOptions() {
  static const std::map<std::string, NumericRange> ranges = {
      {"seed", {true, 0, 4294967295.0}},
      {"sessions", {true, 0, 1000}},
      {"stride", {true, 1, 100000}},
      {"count", {true, 1, 100000}},
      {"first", {true, 0, 100000}},
      {"clock-offset", {false, -1e10, 1e10}},
      {"refine-window", {false, 0.01, 600}},
      {"voxel", {false, 1e-4, 100}},
      {"trials", {true, 1, 1000}},
      {"scale", {false, 0.01, 64}},
      {"class-v", {false, 0, 100}},
      {"class-h", {false, 0, 100}},
      {"tiles", {true, 1, 4096}},
      {"loop-parts", {true, 1, 4096}},
      {"tile-set", {false, 0, 1e6}},
      {"tile-size", {false, 1, 100000}},
      {"session", {true, 1, 65535}},
      {"solve-cpus", {true, 1, 1024}},
  };
  return ranges;
}

std::string checkNumeric(const std::string& name, const std::string& text) {
  const auto it = numericOptions().find(name);
  if (it == numericOptions().end()) return {};
  const NumericRange& range = it->second;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const bool parsed = !text.empty() && end && *end == '\0' && errno != ERANGE && std::isfinite(v);
  const bool whole =
      parsed &&
      (!range.integer || (v == std::floor(v) && text.find_first_of(".eE") == std::string::npos));
  if (whole && v >= range.min && v <= range.max) return {};
  char bounds[96];
  std::snprintf(bounds, sizeof bounds, range.integer ? "%.0f..%.0f" : "%g..%g", range.min,
                range.max);
  return "option --" + name + ": '" + text + "' is not " +
         (range.integer ? "a whole number in " : "a number in ") + bounds;
}

}  // namespace

tl::expected<Options, std::string> parseOptions(const std::vector<std::string>& args) {
  static const std::set<std::string> with_value = {
      "out",          "preset",     "seed",          "sessions",  "until",     "gt",
      "points",       "format",     "crs",           "poses",     "stride",    "voxel",
      "clock-offset", "projection", "refine-window", "set",       "variants",  "count",
      "first",        "trials",     "stage",         "scale",     "formats",   "checkpoints",
      "class-v",      "class-h",    "title",         "tiles",     "tile-size", "tile",
      "session",      "cache",      "engine",        "partition", "account",   "solve-cpus",
      "part",         "loop-parts", "tile-set"};
  Options options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0) {
      options.positional.push_back(arg);
      continue;
    }
    const std::string name = arg.substr(2);
    if (with_value.count(name)) {
      if (i + 1 >= args.size()) return tl::unexpected("option --" + name + " needs a value");
      options.values[name] = args[++i];
      if (const auto why = checkNumeric(name, options.values[name]); !why.empty())
        return tl::unexpected(why);
    } else {
      options.flags.push_back(name);
    }
  }
  return options;
}

}  // namespace umf::cli
