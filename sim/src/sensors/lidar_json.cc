#include "dwa3d/sim/sensors/lidar_json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../one_line.h"
#include "dwa3d/sim/input_file.h"

namespace dwa3d::sim::sensors {
namespace {

using nlohmann::json;

// Reads typed values out of a JSON object; errors name the file and the key path.
class Reader {
 public:
  Reader(const json& obj, std::string file, std::string path)
      : obj_(obj), file_(std::move(file)), path_(std::move(path)) {
    if (!obj_.is_object()) Fail("must be an object");
  }

  [[noreturn]] void Fail(const std::string& why, const std::string& key = "") const {
    const std::string where = key.empty() ? path_ : (path_.empty() ? key : path_ + "." + key);
    throw SensorConfigError(
        OneLine(file_ + ": " + (where.empty() ? "" : "key '" + where + "' ") + why));
  }

  void OnlyKeys(const std::vector<std::string>& keys) const {
    for (const auto& [k, v] : obj_.items()) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) Fail("is not a known key", k);
    }
  }

  void Number(const char* key, double& out) const {
    if (!obj_.contains(key)) return;
    if (!obj_[key].is_number()) Fail("must be a number", key);
    out = obj_[key].get<double>();
    if (!std::isfinite(out)) Fail("must be finite", key);
  }
  void Integer(const char* key, int& out) const {
    if (!obj_.contains(key)) return;
    if (!obj_[key].is_number_integer()) Fail("must be an integer", key);
    const std::int64_t v = obj_[key].get<std::int64_t>();
    if (v < -1000000 || v > 1000000) Fail("is out of range", key);
    out = static_cast<int>(v);
  }
  void Bool(const char* key, bool& out) const {
    if (!obj_.contains(key)) return;
    if (!obj_[key].is_boolean()) Fail("must be true or false", key);
    out = obj_[key].get<bool>();
  }
  void Vector3(const char* key, Eigen::Vector3d& out) const {
    if (!obj_.contains(key)) Fail("is missing", key);
    const json& a = obj_[key];
    if (!a.is_array() || a.size() != 3) Fail("must be an array of 3 numbers", key);
    for (int i = 0; i < 3; ++i) {
      if (!a[static_cast<size_t>(i)].is_number()) Fail("must be an array of 3 numbers", key);
      out[i] = a[static_cast<size_t>(i)].get<double>();
    }
    if (!out.allFinite()) Fail("must be finite", key);
  }
  const json* Get(const char* key) const { return obj_.contains(key) ? &obj_[key] : nullptr; }
  // Each element of array `key` as a Reader.
  template <typename F>
  void Each(const char* key, F&& f) const {
    const json* a = Get(key);
    if (!a) return;
    if (!a->is_array()) Fail("must be an array", key);
    for (size_t i = 0; i < a->size(); ++i) {
      f(Reader((*a)[i], file_, Sub(key) + "[" + std::to_string(i) + "]"));
    }
  }
  std::string Sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }

 private:
  const json& obj_;
  std::string file_;
  std::string path_;
};

// The archive that collects the keys a struct's Serialize (param_info.h) names, old names
// included (they get their own message).
struct KeyNames {
  std::vector<std::string> keys;
  template <class V>
  void Visit(const ParamInfo& info, V*) {
    keys.emplace_back(info.name);
    if (info.old_name) keys.emplace_back(info.old_name);
  }
};

template <class T>
std::vector<std::string> KeysOf(T value, std::initializer_list<const char*> also = {}) {
  KeyNames names;
  value.Serialize(&names);
  names.keys.insert(names.keys.end(), also.begin(), also.end());
  return names.keys;
}

// A struct's Serialize through a Reader: each key it visits, typed as there (the caller has
// refused the unknown keys, KeysOf).
class ParamReader {
 public:
  explicit ParamReader(const Reader& r) : r_(r) {}
  void Visit(const ParamInfo& info, double* v) {
    if (Has(info)) r_.Number(info.name, *v);
  }
  void Visit(const ParamInfo& info, int* v) {
    if (Has(info)) r_.Integer(info.name, *v);
  }
  void Visit(const ParamInfo& info, bool* v) {
    if (Has(info)) r_.Bool(info.name, *v);
  }
  void Visit(const ParamInfo& info, Eigen::Vector3d* v) {
    if (Has(info)) r_.Vector3(info.name, *v);
  }

 private:
  bool Has(const ParamInfo& info) const {
    if (info.old_name && r_.Get(info.old_name)) {
      r_.Fail(std::string("is renamed to ") + info.name + " (names carry units)", info.old_name);
    }
    if (!r_.Get(info.name) && info.required) r_.Fail("is missing", info.name);
    return r_.Get(info.name) != nullptr;
  }
  const Reader& r_;
};

template <class T>
void ReadParams(const Reader& r, T* value) {
  ParamReader archive(r);
  value->Serialize(&archive);
}

template <class T>
void ReadList(const Reader& r, const char* key, std::vector<T>* list) {
  const std::vector<std::string> keys = KeysOf(T{});
  r.Each(key, [&](const Reader& e) {
    e.OnlyKeys(keys);
    list->emplace_back();
    ReadParams(e, &list->back());
  });
}

void ReadFaults(const Reader& r, LidarFaults& f) {
  r.OnlyKeys(KeysOf(LidarFaults{}, {"dust", "outages", "reduced_rates"}));
  ReadParams(r, &f);
  ReadList(r, "dust", &f.dust);
  ReadList(r, "outages", &f.outages);
  ReadList(r, "reduced_rates", &f.reduced_rates);
}

}  // namespace

Os0Config LoadOs0ConfigJson(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  std::string in;
  try {
    in = ReadInputFile(json_path);  // capped (docs/hardening.md, "Limits")
  } catch (const InputFileError& e) {
    throw SensorConfigError(file + ": the LiDAR config file: " + e.what());
  }
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw SensorConfigError(file + ": not valid JSON: " + e.what());
  }
  Os0Config c;
  const Reader r(root, file, "");
  r.OnlyKeys(KeysOf(Os0Config{}, {"beam_metadata", "faults"}));
  ReadParams(r, &c);
  if (const json* beams = r.Get("beam_metadata")) {
    if (!beams->is_string()) r.Fail("must be a file name", "beam_metadata");
    std::filesystem::path p = beams->get<std::string>();
    if (p.is_relative()) p = json_path.parent_path() / p;
    c.beams = LoadOusterBeamIntrinsics(p);
  }
  if (const json* faults = r.Get("faults")) ReadFaults(Reader(*faults, file, "faults"), c.faults);
  const ValidationReport report = c.Validate();
  if (!report.ok()) {
    const Problem& p = report.errors.front();
    throw SensorConfigError(OneLine(file + ": key '" + p.key + "' " + p.reason));
  }
  return c;
}

}  // namespace dwa3d::sim::sensors
