#include "cli_options.h"

#include <algorithm>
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

tl::expected<Options, std::string> parseOptions(const std::vector<std::string>& args) {
  static const std::set<std::string> with_value = {
      "out",           "preset", "seed",     "sessions", "until", "gt",           "points",
      "format",        "crs",    "poses",    "stride",   "voxel", "clock-offset", "projection",
      "refine-window", "set",    "variants", "count",    "first"};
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
    } else {
      options.flags.push_back(name);
    }
  }
  return options;
}

}  // namespace umf::cli
