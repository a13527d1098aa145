// `float`: what GPU and game code does. Naive predicates, rounded constructions.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

struct FloatKernel : NaiveKernelBase<FloatKernel, float> {
  static constexpr PrecisionTag predicate_tag = PrecisionTag::inexact;
  static constexpr bool exact_constructions = false;
  std::string name() const { return "float"; }

  float number(double x, bool* inexact = nullptr) const { return round_to_float(x, inexact); }
  float number(const mpq_class& q, bool* inexact = nullptr) const { return round_to_float(q, inexact); }
  double to_double(float x) const { return x; }
  mpq_class to_rational(float x) const { return mpq_class(static_cast<double>(x)); }
  Sign sign_of(float v) const { return naive_sign(v); }
};

}  // namespace sightline
