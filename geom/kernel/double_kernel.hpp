// `double`: what most modelling code does. Naive predicates, rounded constructions.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

struct DoubleKernel : NaiveKernelBase<DoubleKernel, double> {
  static constexpr PrecisionTag predicate_tag = PrecisionTag::inexact;
  static constexpr bool exact_constructions = false;
  std::string name() const { return "double"; }

  double number(double x, bool* inexact = nullptr) const {
    require_finite(x);
    if (inexact) *inexact = false;
    return x;
  }
  double number(const mpq_class& q, bool* inexact = nullptr) const { return round_to_double(q, inexact); }
  double to_double(double x) const { return x; }
  mpq_class to_rational(double x) const { return mpq_class(x); }
  Sign sign_of(double v) const { return naive_sign(v); }
};

}  // namespace sightline
