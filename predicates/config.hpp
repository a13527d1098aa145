// Hardware and compiler assumptions that every error bound in predicates/ relies on.
#pragma once

#include <cfloat>
#include <limits>

// The filters' error bounds assume IEEE 754 binary64 arithmetic, round to nearest even,
// no contraction of a*b+c into an FMA behind our back, and no re-association.
// -ffast-math breaks all of that, so it is refused outright.
#if defined(__FAST_MATH__)
#error "sightline's predicates are not valid under -ffast-math (it reorders and contracts floating-point code)"
#endif

static_assert(std::numeric_limits<double>::is_iec559, "sightline needs IEEE 754 binary64 doubles");
static_assert(std::numeric_limits<float>::is_iec559, "sightline needs IEEE 754 binary32 floats");
static_assert(FLT_EVAL_METHOD == 0,
              "sightline needs float and double expressions evaluated in their own type (FLT_EVAL_METHOD == 0)");
