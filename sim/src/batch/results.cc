#include "dwa3d/sim/batch/results.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <fstream>
#include <set>
#include <sstream>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d_version.h"  // generated at build time (version.cmake)

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr RunStatus kStatuses[] = {RunStatus::kPass, RunStatus::kFail, RunStatus::kCrash,
                                   RunStatus::kTimeout, RunStatus::kError};

std::string Host() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? buf : "unknown";
}

// The numbers and words of a run's summary.json that the tables use.
json Metrics(const json& s) {
  json m = json::object();
  if (!s.is_object()) return m;
  for (const char* k :
       {"outcome", "verdict", "time_to_goal_s", "path_length_m", "min_clearance_m",
        "mean_speed_xy_mps", "emergency_brakes", "replans", "sim_time_s", "real_time_factor"}) {
    if (s.contains(k)) m[k] = s[k];
  }
  const json dwa = s.value("cycle_time_s", json::object()).value("dwa3d", json::object());
  if (dwa.is_object()) {
    m["dwa3d_median_s"] = dwa.value("median", json());
    m["dwa3d_max_s"] = dwa.value("max", json());
  }
  json avoidance = json::object();
  if (s.contains("avoidance") && s["avoidance"].is_array()) {
    for (const json& a : s["avoidance"]) {
      if (a.is_object() && a.contains("obstacle") && a.contains("observed")) {
        avoidance[a["obstacle"].get<std::string>()] = a["observed"];
      }
    }
  }
  m["avoidance"] = avoidance;
  return m;
}

std::string FailReason(const json& s) {
  std::string why = s.value("reason", "");
  if (s.contains("failures") && s["failures"].is_array()) {
    for (const json& f : s["failures"]) {
      if (f.is_string()) why += (why.empty() ? "" : "; ") + f.get<std::string>();
    }
  }
  return why;
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A CSV cell of a JSON value: numbers shortest round-trip, strings as they are, null empty.
std::string Cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) return Number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void Row(std::ostringstream& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << Quote(cells[i]);
  out << "\n";
}

double Metric(const RunRecord& r, const char* key) {
  const auto it = r.metrics.find(key);
  return it != r.metrics.end() && it->is_number() ? it->get<double>() : std::nan("");
}

}  // namespace

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kPass:
      return "pass";
    case RunStatus::kFail:
      return "fail";
    case RunStatus::kCrash:
      return "crash";
    case RunStatus::kTimeout:
      return "timeout";
    case RunStatus::kError:
      return "error";
  }
  return "error";
}

bool ParseRunStatus(const std::string& text, RunStatus* out) {
  for (const RunStatus s : kStatuses) {
    if (text == ToString(s)) {
      *out = s;
      return true;
    }
  }
  return false;
}

RunRecord Classify(const PlannedRun& run, const ChildOutcome& outcome, const json& summary) {
  RunRecord r;
  r.id = run.id;
  r.wall_s = outcome.wall_s;
  r.host = Host();
  r.metrics = Metrics(summary);
  r.stderr_tail = outcome.stderr_tail;
  r.exit_code = outcome.end == ChildEnd::kExited ? outcome.exit_code : -1;
  r.signal = outcome.signal;
  const std::string verdict =
      summary.is_object() ? summary.value("verdict", std::string()) : std::string();
  switch (outcome.end) {
    case ChildEnd::kTimedOut:
      r.status = RunStatus::kTimeout;
      r.reason = "still running after the watchdog's " + Number(outcome.timeout_s) +
                 " s (wall clock); killed";
      break;
    case ChildEnd::kSignaled:
      r.status = RunStatus::kCrash;
      r.reason = "killed by " + SignalName(outcome.signal);
      break;
    case ChildEnd::kNotStarted:
      r.status = RunStatus::kError;
      r.reason = outcome.error;
      break;
    case ChildEnd::kExited:
      if (outcome.exit_code == 0 && verdict == "pass") {
        r.status = RunStatus::kPass;
      } else if (outcome.exit_code == 1 && verdict == "fail") {
        r.status = RunStatus::kFail;
        r.reason = FailReason(summary);
      } else {
        r.status = RunStatus::kError;
        r.reason = outcome.exit_code == 2   ? "bad input (exit 2)"
                   : outcome.exit_code == 3 ? "internal error (exit 3)"
                                            : "exit " + std::to_string(outcome.exit_code);
        if (outcome.exit_code <= 1) {
          r.reason += verdict.empty() ? " without a summary.json" : " with verdict " + verdict;
        }
      }
      break;
  }
  if (r.status == RunStatus::kPass) r.stderr_tail.clear();
  return r;
}

json ToJson(const RunRecord& r, const PlannedRun& run) {
  return {{"id", r.id},
          {"status", ToString(r.status)},
          {"exit_code", r.exit_code},
          {"signal", r.signal},
          {"signal_name", r.signal ? SignalName(r.signal) : ""},
          {"reason", r.reason},
          {"stderr_tail", r.stderr_tail},
          {"wall_s", r.wall_s},
          {"host", r.host},
          {"metrics", r.metrics},
          {"run",
           {{"index", run.index},
            {"scenario", run.scenario},
            {"params", run.params},
            {"seed", run.seed}}}};
}

std::optional<RunRecord> ReadRecord(const fs::path& result_json, const PlannedRun& run) {
  std::ifstream in(result_json);
  if (!in) return std::nullopt;
  const json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  RunRecord r;
  try {
    if (!j.is_object() || j.at("id") != run.id) return std::nullopt;
    if (!ParseRunStatus(j.at("status").get<std::string>(), &r.status)) return std::nullopt;
    r.id = run.id;
    r.exit_code = j.at("exit_code").get<int>();
    r.signal = j.at("signal").get<int>();
    r.reason = j.at("reason").get<std::string>();
    r.stderr_tail = j.at("stderr_tail").get<std::string>();
    r.wall_s = j.at("wall_s").get<double>();
    r.host = j.at("host").get<std::string>();
    r.metrics = j.at("metrics");
  } catch (const json::exception&) {
    return std::nullopt;
  }
  return r;
}

Interval WilsonInterval(std::size_t successes, std::size_t n, double z) {
  if (n == 0) return {};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::string AccountingLine(const Accounting& a) {
  std::string s = std::to_string(a.planned) + " planned = " + std::to_string(a.pass) + " pass + " +
                  std::to_string(a.fail) + " fail + " + std::to_string(a.crash) + " crash + " +
                  std::to_string(a.timeout) + " timeout + " + std::to_string(a.error) + " error";
  if (a.missing) s += ", " + std::to_string(a.missing) + " missing";
  return s;
}

fs::path RunFolder(const PlannedRun& run) { return fs::path("runs") / run.id; }

std::string ProgramVersion() { return DWA3D_VERSION; }

Accounting WriteSweepResults(const fs::path& out_dir, const Manifest& m, const Shard& shard,
                             const std::map<std::string, RunRecord>& records) {
  std::vector<const PlannedRun*> runs;
  for (const PlannedRun& r : m.runs) {
    if (shard.Contains(r)) runs.push_back(&r);
  }
  std::set<std::string> obstacles;
  for (const auto& [id, rec] : records) {
    if (rec.metrics.contains("avoidance")) {
      for (const auto& [name, side] : rec.metrics["avoidance"].items()) obstacles.insert(name);
    }
  }
  auto record_of = [&records](const PlannedRun& r) -> const RunRecord* {
    const auto it = records.find(r.id);
    return it == records.end() ? nullptr : &it->second;
  };

  Accounting acc;
  std::ostringstream table;
  {
    std::vector<std::string> head = {"index", "id", "scenario", "seed"};
    head.insert(head.end(), m.param_keys.begin(), m.param_keys.end());
    for (const char* c :
         {"status", "exit_code", "signal", "reason", "outcome", "verdict", "time_to_goal_s",
          "path_length_m", "min_clearance_m", "mean_speed_xy_mps", "emergency_brakes", "replans"}) {
      head.push_back(c);
    }
    for (const std::string& o : obstacles) head.push_back("avoidance." + o);
    for (const char* c :
         {"dwa3d_median_s", "dwa3d_max_s", "real_time_factor", "wall_s", "folder"}) {
      head.push_back(c);
    }
    Row(table, head);
  }
  for (const PlannedRun* r : runs) {
    ++acc.planned;
    const RunRecord* rec = record_of(*r);
    std::vector<std::string> row = {std::to_string(r->index), r->id, r->scenario,
                                    std::to_string(r->seed)};
    for (const auto& [k, v] : r->params) row.push_back(v);
    if (!rec) {
      ++acc.missing;
      row.push_back("missing");
      row.resize(row.size() + 11 + obstacles.size() + 4);
      row.push_back(RunFolder(*r).string());
      Row(table, row);
      continue;
    }
    switch (rec->status) {
      case RunStatus::kPass:
        ++acc.pass;
        break;
      case RunStatus::kFail:
        ++acc.fail;
        break;
      case RunStatus::kCrash:
        ++acc.crash;
        break;
      case RunStatus::kTimeout:
        ++acc.timeout;
        break;
      case RunStatus::kError:
        ++acc.error;
        break;
    }
    const json& mt = rec->metrics;
    auto get = [&mt](const char* k) { return mt.contains(k) ? Cell(mt[k]) : std::string(); };
    row.push_back(ToString(rec->status));
    row.push_back(rec->exit_code >= 0 ? std::to_string(rec->exit_code) : "");
    row.push_back(rec->signal ? SignalName(rec->signal) : "");
    row.push_back(rec->reason);
    for (const char* k : {"outcome", "verdict", "time_to_goal_s", "path_length_m",
                          "min_clearance_m", "mean_speed_xy_mps", "emergency_brakes", "replans"}) {
      row.push_back(get(k));
    }
    const json avoidance = mt.value("avoidance", json::object());
    for (const std::string& o : obstacles) {
      row.push_back(avoidance.contains(o) ? Cell(avoidance[o]) : "");
    }
    for (const char* k : {"dwa3d_median_s", "dwa3d_max_s", "real_time_factor"}) {
      row.push_back(get(k));
    }
    row.push_back(Number(rec->wall_s));
    row.push_back(RunFolder(*r).string());
    Row(table, row);
  }

  // Per parameter point, in manifest order.
  std::ostringstream points;
  {
    std::vector<std::string> head = {"point", "scenario"};
    head.insert(head.end(), m.param_keys.begin(), m.param_keys.end());
    for (const char* c : {"runs", "pass", "fail", "crash", "timeout", "error", "success_rate",
                          "success_low95", "success_high95", "median_time_to_goal_s",
                          "median_path_length_m", "median_min_clearance_m"}) {
      head.push_back(c);
    }
    for (const std::string& o : obstacles) head.push_back("avoidance." + o);
    head.push_back("median_dwa3d_cycle_s");
    Row(points, head);
  }
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t j = i;
    while (j < runs.size() && runs[j]->point == runs[i]->point) ++j;
    std::size_t counts[5] = {};
    std::vector<double> time_s, dist_m, clear_m, dwa_s;
    std::vector<std::map<std::string, std::size_t>> sides(obstacles.size());
    for (std::size_t k = i; k < j; ++k) {
      const RunRecord* rec = record_of(*runs[k]);
      if (!rec) continue;
      ++counts[static_cast<int>(rec->status)];
      const std::pair<std::vector<double>*, const char*> medians[] = {{&time_s, "time_to_goal_s"},
                                                                      {&dist_m, "path_length_m"},
                                                                      {&clear_m, "min_clearance_m"},
                                                                      {&dwa_s, "dwa3d_median_s"}};
      for (const auto& [list, key] : medians) {
        const double v = Metric(*rec, key);
        if (std::isfinite(v)) list->push_back(v);
      }
      const json avoidance = rec->metrics.value("avoidance", json::object());
      std::size_t o = 0;
      for (const std::string& name : obstacles) {
        if (avoidance.contains(name) && avoidance[name].is_string()) {
          ++sides[o][avoidance[name].get<std::string>()];
        }
        ++o;
      }
    }
    const std::size_t n = j - i;
    const std::size_t pass = counts[static_cast<int>(RunStatus::kPass)];
    const Interval ci = WilsonInterval(pass, n);
    std::vector<std::string> row = {std::to_string(runs[i]->point), runs[i]->scenario};
    for (const auto& [k, v] : runs[i]->params) row.push_back(v);
    row.push_back(std::to_string(n));
    for (const std::size_t c : counts) row.push_back(std::to_string(c));
    row.push_back(Number(n ? static_cast<double>(pass) / static_cast<double>(n) : std::nan("")));
    row.push_back(Number(ci.low));
    row.push_back(Number(ci.high));
    row.push_back(Number(Median(time_s)));
    row.push_back(Number(Median(dist_m)));
    row.push_back(Number(Median(clear_m)));
    for (const auto& side : sides) {
      // The most frequent; a tie goes to the first name in alphabetical order.
      std::string best;
      std::size_t best_n = 0;
      for (const auto& [name, c] : side) {
        if (c > best_n) best = name, best_n = c;
      }
      row.push_back(best);
    }
    row.push_back(Number(Median(dwa_s)));
    Row(points, row);
    i = j;
  }

  const json summary = {
      {"sweep", m.sweep_name},
      {"program_version", m.program_version},
      {"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
      {"planned", acc.planned},
      {"pass", acc.pass},
      {"fail", acc.fail},
      {"crash", acc.crash},
      {"timeout", acc.timeout},
      {"error", acc.error},
      {"missing", acc.missing},
      {"balanced", acc.Balanced()},
      {"files",
       {{"manifest", "manifest.json"}, {"results", "results.csv"}, {"points", "points.csv"}}}};
  WriteFileAtomically(out_dir / "results.csv", table.str());
  WriteFileAtomically(out_dir / "points.csv", points.str());
  WriteFileAtomically(out_dir / "sweep.json", summary.dump(2) + "\n");
  return acc;
}

}  // namespace dwa3d::sim::batch
