// An MPFR number with a mantissa of exactly N bits, chosen at run time (2 <= N <= 4096).
//
// Written by hand, thinly, over MPFR's C API because Boost 1.74's variable-precision
// mpfr_float sets its precision in decimal digits and cannot land on an exact bit count
// (docs/design.md, "Dependencies"); a precision sweep needs exactly N bits.
//
// Every operation rounds to nearest at the larger precision of its operands, so a value
// built from N-bit inputs stays N-bit: this models N-bit hardware. MPFR's exponent range
// is far wider than IEEE's, so this type never overflows where double would; the sweep
// measures mantissa precision alone.
#pragma once

#include <mpfr.h>

#include <algorithm>
#include <utility>

#include <gmpxx.h>

#include <sightline/predicates/sign.hpp>

namespace sightline {

class MpfrNumber {
 public:
  static constexpr int min_bits = 2;
  static constexpr int max_bits = 4096;

  explicit MpfrNumber(int bits) { mpfr_init2(v_, bits); mpfr_set_zero(v_, 1); }
  MpfrNumber(int bits, double x, bool* inexact = nullptr) {
    mpfr_init2(v_, bits);
    const int t = mpfr_set_d(v_, x, MPFR_RNDN);
    if (inexact) *inexact = (t != 0);
  }
  MpfrNumber(int bits, const mpq_class& q, bool* inexact = nullptr) {
    mpfr_init2(v_, bits);
    const int t = mpfr_set_q(v_, q.get_mpq_t(), MPFR_RNDN);
    if (inexact) *inexact = (t != 0);
  }
  MpfrNumber(const MpfrNumber& o) {
    mpfr_init2(v_, mpfr_get_prec(o.v_));
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  MpfrNumber(MpfrNumber&& o) noexcept {
    mpfr_init2(v_, MPFR_PREC_MIN);
    mpfr_swap(v_, o.v_);
  }
  MpfrNumber& operator=(const MpfrNumber& o) {
    if (this != &o) {
      mpfr_set_prec(v_, mpfr_get_prec(o.v_));
      mpfr_set(v_, o.v_, MPFR_RNDN);
    }
    return *this;
  }
  MpfrNumber& operator=(MpfrNumber&& o) noexcept {
    mpfr_swap(v_, o.v_);
    return *this;
  }
  ~MpfrNumber() { mpfr_clear(v_); }

  int bits() const { return static_cast<int>(mpfr_get_prec(v_)); }
  double to_double() const { return mpfr_get_d(v_, MPFR_RNDN); }
  mpq_class to_rational() const {
    mpq_class q;
    if (mpfr_number_p(v_)) mpfr_get_q(q.get_mpq_t(), v_);
    return q;
  }
  bool is_nan() const { return mpfr_nan_p(v_) != 0; }
  Sign sign() const {
    const int s = mpfr_sgn(v_);
    return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero);
  }
  mpfr_srcptr get() const { return v_; }

  friend MpfrNumber operator+(const MpfrNumber& a, const MpfrNumber& b) { return apply(mpfr_add, a, b); }
  friend MpfrNumber operator-(const MpfrNumber& a, const MpfrNumber& b) { return apply(mpfr_sub, a, b); }
  friend MpfrNumber operator*(const MpfrNumber& a, const MpfrNumber& b) { return apply(mpfr_mul, a, b); }
  friend MpfrNumber operator/(const MpfrNumber& a, const MpfrNumber& b) { return apply(mpfr_div, a, b); }
  friend MpfrNumber operator-(const MpfrNumber& a) {
    MpfrNumber r(a.bits());
    mpfr_neg(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  friend bool operator<(const MpfrNumber& a, const MpfrNumber& b) { return mpfr_less_p(a.v_, b.v_) != 0; }
  friend bool operator==(const MpfrNumber& a, const MpfrNumber& b) { return mpfr_equal_p(a.v_, b.v_) != 0; }

 private:
  template <class Op>
  static MpfrNumber apply(Op op, const MpfrNumber& a, const MpfrNumber& b) {
    MpfrNumber r(std::max(a.bits(), b.bits()));
    op(r.v_, a.v_, b.v_, MPFR_RNDN);
    return r;
  }
  mpfr_t v_;
};

}  // namespace sightline
