// Forwards to the public animopt/parallel.h, for src/pipeline/optimize.cpp until its
// split (issue 21) includes that instead; then this file goes.
#pragma once

#include "animopt/parallel.h"
