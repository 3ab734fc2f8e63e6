#include "dwa3d/sim/report/report.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/mujoco_handle.h"
#include "dwa3d/sim/report/replay.h"
#include "dwa3d/sim/run/recorder.h"
#include "dwa3d/sim/world/scenario.h"

namespace dwa3d::sim::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

[[noreturn]] void Bad(const fs::path& file, const std::string& reason) {
  throw ReportInputError(file.string() + ": " + reason);
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) Bad(p, "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json ReadJson(const fs::path& p) {
  json j = json::parse(ReadFile(p), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) Bad(p, "malformed JSON (truncated or still being written?)");
  return j;
}

std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  const auto* b = reinterpret_cast<const unsigned char*>(in.data());
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = b[i] << 16;
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

// JSON safe inside <script>: no "</script>" can close it early.
std::string ScriptJson(const json& j) {
  std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

// A CSV file as {"columns": [...], "rows": [[...], ...]} with numbers where a cell is one.
json ReadCsv(const fs::path& p) {
  const std::string text = ReadFile(p);
  if (!text.empty() && text.back() != '\n') Bad(p, "truncated (the last line has no end)");
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) Bad(p, "empty");
  const std::vector<std::string> columns = SplitCsvLine(line);
  json rows = json::array();
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != columns.size()) {
      Bad(p, "line " + std::to_string(n) + ": " + std::to_string(f.size()) +
                 " fields, the header has " + std::to_string(columns.size()));
    }
    json row = json::array();
    for (const std::string& cell : f) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (!cell.empty() && end == cell.c_str() + cell.size() && std::isfinite(v)) {
        row.push_back(v);
      } else {
        row.push_back(cell);
      }
    }
    rows.push_back(std::move(row));
  }
  return {{"columns", columns}, {"rows", rows}};
}

// trajectory.csv as columns, checked against summary.json: a file cut short (a partial last line,
// a row missing fields, fewer rows than the run's simulated time) is bad input.
json ReadTrajectory(const fs::path& p, const json& summary) {
  const std::string text = ReadFile(p);
  if (text.empty() || text.back() != '\n') Bad(p, "truncated (the last line has no end)");
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line != run::TrajectoryCsvHeader()) Bad(p, "not a trajectory.csv (unexpected header)");
  const std::vector<std::string> columns = SplitCsvLine(line);
  const std::size_t nc = columns.size();
  std::vector<std::vector<double>> cols(nc - 1);
  std::vector<std::string> states;
  std::vector<int> state;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != nc) Bad(p, "line " + std::to_string(n) + ": truncated row");
    for (std::size_t c = 0; c + 1 < nc; ++c) {
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || end != f[c].c_str() + f[c].size()) {
        Bad(p, "line " + std::to_string(n) + ": " + columns[c] + ": not a number");
      }
      cols[c].push_back(v);
    }
    auto it = std::find(states.begin(), states.end(), f.back());
    if (it == states.end()) it = states.insert(states.end(), f.back());
    state.push_back(static_cast<int>(it - states.begin()));
  }
  const double sim_t = summary.value("sim_time_s", 0.0);
  const double last_t = cols[0].empty() ? 0.0 : cols[0].back();
  // The last row is the last navigator cycle: at most one cycle (a collision mid-cycle) before
  // the run's end.
  if (summary.contains("sim_time_s") && last_t < sim_t - 0.15) {
    Bad(p, "truncated: its last row is at t=" + std::to_string(last_t) + " s, the run ended at " +
               std::to_string(sim_t) + " s (summary.json)");
  }
  json j = json::object();
  for (std::size_t c = 0; c + 1 < nc; ++c) j[columns[c]] = cols[c];
  j["state"] = state;
  j["state_names"] = states;
  return j;
}

// replay.bin checked whole: magic, header, every array inside the file.
std::string ReadReplay(const fs::path& p, json* header) {
  std::string bin = ReadFile(p);
  if (bin.size() < 12 || bin.compare(0, 8, "DWA3DRP1") != 0) Bad(p, "not a replay file");
  std::uint32_t n = 0;
  std::memcpy(&n, bin.data() + 8, 4);
  if (12 + static_cast<std::size_t>(n) > bin.size()) Bad(p, "truncated (header)");
  *header = json::parse(bin.substr(12, n), nullptr, false);
  if (header->is_discarded() || !header->contains("arrays")) Bad(p, "malformed header");
  const std::size_t blob = bin.size() - 12 - n;
  for (const auto& [name, a] : (*header)["arrays"].items()) {
    const std::string type = a.value("type", "");
    const std::size_t size = type == "u8" ? 1 : (type == "i16" || type == "u16") ? 2 : 4;
    if (a.value("offset", std::size_t{0}) + a.value("count", std::size_t{0}) * size > blob) {
      Bad(p, "truncated (array " + name + ")");
    }
  }
  return bin;
}

// The run's world: world.json when recorded, else exported from world.xml now.
json WorldOf(const fs::path& run, std::string* note) {
  if (fs::exists(run / "world.json")) return ReadJson(run / "world.json");
  if (!fs::exists(run / "world.xml")) {
    *note = "no world.xml: the 3D view has no world geometry";
    return nullptr;
  }
  try {
    ModelPtr model = LoadModelFile(run / "world.xml");
    DataPtr data = MakeData(*model);
    mj_forward(model.get(), data.get());
    return WorldJson(*model, *data);
  } catch (const std::exception& e) {
    *note = std::string("world.xml could not be loaded (") + e.what() + "): no world geometry";
    return nullptr;
  }
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> PngsIn(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".png") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string RelPath(const fs::path& to, const fs::path& from_dir) {
  return fs::weakly_canonical(fs::absolute(to))
      .lexically_relative(fs::weakly_canonical(fs::absolute(from_dir)))
      .generic_string();
}

void WritePage(const fs::path& page_dir, const std::string& title, const std::string& assets,
               const json& data, bool replay_data) {
  fs::create_directories(page_dir);
  WriteFileAtomically(page_dir / "data.js", "window.DWA3D_PAGE = " + ScriptJson(data) + ";\n");
  std::string t;
  for (char c : title) {
    t += c == '<' ? "&lt;" : c == '&' ? "&amp;" : std::string(1, c);
  }
  std::string html =
      "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + t +
      "</title>\n<link rel=\"stylesheet\" href=\"" + assets +
      "/report.css\">\n</head>\n<body>\n<div id=\"app\"></div>\n"
      "<script src=\"data.js\"></script>\n";
  if (replay_data) html += "<script src=\"replay_data.js\"></script>\n";
  if (data.value("viewer", false)) html += "<script src=\"" + assets + "/replay.js\"></script>\n";
  html += "<script src=\"" + assets + "/pages.js\"></script>\n</body>\n</html>\n";
  WriteFileAtomically(page_dir / "index.html", html);
}

struct Site {
  fs::path tmp;    // where pages are written now
  fs::path final;  // where they will be (relative links are computed from there)
  bool viewer = false;
  ReportOptions options;
  std::vector<std::string> notes;
};

// One run's page at `page` (relative to the site). `full`: with replay.bin and figures.
json RunPage(Site& site, const fs::path& run, const fs::path& page, bool full,
             const std::string& back_link) {
  const fs::path summary_file = run / "summary.json";
  if (!fs::exists(summary_file)) {
    if (fs::exists(run / "world.xml") || fs::exists(run / "trajectory.csv")) {
      Bad(summary_file, "missing: the run is still in progress (summary.json is written last)");
    }
    Bad(run, "not a run, suite or sweep folder (no summary.json, suite.json or sweep.json)");
  }
  const json summary = ReadJson(summary_file);
  if (!summary.is_object() || !summary.contains("outcome")) Bad(summary_file, "not a run summary");
  const fs::path traj_file = run / "trajectory.csv";
  if (!fs::exists(traj_file)) Bad(traj_file, "missing");
  json data = {{"kind", "run"}, {"name", run.filename().string()}, {"summary", summary}};
  data["back"] = back_link;
  data["trajectory"] = ReadTrajectory(traj_file, summary);
  data["paths"] = fs::exists(run / "paths.json") ? ReadJson(run / "paths.json") : json::array();
  const fs::path final_page = site.final / page;
  data["run_link"] = RelPath(run, final_page);
  if (fs::exists(run / "scenario.effective.yaml")) {
    data["scenario_yaml"] = ReadFile(run / "scenario.effective.yaml");
    try {
      const world::Scenario sc = world::LoadScenario((run / "scenario.effective.yaml").string());
      json goals = json::array();
      for (const auto& g : sc.goals_W) goals.push_back({g.x(), g.y(), g.z()});
      data["goals"] = goals;
    } catch (const std::exception&) {
      data["goals"] = json::array();  // the page still shows the rest
    }
  }
  std::string note;
  data["world"] = WorldOf(run, &note);
  if (!note.empty()) data["notes"].push_back(note);
  data["viewer"] = site.viewer;
  if (!site.viewer) {
    data["notes"].push_back(
        "the 3D viewer is not built (tools/report/dist/replay.js): run bash tools/setup.sh");
  }
  // Snapshots stay where they are, linked.
  json snaps = json::array();
  for (const std::string& f : PngsIn(run / "snapshots")) {
    snaps.push_back(RelPath(run / "snapshots" / f, final_page));
  }
  data["snapshots"] = snaps;
  const fs::path page_dir = site.tmp / page;
  fs::create_directories(page_dir);
  json figures = json::array();
  if (full && site.options.figures) {
    // Debian's python3 (its matplotlib), not whatever python3 comes first on PATH.
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = python + " " + ShellQuote(site.options.figures_script.string()) + " " +
                            ShellQuote(run.string()) + " --out " +
                            ShellQuote((page_dir / "figures").string()) + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) {
      for (const std::string& f : PngsIn(page_dir / "figures")) {
        if (f != "cycle_times.png" && f != "comparison.png") figures.push_back("figures/" + f);
      }
    } else {
      data["notes"].push_back(
          "tools/figures.py failed or python3-matplotlib is missing: no figures");
    }
  } else {
    for (const std::string& f : PngsIn(run / "figures")) {
      figures.push_back(RelPath(run / "figures" / f, final_page));
    }
  }
  data["figures"] = figures;
  bool replay = false;
  if (full && fs::exists(run / "replay.bin")) {
    json header;
    const std::string bin = ReadReplay(run / "replay.bin", &header);
    // Base64 in 1 MiB strings (each a whole number of 4-character groups): Chromium parses an
    // array of them about twice as fast as one 18 MB literal.
    const std::string b64 = Base64(bin);
    std::string js = "window.DWA3D_REPLAY_B64 = [\n";
    constexpr std::size_t kChunk = 1u << 20;
    for (std::size_t i = 0; i < b64.size(); i += kChunk) {
      js.append("\"").append(b64, i, kChunk).append(i + kChunk < b64.size() ? "\",\n" : "\"\n");
    }
    js += "];\n";
    WriteFileAtomically(page_dir / "replay_data.js", js);
    replay = true;
    data["replay"] = {{"bytes", bin.size()}, {"cycles", header.value("cycles", 0)}};
  } else if (full) {
    data["notes"].push_back(
        "no replay.bin: fly the run with --record replay for the voxels, LiDAR, beam and "
        "candidates");
  } else if (fs::exists(run / "replay.bin")) {
    data["notes"].push_back("replay recorded: dwa3d-sim report " + run.string() + " shows it");
  }
  const std::string assets = RelPath(site.final / "assets", final_page);
  WritePage(page_dir, run.filename().string(), assets, data, replay);
  return data;
}

void CopyAssets(Site& site) {
  const fs::path src = site.options.assets_dir / "src";
  const fs::path dst = site.tmp / "assets";
  fs::create_directories(dst);
  for (const char* f : {"pages.js", "report.css"}) {
    if (!fs::exists(src / f)) {
      throw std::runtime_error((src / f).string() + ": missing (the report's page scripts)");
    }
    WriteFileAtomically(dst / f, ReadFile(src / f));
  }
  const fs::path bundle = site.options.assets_dir / "dist" / "replay.js";
  site.viewer = fs::exists(bundle);
  if (site.viewer) WriteFileAtomically(dst / "replay.js", ReadFile(bundle));
}

json SummaryRow(const json& s) {
  json r = json::object();
  for (const char* k : {"outcome", "verdict", "failures", "reason", "time_to_goal_s",
                        "path_length_m", "mean_speed_xy_mps", "max_speed_xy_mps", "min_clearance_m",
                        "real_time_factor", "sim_time_s", "complete"}) {
    if (s.contains(k)) r[k] = s[k];
  }
  if (s.contains("cycle_time_s")) r["cycle_time_s"] = s["cycle_time_s"];
  return r;
}

void SuitePage(Site& site, const fs::path& dir) {
  const json suite = ReadJson(dir / "suite.json");
  if (!suite.is_array()) Bad(dir / "suite.json", "not a suite record (an array)");
  json rows = json::array();
  for (const json& e : suite) {
    const std::string name = e.value("scenario", "");
    json row = {{"scenario", name},
                {"exit_code", e.value("exit_code", -1)},
                {"pass", e.value("pass", false)}};
    if (e.contains("summary") && e["summary"].is_object()) row.update(SummaryRow(e["summary"]));
    const fs::path run = dir / name;
    if (!name.empty() && fs::exists(run / "summary.json")) {
      try {
        RunPage(site, run, fs::path("runs") / name, false, "../../index.html");
        row["link"] = "runs/" + name + "/index.html";
      } catch (const ReportInputError& err) {  // one bad run leaves its row unlinked
        row["problem"] = err.what();
      }
    }
    rows.push_back(std::move(row));
  }
  json data = {{"kind", "suite"}, {"name", dir.filename().string()}, {"rows", rows}};
  WritePage(site.tmp, "suite " + dir.filename().string(), "assets", data, false);
}

void SweepPage(Site& site, const fs::path& dir) {
  const json sweep = ReadJson(dir / "sweep.json");
  json data = {{"kind", "sweep"}, {"name", dir.filename().string()}, {"sweep", sweep}};
  const json results = ReadCsv(dir / "results.csv");
  data["results"] = results;
  if (fs::exists(dir / "points.csv")) data["points"] = ReadCsv(dir / "points.csv");
  if (fs::exists(dir / "manifest.json")) {
    const json m = ReadJson(dir / "manifest.json");
    for (const char* k : {"name", "swept_keys", "keys", "axes"}) {
      if (m.contains(k)) data["manifest"][k] = m[k];
    }
  }
  // Every run's page (no replay).
  const auto& cols = results["columns"];
  const auto folder_it = std::find(cols.begin(), cols.end(), "folder");
  const auto id_it = std::find(cols.begin(), cols.end(), "id");
  json links = json::object();
  if (folder_it != cols.end() && id_it != cols.end()) {
    const std::size_t fc = static_cast<std::size_t>(folder_it - cols.begin());
    const std::size_t ic = static_cast<std::size_t>(id_it - cols.begin());
    for (const json& row : results["rows"]) {
      const std::string id = row[ic].is_string() ? row[ic].get<std::string>() : row[ic].dump();
      const std::string folder = row[fc].is_string() ? row[fc].get<std::string>() : "";
      const fs::path run = dir / folder;
      if (folder.empty() || !fs::exists(run / "summary.json")) continue;
      try {
        RunPage(site, run, fs::path("runs") / id, false, "../../index.html");
        links[id] = "runs/" + id + "/index.html";
      } catch (const ReportInputError& err) {
        links[id] = nullptr;
        site.notes.push_back(err.what());
      }
    }
  }
  data["links"] = links;
  // What tools/sweep_report.py left in the old report/ is carried over.
  json carried = json::array();
  for (const std::string& f : PngsIn(dir / "report")) {
    WriteFileAtomically(site.tmp / f, ReadFile(dir / "report" / f));
    carried.push_back(f);
  }
  if (fs::exists(dir / "report" / "worst_runs.md")) {
    WriteFileAtomically(site.tmp / "worst_runs.md", ReadFile(dir / "report" / "worst_runs.md"));
  }
  data["images"] = carried;
  WritePage(site.tmp, "sweep " + dir.filename().string(), "assets", data, false);
}

std::uintmax_t SizeOf(const fs::path& dir) {
  std::uintmax_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) n += e.file_size();
  }
  return n;
}

}  // namespace

ReportResult WriteReport(const fs::path& dir_in, const ReportOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(dir_in, ec)) Bad(dir_in, "not a folder");
  const fs::path dir = fs::absolute(dir_in).lexically_normal();
  ReportResult result;
  if (fs::exists(dir / "sweep.json")) {
    result.kind = "sweep";
  } else if (fs::exists(dir / "manifest.json")) {
    Bad(dir / "sweep.json", "missing: the sweep is still in progress (or was interrupted)");
  } else if (fs::exists(dir / "suite.json")) {
    result.kind = "suite";
  } else {
    result.kind = "run";
  }
  Site site;
  site.options = options;
  site.final = dir / "report";
  site.tmp = dir / (".report.tmp." + std::to_string(::getpid()));
  fs::remove_all(site.tmp, ec);
  try {
    fs::create_directories(site.tmp);
    CopyAssets(site);
    if (result.kind == "run") {
      RunPage(site, dir, ".", true, "");
    } else if (result.kind == "suite") {
      SuitePage(site, dir);
    } else {
      SweepPage(site, dir);
    }
    // Into place: the old report goes aside first, so a failure leaves one or the other.
    const fs::path old = dir / (".report.old." + std::to_string(::getpid()));
    fs::remove_all(old, ec);
    if (fs::exists(site.final)) fs::rename(site.final, old);
    fs::rename(site.tmp, site.final);
    fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(site.tmp, ec);
    throw;
  }
  result.index = site.final / "index.html";
  result.bytes = SizeOf(site.final);
  for (const std::string& n : site.notes) result.notes += (result.notes.empty() ? "" : "; ") + n;
  return result;
}

}  // namespace dwa3d::sim::report
