// Correctly rounded conversion of exact input numbers to float and double.
//
// All kernels receive the same input coordinates; converting them to a kernel's number
// type rounds to nearest (ties to even), including in the subnormal range, and says when
// that was inexact. MPFR does the rounding: with the exponent range of the target format
// and mpfr_subnormalize it emulates IEEE binary32/binary64 exactly (MPFR manual, 5.13).
#pragma once

#include <mpfr.h>

#include <cmath>
#include <string>

#include <gmpxx.h>

#include <sightline/predicates/error.hpp>

namespace sightline {

namespace detail {

// Rounds q to a precision-`bits` binary format with the given exponent range.
inline double round_rational(const mpq_class& q, int bits, mpfr_exp_t emin, mpfr_exp_t emax, bool* inexact,
                             const char* format) {
  const mpfr_exp_t old_emin = mpfr_get_emin(), old_emax = mpfr_get_emax();
  mpfr_set_emin(emin);
  mpfr_set_emax(emax);
  mpfr_t t;
  mpfr_init2(t, bits);
  int ternary = mpfr_set_q(t, q.get_mpq_t(), MPFR_RNDN);
  ternary = mpfr_check_range(t, ternary, MPFR_RNDN);
  ternary = mpfr_subnormalize(t, ternary, MPFR_RNDN);
  const bool overflow = mpfr_inf_p(t) != 0;
  const double d = mpfr_get_d(t, MPFR_RNDN);  // exact: t already fits the target format
  mpfr_clear(t);
  mpfr_set_emin(old_emin);
  mpfr_set_emax(old_emax);
  if (overflow)
    throw Error(ErrorCode::out_of_range, "coordinate " + q.get_str() + " overflows the " + format + " range");
  if (inexact) *inexact = (ternary != 0);
  return d;
}

}  // namespace detail

// The throws are out of line and cold, so that the checks inline into hot loops (kernels
// convert constants such as 1.0 with number() inside ray tests).
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_non_finite_coordinate(double x) {
  throw Error(ErrorCode::non_finite, "non-finite coordinate " + std::to_string(x));
}
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_float_overflow(double x) {
  throw Error(ErrorCode::out_of_range, "coordinate " + std::to_string(x) + " overflows the float range");
}

// A constructed number as an exact rational. An overflowed (inf) or NaN construction has
// none: GMP would abort (SIGFPE) on it, so it is a typed error instead.
inline mpq_class finite_to_rational(double x) {
  if (!std::isfinite(x)) [[unlikely]]
    throw Error(ErrorCode::non_finite_result, "a constructed number is not finite (" + std::to_string(x) + ")");
  return mpq_class(x);
}

inline void require_finite(double x) {
  if (!std::isfinite(x)) [[unlikely]]
    throw_non_finite_coordinate(x);
}

inline double round_to_double(const mpq_class& q, bool* inexact = nullptr) {
  return detail::round_rational(q, 53, -1073, 1024, inexact, "double");
}

inline float round_to_float(const mpq_class& q, bool* inexact = nullptr) {
  return static_cast<float>(detail::round_rational(q, 24, -148, 128, inexact, "float"));
}

inline float round_to_float(double x, bool* inexact = nullptr) {
  require_finite(x);
  const float f = static_cast<float>(x);  // IEEE conversion: round to nearest even
  if (std::isinf(f)) [[unlikely]]
    throw_float_overflow(x);
  if (inexact) *inexact = (static_cast<double>(f) != x);
  return f;
}

}  // namespace sightline
