// Views of a run and of a document: the report page (optimize --html) and the
// inspect listing (animopt inspect).
#pragma once

#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/report.h"

namespace animopt {

// The report page (optimize --html): one self-contained HTML file (inline CSS and
// SVG; no scripts, no network): the sizes before and after, split; keys, channels,
// the bound asked and reached, options and run time; a table per animation; the
// world error over time per animation (world-bound mode) with the worst node named;
// per channel, worst first (at most 120), the original curve against the one `edits`
// make (as stored), kept keys as dots and removed keys as ticks, the tolerance band,
// and the error at each original key. The same inputs give the same page but for the
// run time (the element with id "run-time"). `edits`: what was written (none where
// the output is the input as it was).
ANIMOPT_API std::string reportHtml(const gltf::Document& doc, const std::vector<gltf::SamplerEdit>& edits,
                                   const OptimizeReport& report);

// `animopt inspect`: text, or JSON.
ANIMOPT_API std::string inspectText(const gltf::Document& doc);
ANIMOPT_API std::string inspectJson(const gltf::Document& doc);

}  // namespace animopt
