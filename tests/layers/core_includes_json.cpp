// Probe (compiled as the core layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include <nlohmann/json.hpp>

int layersProbe() { return 0; }
