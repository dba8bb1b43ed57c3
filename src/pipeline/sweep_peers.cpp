// sweep --peers: other tools (gltfpack, gltf-transform resample) run on the input at
// their defaults, each output measured as animopt compare measures it.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "animopt/compare.h"
#include "animopt/run.h"
#include "animopt/sweep.h"

extern "C" char** environ;

namespace animopt {
namespace {

// Runs argv[0] (searched on PATH) with its output discarded; true when it exits 0.
bool runQuietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// True when `tool` is an executable file on PATH.
bool onPath(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = (end > start ? dirs.substr(start, end - start) : std::string(".")) + "/" + tool;
    if (access(candidate.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

std::vector<std::string> addSweepPeers(const gltf::Document& doc, const std::string& input,
                                       const gltf::LoadOptions& load, SweepReport* report,
                                       const SweepOptions* options) {
  struct Peer {
    std::string label;
    std::vector<std::string> args;  // OUT stands for the output path
  };
  std::vector<Peer> peers;
  if (onPath("gltfpack")) peers.push_back({"gltfpack", {"gltfpack", "-i", input, "-o", "OUT"}});
  if (onPath("gltf-transform")) peers.push_back({"gltf-transform resample", {"gltf-transform", "resample", input, "OUT"}});
  if (peers.empty()) return {"neither gltfpack nor gltf-transform is on PATH"};
  char folder[] = "/tmp/animopt-peers.XXXXXX";
  if (mkdtemp(folder) == nullptr) return {"cannot create a temporary folder"};
  std::vector<std::string> warnings;
  for (Peer& peer : peers) {
    const std::string output = std::string(folder) + "/peer.glb";
    for (std::string& a : peer.args)
      if (a == "OUT") a = output;
    std::remove(output.c_str());
    Result<gltf::Document> written =
        runQuietly(peer.args) ? loadDocument(output, load) : Result<gltf::Document>(invalidInput("the tool failed"));
    if (!written.ok()) {
      warnings.push_back(peer.label + ": " + written.status().message());
      continue;
    }
    const CompareReport compared = compareDocuments(doc, written.value(), CompareOptions());
    double worst = 0;
    for (const CompareAnimation& a : compared.animations) worst = std::max(worst, a.world.max_error);
    SweepReport::Peer point;
    point.tool = peer.label;
    point.max_error = 100.0 * worst / std::max(compared.reference_size, 1e-300);
    point.animation_bytes = written->animationBytes();
    std::remove(output.c_str());
    if (options != nullptr) {
      Result<SweepRow> row = sweepRow(doc, options->optimize, Tolerance{worst > 0 ? worst : 1e-9 * doc.referenceSize(), false});
      if (row.ok()) {
        point.animopt_measured = true;
        point.animopt = row.value();
        // On the curve as the sweep draws it: the sweep's rows within the peer's error and
        // this point, through the same envelope (a tighter output with fewer bytes wins).
        std::vector<SweepRow> within;
        for (const SweepRow& r : report->rows)
          if (r.tolerance_percent <= point.animopt.tolerance_percent) within.push_back(r);
        within.push_back(point.animopt);
        lowestEnvelope(&within);
        point.animopt = within.back();
      } else {
        warnings.push_back(peer.label + ": animopt at its error: " + row.status().message());
      }
    }
    report->peers.push_back(point);
  }
  rmdir(folder);
  return warnings;
}

}  // namespace animopt
