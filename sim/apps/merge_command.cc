// dwa3d-sim merge SHARD_DIR... --out DIR: the shard folders of one sweep (`dwa3d-sim sweep
// --shard K/N`, on one machine or many) combined into one sweep folder, as if it had run
// unsharded: DIR/manifest.json, DIR/runs/ID/ (copied), results.csv, points.csv, sweep.json.
// Every planned run must have a finished result in exactly one of the folders; otherwise it names
// the missing and duplicated runs, writes nothing and exits 3.
// Exit 0: merged; 1: merged, but some runs crashed, timed out or hit an error; 2: bad input
// (not a sweep folder, folders of different sweeps or program versions, DIR holds a sweep).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/batch/manifest.h"
#include "dwa3d/sim/batch/results.h"

namespace dwa3d::sim::apps {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

int Merge(const MergeOptions& o) {
  const std::string me = "dwa3d-sim merge: ";
  batch::Manifest manifest;
  try {
    for (std::size_t i = 0; i < o.dirs.size(); ++i) {
      batch::Shard shard;
      const batch::Manifest m = batch::LoadManifest(fs::path(o.dirs[i]) / "manifest.json", &shard);
      std::string why;
      if (i == 0) {
        manifest = m;
      } else if (!batch::SamePlan(manifest, m, &why)) {
        std::cerr << me << o.dirs[i] << " is not a shard of the sweep in " << o.dirs[0] << ": "
                  << why << "\n";
        return 2;
      }
    }
  } catch (const batch::SweepError& e) {
    std::cerr << me << e.what() << "\n";
    return 2;
  }
  const fs::path out = o.out;
  if (fs::exists(out / "manifest.json")) {
    std::cerr << me << out.string() << " already holds a sweep; choose another --out\n";
    return 2;
  }

  // Where each run's finished result lies.
  std::map<std::string, batch::RunRecord> records;
  std::map<std::string, fs::path> source;
  std::vector<std::string> missing, duplicated;
  for (const batch::PlannedRun& r : manifest.runs) {
    std::vector<std::string> holders;
    for (const std::string& dir : o.dirs) {
      const fs::path run_dir = fs::path(dir) / batch::RunFolder(r);
      if (auto rec = batch::ReadRecord(run_dir / "result.json", r)) {
        holders.push_back(dir);
        records.emplace(r.id, std::move(*rec));
        source.emplace(r.id, run_dir);
      }
    }
    if (holders.empty()) missing.push_back(r.id);
    if (holders.size() > 1) {
      std::string where;
      for (const std::string& h : holders) where += (where.empty() ? "" : ", ") + h;
      duplicated.push_back(r.id + " (in " + where + ")");
    }
  }
  if (!missing.empty() || !duplicated.empty()) {
    auto list = [&](const char* what, const std::vector<std::string>& ids) {
      if (ids.empty()) return;
      std::cerr << me << ids.size() << " of " << manifest.runs.size() << " runs " << what << ":";
      for (std::size_t i = 0; i < ids.size() && i < 20; ++i) std::cerr << " " << ids[i];
      std::cerr << (ids.size() > 20 ? " ..." : "") << "\n";
    };
    list("have no finished result in any folder", missing);
    list("have a result in more than one folder", duplicated);
    std::cerr << me << "nothing merged\n";
    return 3;
  }

  batch::Accounting acc;
  try {
    fs::create_directories(out / "runs");
    for (const batch::PlannedRun& r : manifest.runs) {
      // Copied beside, then renamed: a merge cut short leaves no half-copied run folder.
      const fs::path dst = out / batch::RunFolder(r);
      const fs::path tmp = out / "runs" / ("." + r.id + ".partial");
      fs::remove_all(tmp);
      fs::copy(source.at(r.id), tmp, fs::copy_options::recursive);
      fs::remove_all(dst);
      fs::rename(tmp, dst);
    }
    WriteFileAtomically(out / "manifest.json",
                        batch::ToJson(manifest, batch::Shard{}).dump(2) + "\n");
    acc = batch::WriteSweepResults(out, manifest, batch::Shard{}, records);
  } catch (const std::exception& e) {
    std::cerr << me << "internal error: " << e.what() << "\n";
    return 3;
  }
  std::printf("merge %s: %zu folders, %s\n", manifest.sweep_name.c_str(), o.dirs.size(),
              batch::AccountingLine(acc).c_str());
  std::printf("results: %s, %s\n", (out / "results.csv").string().c_str(),
              (out / "points.csv").string().c_str());
  if (!acc.Balanced()) {
    std::cerr << me << "ACCOUNTING FAILED: " << batch::AccountingLine(acc) << "\n";
    return 3;
  }
  return acc.Abnormal() ? 1 : 0;
}

}  // namespace

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "combine the shard folders of one sweep");
  cmd->add_option("dirs", o->dirs, "shard folders (dwa3d-sim sweep --shard K/N --out DIR)")
      ->required();
  cmd->add_option("--out", o->out, "merged sweep folder")->required();
  cmd->callback([o, &exit_code] { exit_code = Merge(*o); });
}

}  // namespace dwa3d::sim::apps
