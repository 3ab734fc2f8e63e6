#include "dwa3d/sim/sensors/lidar_json.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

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

  void OnlyKeys(std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : obj_.items()) {
      bool known = false;
      for (const char* allowed : keys) known |= k == allowed;
      if (!known) Fail("is not a known key", k);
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

void ReadFaults(const Reader& r, LidarFaults& f) {
  r.OnlyKeys({"range_noise", "range_sigma_m", "dropout_probability", "grazing_angle_deg",
              "grazing_dropout_probability", "dust", "outages", "reduced_rates"});
  r.Bool("range_noise", f.range_noise);
  r.Number("range_sigma_m", f.range_sigma_m);
  r.Number("dropout_probability", f.dropout_probability);
  double grazing_deg = f.grazing_angle_rad * 180.0 / std::numbers::pi;
  r.Number("grazing_angle_deg", grazing_deg);
  f.grazing_angle_rad = grazing_deg * std::numbers::pi / 180.0;
  r.Number("grazing_dropout_probability", f.grazing_dropout_probability);
  r.Each("dust", [&](const Reader& e) {
    e.OnlyKeys({"min_W", "max_W", "extinction_per_m"});
    DustVolume d;
    e.Vector3("min_W", d.min_W);
    e.Vector3("max_W", d.max_W);
    e.Number("extinction_per_m", d.extinction_per_m);
    f.dust.push_back(d);
  });
  r.Each("outages", [&](const Reader& e) {
    e.OnlyKeys({"start_s", "end_s"});
    TimeInterval t;
    e.Number("start_s", t.start_s);
    e.Number("end_s", t.end_s);
    f.outages.push_back(t);
  });
  r.Each("reduced_rates", [&](const Reader& e) {
    e.OnlyKeys({"start_s", "end_s", "keep_every_n"});
    ReducedRate rr;
    e.Number("start_s", rr.start_s);
    e.Number("end_s", rr.end_s);
    e.Integer("keep_every_n", rr.keep_every_n);
    f.reduced_rates.push_back(rr);
  });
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
  r.OnlyKeys({"columns", "rate_hz", "min_range_m", "max_range_m", "motion_distortion",
              "beam_metadata", "faults"});
  r.Integer("columns", c.columns);
  r.Number("rate_hz", c.rate_hz);
  r.Number("min_range_m", c.min_range_m);
  r.Number("max_range_m", c.max_range_m);
  r.Bool("motion_distortion", c.motion_distortion);
  if (const json* beams = r.Get("beam_metadata")) {
    if (!beams->is_string()) r.Fail("must be a file name", "beam_metadata");
    std::filesystem::path p = beams->get<std::string>();
    if (p.is_relative()) p = json_path.parent_path() / p;
    c.beams = LoadOusterBeamIntrinsics(p);
  }
  if (const json* faults = r.Get("faults")) ReadFaults(Reader(*faults, file, "faults"), c.faults);
  try {
    c.Validate();
  } catch (const SensorConfigError& e) {
    throw SensorConfigError(file + ": " + e.what());
  }
  return c;
}

}  // namespace dwa3d::sim::sensors
