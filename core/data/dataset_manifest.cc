// The JSON manifest and the Dataset reader of dataset_format.h.
#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/dataset_format.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

using nlohmann::json;

constexpr const char* kSplitNames[3] = {"train", "val", "test"};

std::string Hex64(uint64_t v) { return absl::StrFormat("%016x", v); }

// Typed field access that never throws: every failure names the source and the field.
class JsonFields {
 public:
  JsonFields(const json& object, std::string source, std::string prefix)
      : object_(object), source_(std::move(source)), prefix_(std::move(prefix)) {}

  absl::StatusOr<const json*> Get(const char* name, json::value_t type) const {
    const auto it = object_.find(name);
    if (it == object_.end()) return Error(name, "is missing");
    const bool ok = type == json::value_t::number_float ? it->is_number()
                    : type == json::value_t::number_unsigned
                        ? it->is_number_unsigned() || (it->is_number_integer() && *it >= 0)
                        : it->type() == type;
    if (!ok) return Error(name, absl::StrCat("has the wrong type (", it->type_name(), ")"));
    return &*it;
  }
  absl::StatusOr<std::string> String(const char* name) const {
    SMD_ASSIGN_OR_RETURN(const json* v, Get(name, json::value_t::string));
    return v->get<std::string>();
  }
  absl::StatusOr<double> Number(const char* name) const {
    SMD_ASSIGN_OR_RETURN(const json* v, Get(name, json::value_t::number_float));
    return v->get<double>();
  }
  absl::StatusOr<int64_t> Count(const char* name) const {
    SMD_ASSIGN_OR_RETURN(const json* v, Get(name, json::value_t::number_unsigned));
    return v->get<int64_t>();
  }
  absl::StatusOr<uint64_t> Hash(const char* name) const {
    SMD_ASSIGN_OR_RETURN(std::string text, String(name));
    uint64_t v = 0;
    if (text.size() != 16 || std::sscanf(text.c_str(), "%" SCNx64, &v) != 1) {
      return Error(name, "must be 16 hex digits");
    }
    return v;
  }
  absl::Status Error(const char* name, absl::string_view problem) const {
    return absl::InvalidArgumentError(
        absl::StrCat(source_, ": manifest field '", prefix_, name, "' ", problem));
  }

 private:
  const json& object_;
  std::string source_;
  std::string prefix_;
};

}  // namespace

std::string ManifestToJson(const DatasetManifest& m) {
  json doc;
  doc["format_version"] = m.format_version;
  doc["source"] = m.source;
  doc["body_model_id"] = m.body_model_id;
  doc["body_model_hash"] = Hex64(m.body_model_hash);
  doc["basis_topology_hash"] = Hex64(m.basis_topology_hash);
  doc["num_vertices"] = m.num_vertices;
  doc["k"] = m.k;
  doc["fps"] = m.fps;
  doc["window"] = m.window;
  doc["stride"] = m.stride;
  doc["seed"] = m.seed;
  doc["mirrored"] = m.mirrored;
  doc["split_ratios"] = {{"train", m.split_ratios[0]},
                         {"val", m.split_ratios[1]},
                         {"test", m.split_ratios[2]}};
  json splits = json::object();
  for (const auto& [name, c] : m.splits) {
    json actions = json::object();
    for (const auto& [action, n] : c.samples_per_action) actions[action] = n;
    splits[name] = {{"samples", c.samples},   {"clips", c.clips},
                    {"subjects", c.subjects}, {"frames", c.frames},
                    {"samples_per_action", actions}};
  }
  doc["splits"] = splits;
  doc["action_names"] = m.action_names;
  json shards = json::array();
  for (const ShardInfo& s : m.shards) {
    shards.push_back({{"file", s.file},
                      {"split", s.split},
                      {"bytes", s.bytes},
                      {"crc32", absl::StrFormat("%08x", s.crc32)},
                      {"records", s.records},
                      {"frames", s.frames}});
  }
  doc["shards"] = shards;
  doc["stats_file"] = {{"file", m.stats_file},
                       {"bytes", m.stats_bytes},
                       {"crc32", absl::StrFormat("%08x", m.stats_crc32)}};
  doc["subjects_file"] = {{"file", m.subjects_file},
                          {"bytes", m.subjects_bytes},
                          {"crc32", absl::StrFormat("%08x", m.subjects_crc32)}};
  if (m.capture.has_value()) {
    const CaptureManifest& c = *m.capture;
    doc["capture"] = {{"weight", c.weight},         {"train_fraction", c.train_fraction},
                      {"clips", c.clips},           {"windows", c.windows},
                      {"samples", c.samples},       {"performers", c.performers}};
  }
  return doc.dump(2) + "\n";
}

namespace {

absl::StatusOr<uint32_t> ParseCrc(const JsonFields& f, const char* name) {
  SMD_ASSIGN_OR_RETURN(std::string text, f.String(name));
  unsigned int v = 0;
  if (text.size() != 8 || std::sscanf(text.c_str(), "%x", &v) != 1) {
    return f.Error(name, "must be 8 hex digits");
  }
  return static_cast<uint32_t>(v);
}

absl::Status ParseFileRef(const json& doc, const char* name, const std::string& source,
                          std::string* file, uint64_t* bytes, uint32_t* crc) {
  const JsonFields top(doc, source, "");
  SMD_ASSIGN_OR_RETURN(const json* ref, top.Get(name, json::value_t::object));
  const JsonFields f(*ref, source, absl::StrCat(name, "."));
  SMD_ASSIGN_OR_RETURN(*file, f.String("file"));
  SMD_ASSIGN_OR_RETURN(int64_t size, f.Count("bytes"));
  *bytes = static_cast<uint64_t>(size);
  SMD_ASSIGN_OR_RETURN(*crc, ParseCrc(f, "crc32"));
  return absl::OkStatus();
}

// The optional "capture" object (CaptureManifest).
absl::StatusOr<CaptureManifest> ParseCapture(const json& object, const std::string& source) {
  const JsonFields f(object, source, "capture.");
  CaptureManifest c;
  SMD_ASSIGN_OR_RETURN(c.weight, f.Number("weight"));
  SMD_ASSIGN_OR_RETURN(c.train_fraction, f.Number("train_fraction"));
  SMD_ASSIGN_OR_RETURN(c.clips, f.Count("clips"));
  for (auto [name, counts] : {std::pair{"windows", &c.windows}, std::pair{"samples", &c.samples}}) {
    SMD_ASSIGN_OR_RETURN(const json* per_split, f.Get(name, json::value_t::object));
    for (auto it = per_split->begin(); it != per_split->end(); ++it) {
      if (!it->is_number_unsigned()) return f.Error(name, "must hold counts");
      (*counts)[it.key()] = it->get<int64_t>();
    }
  }
  SMD_ASSIGN_OR_RETURN(const json* performers, f.Get("performers", json::value_t::object));
  for (auto it = performers->begin(); it != performers->end(); ++it) {
    if (!it->is_array()) return f.Error("performers", "must hold lists of subject ids");
    std::vector<std::string>& ids = c.performers[it.key()];
    for (const json& id : *it) {
      if (!id.is_string()) return f.Error("performers", "must hold lists of subject ids");
      ids.push_back(id.get<std::string>());
    }
  }
  return c;
}

}  // namespace

absl::StatusOr<DatasetManifest> ParseManifest(absl::string_view json_text,
                                              const std::string& source) {
  const json doc = json::parse(json_text.begin(), json_text.end(), nullptr,
                               /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a JSON object"));
  }
  const JsonFields f(doc, source, "");
  DatasetManifest m;
  SMD_ASSIGN_OR_RETURN(int64_t version, f.Count("format_version"));
  if (version != kDatasetFormatVersion) {
    return absl::FailedPreconditionError(absl::StrCat(source, ": dataset format version ",
                                                      version, " is not supported (this build "
                                                      "reads ", kDatasetFormatVersion, ")"));
  }
  SMD_ASSIGN_OR_RETURN(m.source, f.String("source"));
  SMD_ASSIGN_OR_RETURN(m.body_model_id, f.String("body_model_id"));
  SMD_ASSIGN_OR_RETURN(m.body_model_hash, f.Hash("body_model_hash"));
  SMD_ASSIGN_OR_RETURN(m.basis_topology_hash, f.Hash("basis_topology_hash"));
  SMD_ASSIGN_OR_RETURN(int64_t n, f.Count("num_vertices"));
  SMD_ASSIGN_OR_RETURN(int64_t k, f.Count("k"));
  SMD_ASSIGN_OR_RETURN(m.fps, f.Number("fps"));
  SMD_ASSIGN_OR_RETURN(int64_t window, f.Count("window"));
  SMD_ASSIGN_OR_RETURN(int64_t stride, f.Count("stride"));
  SMD_ASSIGN_OR_RETURN(int64_t seed, f.Count("seed"));
  m.num_vertices = static_cast<int>(n);
  m.k = static_cast<int>(k);
  m.window = static_cast<int>(window);
  m.stride = static_cast<int>(stride);
  m.seed = static_cast<uint64_t>(seed);
  SMD_ASSIGN_OR_RETURN(const json* mirrored, f.Get("mirrored", json::value_t::boolean));
  m.mirrored = mirrored->get<bool>();
  SMD_ASSIGN_OR_RETURN(const json* ratios, f.Get("split_ratios", json::value_t::object));
  const JsonFields rf(*ratios, source, "split_ratios.");
  for (int i = 0; i < 3; ++i) {
    SMD_ASSIGN_OR_RETURN(m.split_ratios[i], rf.Number(kSplitNames[i]));
  }
  SMD_ASSIGN_OR_RETURN(const json* splits, f.Get("splits", json::value_t::object));
  for (auto it = splits->begin(); it != splits->end(); ++it) {
    if (!it->is_object()) return f.Error("splits", "entries must be objects");
    const JsonFields sf(*it, source, absl::StrCat("splits.", it.key(), "."));
    SplitCounts c;
    SMD_ASSIGN_OR_RETURN(c.samples, sf.Count("samples"));
    SMD_ASSIGN_OR_RETURN(c.clips, sf.Count("clips"));
    SMD_ASSIGN_OR_RETURN(c.subjects, sf.Count("subjects"));
    SMD_ASSIGN_OR_RETURN(c.frames, sf.Count("frames"));
    SMD_ASSIGN_OR_RETURN(const json* actions, sf.Get("samples_per_action", json::value_t::object));
    for (auto a = actions->begin(); a != actions->end(); ++a) {
      if (!a->is_number_integer()) return sf.Error("samples_per_action", "must hold counts");
      c.samples_per_action[a.key()] = a->get<int64_t>();
    }
    m.splits[it.key()] = std::move(c);
  }
  SMD_ASSIGN_OR_RETURN(const json* actions, f.Get("action_names", json::value_t::array));
  for (const json& a : *actions) {
    if (!a.is_string()) return f.Error("action_names", "must be strings");
    m.action_names.push_back(a.get<std::string>());
  }
  SMD_ASSIGN_OR_RETURN(const json* shards, f.Get("shards", json::value_t::array));
  for (size_t i = 0; i < shards->size(); ++i) {
    const json& s = (*shards)[i];
    if (!s.is_object()) return f.Error("shards", "entries must be objects");
    const JsonFields sf(s, source, absl::StrCat("shards[", i, "]."));
    ShardInfo info;
    SMD_ASSIGN_OR_RETURN(info.file, sf.String("file"));
    SMD_ASSIGN_OR_RETURN(info.split, sf.String("split"));
    SMD_ASSIGN_OR_RETURN(int64_t bytes, sf.Count("bytes"));
    info.bytes = static_cast<uint64_t>(bytes);
    SMD_ASSIGN_OR_RETURN(info.crc32, ParseCrc(sf, "crc32"));
    SMD_ASSIGN_OR_RETURN(info.records, sf.Count("records"));
    SMD_ASSIGN_OR_RETURN(info.frames, sf.Count("frames"));
    if (info.file.find('/') != std::string::npos || info.file.empty()) {
      return sf.Error("file", "must be a plain file name inside the dataset directory");
    }
    m.shards.push_back(std::move(info));
  }
  SMD_RETURN_IF_ERROR(
      ParseFileRef(doc, "stats_file", source, &m.stats_file, &m.stats_bytes, &m.stats_crc32));
  SMD_RETURN_IF_ERROR(ParseFileRef(doc, "subjects_file", source, &m.subjects_file,
                                   &m.subjects_bytes, &m.subjects_crc32));
  // Optional: datasets without real capture (and those built before it) have none.
  if (const auto it = doc.find("capture"); it != doc.end()) {
    if (!it->is_object()) return f.Error("capture", "must be an object");
    SMD_ASSIGN_OR_RETURN(m.capture, ParseCapture(*it, source));
  }
  return m;
}

absl::StatusOr<std::string> ReadCheckedFile(const std::string& path, uint64_t bytes,
                                            uint32_t crc32) {
  SMD_ASSIGN_OR_RETURN(std::string data, ReadFileToString(path));
  if (data.size() != bytes) {
    return absl::DataLossError(absl::StrCat(path, ": ", data.size(),
                                            " bytes, the manifest says ", bytes));
  }
  const uint32_t crc = Crc32(data.data(), data.size());
  if (crc != crc32) {
    return absl::DataLossError(absl::StrFormat(
        "%s: checksum mismatch (manifest %08x, file %08x): the file is corrupted", path, crc32,
        crc));
  }
  return data;
}

absl::StatusOr<Dataset> OpenDataset(const std::string& directory) {
  const std::string path = (std::filesystem::path(directory) / kManifestFileName).string();
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) {
    if (absl::IsNotFound(text.status())) {
      return absl::NotFoundError(absl::StrCat(
          directory, ": no ", kManifestFileName, " (not a dataset, or its build did not finish)"));
    }
    return text.status();
  }
  Dataset data;
  data.directory_ = directory;
  SMD_ASSIGN_OR_RETURN(data.manifest_, ParseManifest(*text, path));
  return data;
}

absl::StatusOr<std::vector<SampleRecord>> Dataset::ReadShard(int index) const {
  if (index < 0 || index >= num_shards()) {
    return absl::OutOfRangeError(absl::StrCat("shard ", index, " of ", num_shards()));
  }
  const ShardInfo& info = manifest_.shards[index];
  const std::string path = (std::filesystem::path(directory_) / info.file).string();
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadCheckedFile(path, info.bytes, info.crc32));
  SMD_ASSIGN_OR_RETURN(std::vector<SampleRecord> records, DecodeShard(bytes, path));
  if (static_cast<int64_t>(records.size()) != info.records) {
    return absl::DataLossError(absl::StrCat(path, ": ", records.size(),
                                            " records, the manifest says ", info.records));
  }
  for (const SampleRecord& r : records) {
    if (r.rows.cols() != (Eigen::Index{manifest_.k} + 2) * 3) {
      return absl::DataLossError(absl::StrCat(path, ": sample ", r.sample_id,
                                              " has another k than the manifest's ", manifest_.k));
    }
  }
  return records;
}

absl::StatusOr<std::vector<SubjectRecord>> Dataset::ReadSubjects() const {
  const std::string path = (std::filesystem::path(directory_) / manifest_.subjects_file).string();
  SMD_ASSIGN_OR_RETURN(std::string bytes,
                       ReadCheckedFile(path, manifest_.subjects_bytes, manifest_.subjects_crc32));
  return DecodeSubjects(bytes, path);
}

absl::StatusOr<NormalizationStats> Dataset::ReadStats() const {
  const std::string path = (std::filesystem::path(directory_) / manifest_.stats_file).string();
  SMD_ASSIGN_OR_RETURN(std::string bytes,
                       ReadCheckedFile(path, manifest_.stats_bytes, manifest_.stats_crc32));
  return DecodeStats(bytes, path);
}

absl::StatusOr<SampleRecord> Dataset::FindSample(absl::string_view sample_id) const {
  for (int s = 0; s < num_shards(); ++s) {
    SMD_ASSIGN_OR_RETURN(std::vector<SampleRecord> records, ReadShard(s));
    for (SampleRecord& r : records) {
      if (r.sample_id == sample_id) return std::move(r);
    }
  }
  return absl::NotFoundError(absl::StrCat(directory_, ": no sample '", sample_id, "'"));
}

absl::StatusOr<SampleRecord> Dataset::SampleAt(int64_t index) const {
  int64_t first = 0;
  for (int s = 0; s < num_shards(); ++s) {
    const int64_t count = manifest_.shards[s].records;
    if (index >= first && index < first + count) {
      SMD_ASSIGN_OR_RETURN(std::vector<SampleRecord> records, ReadShard(s));
      return std::move(records[static_cast<size_t>(index - first)]);
    }
    first += count;
  }
  return absl::OutOfRangeError(
      absl::StrCat(directory_, ": sample index ", index, " of ", first));
}

}  // namespace smd
