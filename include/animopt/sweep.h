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
    // at that bound. The peer's point lies on or above animopt's curve where
    // animopt.animation_bytes <= animation_bytes.
    bool animopt_measured = false;
    SweepRow animopt;
  };
  std::vector<Peer> peers;
};

// The bounds a sweep runs at (see SweepOptions).
ANIMOPT_API std::vector<double> sweepBounds(const SweepOptions& options);

// Optimizes doc at every bound (in memory; nothing is written), each output sized as
// it would be written under the input's name and format. kUsage for bad options.
ANIMOPT_API Result<SweepReport> sweepDocument(const gltf::Document& doc, const SweepOptions& options);

// One row: what `animopt optimize` writes of doc with `optimize` (world bound forced
// on) at `bound` (% of the reference size, or model units), sized as sweepDocument
// sizes its rows.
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
// keys, animation_bytes, file_bytes, max_error}, ...]} with tolerance and max_error in
// % of the reference size); CSV with a header line; a self-contained SVG plot of
// animation bytes (% of the input's) against the bound (log axis), the default
// bound marked, peers as labelled points. Deterministic.
ANIMOPT_API std::string sweepText(const SweepReport& report);
ANIMOPT_API std::string sweepJson(const SweepReport& report);
ANIMOPT_API std::string sweepCsv(const SweepReport& report);
ANIMOPT_API std::string sweepSvg(const SweepReport& report);

}  // namespace animopt
