// Size against error: optimize at a range of world-space bounds (animopt sweep).
//
// The source paper's Figure 2 (Lim & Thalmann 2001): data size against error
// tolerance. Each row is what `animopt optimize --max-error B%` writes for one bound B
// (the same options otherwise): its animation bytes, file bytes and keys against the
// input's, and the world error it reaches.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/status.h"

namespace animopt {

struct SweepOptions {
  // Bounds in % of the reference size, log-spaced from `from` to `to` (both
  // included; steps >= 2, or 1: `from` alone). 0 < from <= to.
  double from_percent = 0.001;
  double to_percent = 2.0;
  int steps = 12;
  // Everything but max_error (set per row); world_bound is forced on.
  OptimizeOptions optimize;
};

struct SweepRow {
  double tolerance_percent = 0.0;  // the bound asked, % of the reference size
  uint64_t keys = 0;
  uint64_t animation_bytes = 0;    // with optimize.compress: the animation views as stored
  uint64_t file_bytes = 0;
  double max_error = 0.0;          // reached, % of the reference size (worst animation)
  bool kept_input = false;         // nothing was smaller: the input as it was
  // The bound this row's output was made at, % of the reference size: tolerance_percent,
  // or a tighter row's where optimize at tolerance_percent alone takes more animation
  // bytes. `animopt optimize --max-error <plan_percent>%` writes exactly this row.
  double plan_percent = 0.0;
  uint64_t own_animation_bytes = 0;  // what optimize writes at tolerance_percent alone
};

struct SweepReport {
  std::string input;
  double reference_size = 1.0;
  std::string reference_basis;
  uint64_t keys_before = 0;
  uint64_t animation_bytes_before = 0;
  uint64_t file_bytes_before = 0;
  double default_percent = 0.1;    // optimize's default bound, marked on the plot
  std::vector<SweepRow> rows;      // by increasing tolerance
  // Points of other tools, drawn on the plot where given: tool, bound reached
  // (% of the reference size), animation bytes.
  struct Peer {
    std::string tool;
    double max_error = 0.0;
    uint64_t animation_bytes = 0;
    // animopt optimize at exactly the peer's error (where measured), as a sweep row
    // at that bound: the smaller of that and the sweep's rows at bounds at most the
    // peer's error (plan_percent says which). The peer's point lies on or above
    // animopt's curve where animopt.animation_bytes <= animation_bytes.
    bool animopt_measured = false;
    SweepRow animopt;
  };
  std::vector<Peer> peers;
};

// The bounds a sweep runs at (see SweepOptions).
ANIMOPT_API std::vector<double> sweepBounds(const SweepOptions& options);

// Optimizes doc at every bound (in memory; nothing is written), each output sized as
// it would be written under the input's name and format; then each row takes a
// tighter row's output where that has fewer animation bytes (lowestEnvelope). kUsage
// for bad options.
ANIMOPT_API Result<SweepReport> sweepDocument(const gltf::Document& doc, const SweepOptions& options);

// Rows by increasing tolerance, each as optimize wrote it at its own bound
// (plan_percent == tolerance_percent): each row becomes the row of fewest animation
// bytes among itself and the tighter ones (its own on ties), keeping its
// tolerance_percent and own_animation_bytes. Afterwards animation_bytes never rises.
ANIMOPT_API void lowestEnvelope(std::vector<SweepRow>* rows);

// One row: what `animopt optimize` writes of doc with `optimize` (world bound forced
// on) at `bound` (% of the reference size, or model units), sized as sweepDocument
// sizes its rows (plan_percent: the bound itself).
ANIMOPT_API Result<SweepRow> sweepRow(const gltf::Document& doc, const OptimizeOptions& optimize, Tolerance bound);

// sweep --peers: gltfpack and gltf-transform resample, where they are on PATH, run on
// `input` (the file doc was loaded from) at their defaults; each output, read with
// `load`, is compared with doc (CompareOptions' defaults) and becomes a point of
// report->peers (its world error and animation bytes). Where `options` is given,
// animopt is also run at exactly each peer's error (in model units; an error of 0 as
// 1e-9 of the reference size) with options.optimize, and that point recorded
// (Peer::animopt_bytes). Returns warnings: no tool on PATH, or a tool that failed
// (left out).
ANIMOPT_API std::vector<std::string> addSweepPeers(const gltf::Document& doc, const std::string& input,
                                                   const gltf::LoadOptions& load, SweepReport* report,
                                                   const SweepOptions* options = nullptr);

// A table, one row a bound; JSON (schema animopt-sweep, version 1: {"rows": [{tolerance,
// keys, animation_bytes, file_bytes, max_error, kept_input, plan_bound,
// own_animation_bytes}, ...]} with tolerance, max_error and plan_bound in % of the
// reference size); CSV with a header line; a self-contained SVG plot of
// animation bytes (% of the input's) against the bound (log axis), the default
// bound marked, peers as labelled points. Deterministic.
ANIMOPT_API std::string sweepText(const SweepReport& report);
ANIMOPT_API std::string sweepJson(const SweepReport& report);
ANIMOPT_API std::string sweepCsv(const SweepReport& report);
ANIMOPT_API std::string sweepSvg(const SweepReport& report);

}  // namespace animopt
