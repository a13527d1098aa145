// `mpfr:N`: every operation rounded to nearest at N mantissa bits (2 <= N <= 4096), for
// precision sweeps (11 ~ half, 24 ~ float, 53 ~ double, 113 ~ quad). Naive predicates.
// Inputs are rounded to N bits too, so below 24 bits even float-grid inputs move.
#pragma once

#include <string>

#include <gmpxx.h>

#include <sightline/geom/kernel/naive.hpp>
#include <sightline/predicates/mpfr_number.hpp>
#include <sightline/predicates/rounding.hpp>

namespace sightline {

class MpfrKernel : public NaiveKernelBase<MpfrKernel, MpfrNumber> {
 public:
  static constexpr PrecisionTag predicate_tag = PrecisionTag::inexact;
  static constexpr bool exact_constructions = false;

  explicit MpfrKernel(int bits = 53) : bits_(bits) {
    if (bits < MpfrNumber::min_bits || bits > MpfrNumber::max_bits)
      throw Error(ErrorCode::bad_argument, "mpfr:" + std::to_string(bits) + ": the mantissa must have between " +
                                               std::to_string(MpfrNumber::min_bits) + " and " +
                                               std::to_string(MpfrNumber::max_bits) + " bits");
  }
  int bits() const { return bits_; }
  std::string name() const { return "mpfr:" + std::to_string(bits_); }

  MpfrNumber number(double x, bool* inexact = nullptr) const {
    require_finite(x);
    return MpfrNumber(bits_, x, inexact);
  }
  MpfrNumber number(const mpq_class& q, bool* inexact = nullptr) const { return MpfrNumber(bits_, q, inexact); }
  // 2^-N: N-bit mantissas rounded to nearest (exact in N bits; MPFR's exponent range holds it).
  MpfrNumber unit_roundoff() const {
    mpz_class den;
    mpz_ui_pow_ui(den.get_mpz_t(), 2, static_cast<unsigned long>(bits_));
    return MpfrNumber(bits_, mpq_class(mpz_class(1), den));
  }
  double to_double(const MpfrNumber& x) const { return x.to_double(); }
  mpq_class to_rational(const MpfrNumber& x) const { return x.to_rational(); }
  // det2_sign — Exact in every kernel: the sign of ax by - ay bx for four constructed numbers
  // taken as stored; positive when b lies counter-clockwise of a, zero when parallel.
  //   Tag: Exact: the N-bit operands are converted to rationals exactly and the
  //   determinant is evaluated in GMP. Range: finite values (a NaN or an infinity, such as
  //   a quotient by zero, throws non_finite_result, as in every kernel).
  Sign det2_sign(const MpfrNumber& ax, const MpfrNumber& ay, const MpfrNumber& bx, const MpfrNumber& by) const {
    for (const MpfrNumber* v : {&ax, &ay, &bx, &by})
      if (!mpfr_number_p(v->get()))
        throw Error(ErrorCode::non_finite_result, "det2_sign: a constructed number is not finite (a construction overflowed)");
    const mpq_class d = poly::det2(ax.to_rational(), ay.to_rational(), bx.to_rational(), by.to_rational());
    return sgn(d) > 0 ? Sign::positive : (sgn(d) < 0 ? Sign::negative : Sign::zero);
  }
  Sign sign_of(const MpfrNumber& v) const {
    if (v.is_nan()) throw Error(ErrorCode::non_finite_result, "the evaluation produced NaN");
    return v.sign();
  }

 private:
  int bits_;
};

}  // namespace sightline
