#include "common/json_input.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "common/input_file.h"

namespace umf {
namespace {

// The deepest nesting of [ and { outside strings: nlohmann recurses per level.
int nestingDepth(const std::string& text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if (c == ']' || c == '}') --depth;
  }
  return deepest;
}

std::string typeName(const nlohmann::json& v) {
  return v.is_number_integer() || v.is_number_unsigned() ? "an integer"
                                                         : "a " + std::string(v.type_name());
}

}  // namespace

Expected<nlohmann::json> parseJsonObject(const std::string& text, const std::string& path) {
  if (nestingDepth(text) > kMaxJsonDepth)
    return fail(ErrorCode::BadValue,
                "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels", path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    return fail(ErrorCode::BadValue, std::string("invalid JSON: ") + e.what(), path);
  }
  if (!j.is_object())
    return fail(ErrorCode::BadValue,
                std::string("the top level must be a JSON object, not ") + j.type_name(), path);
  return j;
}

Expected<nlohmann::json> readJsonObjectFile(const std::string& path) {
  auto size = checkInputFile(path);
  if (!size) return tl::unexpected(size.error());
  if (*size > kMaxJsonFileBytes)
    return fail(ErrorCode::BadValue, "over 64 MB: not a project or session file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  std::ostringstream text;
  text << in.rdbuf();
  return parseJsonObject(text.str(), path);
}

std::string jsonIndexPath(const std::string& key_path, size_t index) {
  return key_path + "[" + std::to_string(index) + "]";
}

JsonFields::JsonFields(const nlohmann::json& object, std::string key_path, std::string file)
    : object_(object), key_path_(std::move(key_path)), file_(std::move(file)) {
  if (!object_.is_object())
    error_ = Error{ErrorCode::BadValue,
                   (key_path_.empty() ? std::string("top level") : key_path_) +
                       ": expected an object, found " + typeName(object_),
                   file_, -1, -1};
}

std::string JsonFields::pathOf(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

const nlohmann::json* JsonFields::find(const char* key) const {
  if (!ok() || !object_.is_object()) return nullptr;
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

bool JsonFields::has(const char* key) const {
  return find(key) != nullptr;
}

void JsonFields::failAt(const std::string& key, const std::string& what) {
  if (ok()) error_ = Error{ErrorCode::BadValue, pathOf(key) + ": " + what, file_, -1, -1};
}

bool JsonFields::wrongType(const char* key, const char* expected) {
  failAt(key, std::string("expected ") + expected + ", found " + typeName(*find(key)));
  return false;
}

void JsonFields::require(const char* key) {
  if (ok() && !find(key)) failAt(key, "required, but missing or null");
}

void JsonFields::integer(const char* key, int64_t min, int64_t max, int64_t& out) {
  const auto* v = find(key);
  if (!v) return;
  const bool integral =
      v->is_number_integer() || (v->is_number_float() && std::isfinite(v->get<double>()) &&
                                 v->get<double>() == std::floor(v->get<double>()));
  if (!integral) return void(wrongType(key, "an integer"));
  const double as_double = v->get<double>();
  if (as_double < double(min) || as_double > double(max) ||
      (v->is_number_unsigned() && v->get<uint64_t>() > uint64_t(max)))
    return failAt(key,
                  v->dump() + " is outside " + std::to_string(min) + ".." + std::to_string(max));
  out = v->is_number_float() ? int64_t(as_double) : v->get<int64_t>();
}

void JsonFields::integer(const char* key, int64_t min, int64_t max, int& out) {
  int64_t wide = out;
  integer(key, std::max<int64_t>(min, INT32_MIN), std::min<int64_t>(max, INT32_MAX), wide);
  out = int(wide);
}

void JsonFields::unsignedInteger(const char* key, uint64_t max, uint32_t& out) {
  int64_t wide = out;
  integer(key, 0, int64_t(std::min<uint64_t>(max, UINT32_MAX)), wide);
  out = uint32_t(wide);
}

void JsonFields::number(const char* key, double min, double max, double& out) {
  const auto* v = find(key);
  if (!v) return;
  if (!v->is_number()) return void(wrongType(key, "a number"));
  const double value = v->get<double>();
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream range;
    range << min << ".." << max;
    return failAt(key, v->dump() + " is outside " + range.str());
  }
  out = value;
}

void JsonFields::boolean(const char* key, bool& out) {
  const auto* v = find(key);
  if (!v) return;
  if (!v->is_boolean()) return void(wrongType(key, "true or false"));
  out = v->get<bool>();
}

void JsonFields::text(const char* key, std::string& out) {
  const auto* v = find(key);
  if (!v) return;
  if (!v->is_string()) return void(wrongType(key, "a string"));
  out = v->get<std::string>();
}

void JsonFields::numbers(const char* key, size_t count, std::vector<double>& out) {
  const auto* v = find(key);
  if (!v) return;
  if (!v->is_array()) return void(wrongType(key, "an array of numbers"));
  if (count && v->size() != count)
    return failAt(
        key, "expected " + std::to_string(count) + " numbers, found " + std::to_string(v->size()));
  std::vector<double> values;
  for (size_t i = 0; i < v->size(); ++i) {
    const auto& e = (*v)[i];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      return failAt(jsonIndexPath(key, i), "expected a finite number, found " + e.dump());
    values.push_back(e.get<double>());
  }
  out = std::move(values);
}

const nlohmann::json* JsonFields::object(const char* key) {
  const auto* v = find(key);
  if (v && !v->is_object()) return wrongType(key, "an object"), nullptr;
  return v;
}

const nlohmann::json* JsonFields::array(const char* key) {
  const auto* v = find(key);
  if (v && !v->is_array()) return wrongType(key, "an array"), nullptr;
  return v;
}

}  // namespace umf
