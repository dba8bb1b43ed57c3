// Probe (compiled as the core layer, tests/layers): the core's own public and private
// headers. It must compile, so that the failing probes fail for their include alone.
#include "animopt/curve.h"
#include "animopt/error.h"
#include "animopt/parallel.h"
#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "animopt/simplify.h"
#include "animopt/split.h"
#include "animopt/status.h"
#include "animopt/version.h"
#include "animopt/world.h"
#include "core/curve_math.h"
#include "core/fast_math.h"

double layersProbeCore() { return animopt::detail::kPi + animopt::kCubicSubsamples; }
