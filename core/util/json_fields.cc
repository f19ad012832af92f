#include "core/util/json_fields.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace smd {
namespace {

template <typename T>
absl::Status ReadNumber(const nlohmann::json& value, const std::string& path, T* out) {
  if (!value.is_number()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": expected a number"));
  }
  // Out of the field's range is refused, not wrapped or turned into infinity: a config
  // must mean what it says, and write back the same (found by the train_config fuzzer:
  // a weight of 1.7e110 became inf, which JSON cannot hold).
  if constexpr (std::is_integral_v<T>) {
    if (!value.is_number_integer()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": expected an integer"));
    }
    const bool fits = value.is_number_unsigned()
                          ? value.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max())
                          : value.get<int64_t>() >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
                                (std::is_unsigned_v<T> ||
                                 value.get<int64_t>() <= static_cast<int64_t>(std::numeric_limits<T>::max()));
    if (!fits) return absl::InvalidArgumentError(absl::StrCat(path, ": ", value.dump(), " is out of range"));
  } else {
    const double d = value.get<double>();
    if (!std::isfinite(d) || std::abs(d) > static_cast<double>(std::numeric_limits<T>::max())) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", value.dump(), " is out of range"));
    }
  }
  *out = value.get<T>();
  return absl::OkStatus();
}

}  // namespace

JsonFields& JsonFields::Int(const std::string& key, int* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    return ReadNumber(j, p, value);
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Int64(const std::string& key, int64_t* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    return ReadNumber(j, p, value);
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Uint64(const std::string& key, uint64_t* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<int64_t>() >= 0)) {
                      return absl::InvalidArgumentError(absl::StrCat(p, ": expected a non-negative integer"));
                    }
                    *value = j.get<uint64_t>();
                    return absl::OkStatus();
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Float(const std::string& key, float* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    return ReadNumber(j, p, value);
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Double(const std::string& key, double* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    return ReadNumber(j, p, value);
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Bool(const std::string& key, bool* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    if (!j.is_boolean()) {
                      return absl::InvalidArgumentError(absl::StrCat(p, ": expected true or false"));
                    }
                    *value = j.get<bool>();
                    return absl::OkStatus();
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::String(const std::string& key, std::string* value) {
  fields_[key] = {[value](const nlohmann::json& j, const std::string& p) {
                    if (!j.is_string()) {
                      return absl::InvalidArgumentError(absl::StrCat(p, ": expected a string"));
                    }
                    *value = j.get<std::string>();
                    return absl::OkStatus();
                  },
                  [value] { return nlohmann::json(*value); }};
  return *this;
}

JsonFields& JsonFields::Object(const std::string& key, std::function<void(JsonFields&)> bind) {
  fields_[key] = {[bind](const nlohmann::json& j, const std::string& p) {
                    JsonFields nested;
                    bind(nested);
                    return nested.Read(j, p);
                  },
                  [bind] {
                    JsonFields nested;
                    bind(nested);
                    return nested.Write();
                  }};
  return *this;
}

absl::Status JsonFields::Read(const nlohmann::json& object, absl::string_view source) const {
  if (!object.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": expected a JSON object"));
  }
  for (const auto& [key, value] : object.items()) {
    const std::string path = absl::StrCat(source, ": ", key);
    auto it = fields_.find(key);
    if (it == fields_.end()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": unknown key"));
    }
    absl::Status status = it->second.read(value, path);
    if (!status.ok()) return status;
  }
  return absl::OkStatus();
}

nlohmann::json JsonFields::Write() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, field] : fields_) out[key] = field.write();
  return out;
}

absl::StatusOr<nlohmann::json> ParseJsonText(absl::string_view text, absl::string_view source) {
  nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not valid JSON"));
  }
  return j;
}

}  // namespace smd
