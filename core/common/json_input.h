#pragma once
// Reading JSON files from users (session.json, project files) without trusting them: size and
// nesting depth bounded, top level an object, every value type- and range-checked, and every
// error naming the key path (`sessions[2].id`). nlohmann stays in the few files that read JSON.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf {

constexpr uint64_t kMaxJsonFileBytes = 64ull << 20;
constexpr int kMaxJsonDepth = 64;

/// Parses a JSON file whose top level must be an object.
Expected<nlohmann::json> readJsonObjectFile(const std::string& path);
/// The same for text already in memory (`path` names it in errors).
Expected<nlohmann::json> parseJsonObject(const std::string& text, const std::string& path);

/// Typed access to one JSON object's keys. An absent key (or one holding null where
/// `null_is_absent`) leaves the output unchanged; a present key of the wrong type or out of range
/// records the first error, after which every call does nothing.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string key_path, std::string file);

  bool ok() const { return error_.message.empty(); }
  const Error& error() const { return error_; }
  bool has(const char* key) const;
  /// The key path of `key` inside this object (`sessions[2].id`).
  std::string pathOf(const std::string& key) const;

  void integer(const char* key, int64_t min, int64_t max, int& out);
  void integer(const char* key, int64_t min, int64_t max, int64_t& out);
  void unsignedInteger(const char* key, uint64_t max, uint32_t& out);
  void number(const char* key, double min, double max, double& out);
  void boolean(const char* key, bool& out);
  void text(const char* key, std::string& out);
  /// An array of exactly `count` finite numbers (any count when 0).
  void numbers(const char* key, size_t count, std::vector<double>& out);
  /// A required key: records an error when it is absent or null.
  void require(const char* key);
  /// The nested object or array at `key`, or nullptr (with an error when present but of another
  /// kind).
  const nlohmann::json* object(const char* key);
  const nlohmann::json* array(const char* key);
  /// Records an error of the caller's own about `key`.
  void failAt(const std::string& key, const std::string& what);

 private:
  const nlohmann::json* find(const char* key) const;
  bool wrongType(const char* key, const char* expected);
  const nlohmann::json& object_;
  std::string key_path_, file_;
  Error error_;
};

/// "sessions[2]" from "sessions" and 2.
std::string jsonIndexPath(const std::string& key_path, size_t index);

}  // namespace umf
