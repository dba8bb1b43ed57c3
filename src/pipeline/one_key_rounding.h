// Compressed output (OptimizeOptions::compress): a constant channel's one value
// rounded to a multiple of a power of two, so that its floats' low bytes are zero.
// The meshopt codec stores a byte that does not change from one value to the next in
// no bits: a rounded value costs about half the bytes of an exact one, and equal
// rounded values share one accessor. Lossy: the rounding moves the value by at most
// the limit it is given (path's error units).
#pragma once

#include "animopt/curve.h"

namespace animopt::pipeline {

// x rounded to the nearest multiple of 2^exponent (ties away from zero; zero is +0).
// Infinities and NaN come back as they are.
float roundToPowerOfTwo(float x, int exponent);

// The value of a one-key replacement of `input` (dimension floats, `value`), every
// component rounded to the nearest multiple of the largest power of two such that
// the value moves by at most `max_move` and every key of `input` stays within `limit`
// of it (path's error units, valueError): the value's own distance to the farthest key
// plus its move, which bounds the distance (the error is a metric). Writes the value
// into `out`; returns whether it changed (false: out = value). Linear in input's keys.
bool roundOneKeyValue(const Curve& input, const float* value, double limit, double max_move, float* out);

}  // namespace animopt::pipeline
