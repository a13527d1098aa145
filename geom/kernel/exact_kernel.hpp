// `exact`: GMP rationals. Exact predicates and exact constructions: the oracle.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

struct ExactKernel : NaiveKernelBase<ExactKernel, mpq_class> {
  static constexpr PrecisionTag predicate_tag = PrecisionTag::exact;
  static constexpr bool exact_constructions = true;
  std::string name() const { return "exact"; }

  mpq_class number(double x, bool* inexact = nullptr) const {
    require_finite(x);
    if (inexact) *inexact = false;
    return mpq_class(x);
  }
  mpq_class number(const mpq_class& q, bool* inexact = nullptr) const {
    if (inexact) *inexact = false;
    return q;
  }
  mpq_class unit_roundoff() const { return mpq_class(0); }  // exact constructions
  double to_double(const mpq_class& x) const { return round_to_double(x); }
  mpq_class to_rational(const mpq_class& x) const { return x; }
  // det2_sign — Exact in every kernel: the sign of ax by - ay bx for four constructed numbers
  // taken as stored; positive when b lies counter-clockwise of a, zero when parallel.
  //   Tag: Exact (GMP rationals). Range: every rational.
  Sign det2_sign(const mpq_class& ax, const mpq_class& ay, const mpq_class& bx, const mpq_class& by) const {
    return sign_of(poly::det2(ax, ay, bx, by));
  }
  Sign sign_of(const mpq_class& v) const {
    const int s = sgn(v);
    return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero);
  }
};

}  // namespace sightline
