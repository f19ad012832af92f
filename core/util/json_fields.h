// Binding a flat struct to a JSON object, field by field, for configuration files:
// known keys are read with type checks, unknown keys are errors (a typo in a config must
// not be silently ignored), and writing emits every field.
//
//   JsonFields fields;
//   fields.Int("k", &config.k).Float("dropout", &config.dropout);
//   SMD_RETURN_IF_ERROR(fields.Read(object, "train.json"));
//   nlohmann::json out = fields.Write();
//
// Include only from .cc files: nlohmann/json.hpp is large.
#ifndef SMD_CORE_UTIL_JSON_FIELDS_H_
#define SMD_CORE_UTIL_JSON_FIELDS_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

class JsonFields {
 public:
  JsonFields& Int(const std::string& key, int* value);
  JsonFields& Int64(const std::string& key, int64_t* value);
  JsonFields& Uint64(const std::string& key, uint64_t* value);
  JsonFields& Float(const std::string& key, float* value);
  JsonFields& Double(const std::string& key, double* value);
  JsonFields& Bool(const std::string& key, bool* value);
  JsonFields& String(const std::string& key, std::string* value);
  // A nested object bound by its own JsonFields.
  JsonFields& Object(const std::string& key, std::function<void(JsonFields&)> bind);

  // Overrides the fields whose keys `object` has. INVALID_ARGUMENT naming `source` and
  // the key path if `object` is not an object, a key is unknown or a value has the wrong
  // type.
  absl::Status Read(const nlohmann::json& object, absl::string_view source) const;
  nlohmann::json Write() const;

 private:
  struct Field {
    std::function<absl::Status(const nlohmann::json&, const std::string& path)> read;
    std::function<nlohmann::json()> write;
  };
  std::map<std::string, Field> fields_;
};

// Parses `text` as JSON: INVALID_ARGUMENT naming `source` and the parser's message.
absl::StatusOr<nlohmann::json> ParseJsonText(absl::string_view text, absl::string_view source);

// A config struct's binding: `bind(fields, &config)` adds one field per member.
template <typename Config>
using BindFn = void (*)(JsonFields&, Config*);

// The JSON text (indented) of `config`, every field through `bind`.
template <typename Config>
std::string BoundToJson(BindFn<Config> bind, const Config& config) {
  Config copy = config;  // the binding takes pointers; writing does not change them
  JsonFields fields;
  bind(fields, &copy);
  return fields.Write().dump(2);
}

// Parses `text` and overrides the fields of *config whose keys it has, through `bind`.
// Errors as ParseJsonText and JsonFields::Read.
template <typename Config>
absl::Status ReadBoundJson(BindFn<Config> bind, absl::string_view text, absl::string_view source,
                           Config* config) {
  absl::StatusOr<nlohmann::json> json = ParseJsonText(text, source);
  if (!json.ok()) return json.status();
  JsonFields fields;
  bind(fields, config);
  return fields.Read(*json, source);
}

}  // namespace smd

#endif  // SMD_CORE_UTIL_JSON_FIELDS_H_
