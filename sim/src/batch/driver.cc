#include "dwa3d/sim/batch/driver.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "dwa3d/sim/atomic_file.h"
#include "dwa3d/sim/batch/child_process.h"

namespace dwa3d::sim::batch {
namespace {

namespace fs = std::filesystem;

void Count(Accounting* a, RunStatus s) {
  switch (s) {
    case RunStatus::kPass:
      ++a->pass;
      break;
    case RunStatus::kFail:
      ++a->fail;
      break;
    case RunStatus::kCrash:
      ++a->crash;
      break;
    case RunStatus::kTimeout:
      ++a->timeout;
      break;
    case RunStatus::kError:
      ++a->error;
      break;
  }
}

nlohmann::json ReadSummary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

// The folder's lock, released (closed) when the driver returns.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& out) {
    fd_ = ::open((out / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      throw DriverRefusal(out.string() + ": another sweep driver is using this folder");
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

// Writes the manifest, or checks (on resume) that the folder's is the same plan and shard.
void PlanFolder(const Manifest& manifest, const DriverOptions& o) {
  const fs::path manifest_file = o.out / "manifest.json";
  const std::string shard_text =
      std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count);
  if (!fs::exists(manifest_file)) {
    try {
      WriteFileAtomically(manifest_file, ToJson(manifest, o.shard).dump(2) + "\n");
    } catch (const std::exception& e) {  // a folder it cannot write
      throw DriverRefusal(e.what());
    }
    return;
  }
  if (!o.resume) {
    throw DriverRefusal(o.out.string() +
                        " already holds a sweep: --resume finishes it, or choose another --out");
  }
  Shard old_shard;
  Manifest old;
  try {
    old = LoadManifest(manifest_file, &old_shard);
  } catch (const SweepError& e) {
    throw DriverRefusal(e.what());
  }
  std::string why;
  if (!SamePlan(old, manifest, &why)) {
    throw DriverRefusal("cannot resume " + manifest_file.string() + ": " + why +
                        "; choose another --out");
  }
  if (old_shard.index != o.shard.index || old_shard.count != o.shard.count) {
    throw DriverRefusal("cannot resume " + manifest_file.string() + ": it is shard " +
                        std::to_string(old_shard.index) + "/" + std::to_string(old_shard.count) +
                        ", not " + shard_text);
  }
}

struct Active {
  const PlannedRun* run;
  std::unique_ptr<Child> child;
};

}  // namespace

void DriverOptions::Validate() const {
  if (jobs < 1) throw DriverRefusal("jobs: must be at least 1, not " + std::to_string(jobs));
  std::error_code ec;
  if (!fs::is_regular_file(program, ec) || ::access(program.c_str(), X_OK) != 0) {
    throw DriverRefusal("program " + program.string() + ": not an executable file");
  }
}

DriverResult RunSweep(const SweepFile& sweep, const Manifest& manifest, const DriverOptions& o,
                      DriverListener* listener) {
  o.Validate();
  DriverListener quiet;
  DriverListener& tell = listener ? *listener : quiet;
  std::error_code ec;
  fs::create_directories(o.out / "runs", ec);
  if (ec) throw DriverRefusal(o.out.string() + ": cannot create the folder");
  const FolderLock lock(o.out);
  PlanFolder(manifest, o);

  std::vector<const PlannedRun*> pending;
  std::map<std::string, RunRecord> records;
  DriverResult result;
  Accounting& acc = result.accounting;
  for (const PlannedRun& r : manifest.runs) {
    if (!o.shard.Contains(r)) continue;
    ++acc.planned;
    if (auto rec = ReadRecord(o.out / RunFolder(r) / "result.json", r)) {
      Count(&acc, rec->status);
      records.emplace(r.id, std::move(*rec));
    } else {
      pending.push_back(&r);
    }
  }
  tell.Planned(manifest, acc, pending);
  if (o.plan_only) return result;

  std::vector<Active> active;
  std::size_t next = 0;
  // Records a run that ended (or could not start) in its result.json.
  auto finish = [&](const PlannedRun& run, const ChildOutcome& outcome) {
    const fs::path dir = o.out / RunFolder(run);
    RunRecord rec = Classify(run, outcome, ReadSummary(dir / "summary.json"));
    WriteFileAtomically(dir / "result.json", ToJson(rec, run).dump(2) + "\n");
    Count(&acc, rec.status);
    tell.Ended(run, rec, acc);
    records.emplace(run.id, std::move(rec));
  };
  while (next < pending.size() || !active.empty()) {
    bool ended = false;
    while (static_cast<int>(active.size()) < o.jobs && next < pending.size()) {
      const PlannedRun& run = *pending[next++];
      ++result.ran;
      const fs::path dir = o.out / RunFolder(run);
      fs::remove_all(dir);  // what a killed attempt left
      fs::create_directories(dir);
      const fs::path scenario = dir / "scenario.yaml";
      try {
        WriteFileAtomically(scenario, world::EffectiveScenarioYaml(ResolveScenario(sweep, run)));
      } catch (const world::ScenarioError& e) {  // e.g. the file changed since planning
        ChildOutcome none;
        none.error = e.what();
        finish(run, none);
        ended = true;
        continue;
      }
      ChildSpec spec;
      spec.program = o.program;
      spec.args = {o.argv0, "run", scenario.string(), "--out", dir.string()};
      spec.stdout_file = dir / "run.log";
      spec.stderr_file = dir / "stderr.log";
      spec.timeout_s = manifest.timeout_s;
      active.push_back({&run, std::make_unique<Child>(spec)});
    }
    for (auto it = active.begin(); it != active.end();) {
      if (!it->child->Poll()) {
        ++it;
        continue;
      }
      finish(*it->run, it->child->outcome());
      it = active.erase(it);
      ended = true;
    }
    tell.Waiting(acc);
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  acc = WriteSweepResults(o.out, manifest, o.shard, records);
  return result;
}

}  // namespace dwa3d::sim::batch
