// Exact floating-point expansion arithmetic on the stack (Shewchuk 1997, "Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", sections 2.3-2.8).
//
// An Expansion<N> is an exact sum of at most N doubles, stored in increasing order of
// magnitude, nonoverlapping, zeros removed. Its sign is the sign of its largest component.
// The capacity grows with the expression at compile time (a sum of Expansion<N> and
// Expansion<M> is an Expansion<N+M>, a product an Expansion<2NM>), so a polynomial
// predicate written once over a generic number type evaluates exactly with no heap
// allocation at all. This is written by hand because no Debian-packaged library offers
// allocation-free exact sums of doubles (Boost and GMP types allocate).
//
// Precision: Exact, provided no operation overflows and no product underflows (the error
// term of a product must be representable). Callers check that certified range first;
// see `expansion_range_ok` in filtered.hpp.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include <sightline/predicates/config.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline::expansion {

// x + y == a + b exactly, x = fl(a + b) (Knuth's TwoSum; no precondition on magnitudes).
inline void two_sum(double a, double b, double& x, double& y) noexcept {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// x + y == a - b exactly, x = fl(a - b).
inline void two_diff(double a, double b, double& x, double& y) noexcept {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

// x + y == a * b exactly, x = fl(a * b); exact when the product does not underflow.
// With a hardware FMA the error term is one instruction. Without one (the x86-64 baseline),
// std::fma is a slow software routine, so Dekker's product with Veltkamp's split is used:
// exact as long as |a|, |b| < 2^995 (the split must not overflow), which the expansion
// path's certified range guarantees.
#if defined(__FMA__) || defined(__aarch64__)
inline void two_product(double a, double b, double& x, double& y) noexcept {
  x = a * b;
  y = std::fma(a, b, -x);
}
#else
inline void split(double a, double& hi, double& lo) noexcept {
  const double c = 134217729.0 * a;  // 2^27 + 1
  const double abig = c - a;
  hi = c - abig;
  lo = a - hi;
}
inline void two_product(double a, double b, double& x, double& y) noexcept {
  x = a * b;
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  const double err1 = x - ahi * bhi;
  const double err2 = err1 - alo * bhi;
  const double err3 = err2 - ahi * blo;
  y = alo * blo - err3;
}
#endif

// Product policies, so that hot exact paths can be compiled for a hardware FMA chosen at
// run time (see filtered.hpp) while the portable build uses the product above.
struct PortableProduct {
  [[gnu::always_inline]] static inline void apply(double a, double b, double& x, double& y) noexcept { two_product(a, b, x, y); }
};

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__FMA__)
#define SIGHTLINE_RUNTIME_FMA 1
// Only for code compiled with __attribute__((target("fma"))) (it inlines there into one
// vfmadd); anywhere else __builtin_fma is the slow library routine.
struct HardwareFmaProduct {
  [[gnu::always_inline]] static inline void apply(double a, double b, double& x, double& y) noexcept {
    x = a * b;
    y = __builtin_fma(a, b, -x);
  }
};
inline bool cpu_has_fma() noexcept {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("fma") != 0;
  }();
  return has;
}
#endif

template <std::size_t N>
struct Expansion {
  static_assert(N >= 1);
  std::array<double, N> c;  // increasing magnitude, nonoverlapping, no zeros; only c[0..n) is ever read
  std::size_t n = 0;          // number of components in use; 0 means the value zero

  Expansion() = default;
  // Only a single double converts implicitly; larger ones are built by arithmetic.
  explicit Expansion(double x) noexcept
    requires(N == 1)
  {
    if (x != 0.0) {
      c[0] = x;
      n = 1;
    }
  }

  Sign sign() const noexcept {
    if (n == 0) return Sign::zero;
    return c[n - 1] > 0.0 ? Sign::positive : Sign::negative;
  }

  void push(double x) noexcept {
    if (x != 0.0) c[n++] = x;
  }
};

// h = e + f, by merging the components in order of magnitude and summing with TwoSum
// (Shewchuk's FAST-EXPANSION-SUM with zero elimination, Theorem 13; valid under
// round-to-nearest-even). Bounds are checked on every read, unlike the original listing.
template <std::size_t N, std::size_t M>
Expansion<N + M> operator+(const Expansion<N>& e, const Expansion<M>& f) noexcept {
  Expansion<N + M> h;
  if (e.n == 0) {
    for (std::size_t i = 0; i < f.n; ++i) h.c[i] = f.c[i];
    h.n = f.n;
    return h;
  }
  if (f.n == 0) {
    for (std::size_t i = 0; i < e.n; ++i) h.c[i] = e.c[i];
    h.n = e.n;
    return h;
  }
  std::size_t ei = 0, fi = 0;
  auto next = [&]() noexcept {
    // Take whichever remaining component is smaller in magnitude.
    if (fi >= f.n || (ei < e.n && std::fabs(e.c[ei]) <= std::fabs(f.c[fi]))) return e.c[ei++];
    return f.c[fi++];
  };
  double q = next();
  const std::size_t total = e.n + f.n;
  for (std::size_t k = 1; k < total; ++k) {
    double qnew, hh;
    two_sum(q, next(), qnew, hh);
    h.push(hh);
    q = qnew;
  }
  if (q != 0.0 || h.n == 0) h.c[h.n++] = q;
  if (h.n == 1 && h.c[0] == 0.0) h.n = 0;
  return h;
}

template <std::size_t N>
Expansion<N> operator-(const Expansion<N>& e) noexcept {
  Expansion<N> r = e;
  for (std::size_t i = 0; i < r.n; ++i) r.c[i] = -r.c[i];
  return r;
}

template <std::size_t N, std::size_t M>
Expansion<N + M> operator-(const Expansion<N>& e, const Expansion<M>& f) noexcept {
  return e + (-f);
}

// h = e * b (Shewchuk's SCALE-EXPANSION with zero elimination, Theorem 19).
template <std::size_t N, class Product = PortableProduct>
[[gnu::always_inline]] inline Expansion<2 * N> scale(const Expansion<N>& e, double b) noexcept {
  Expansion<2 * N> h;
  if (e.n == 0 || b == 0.0) return h;
  double q, hh;
  Product::apply(e.c[0], b, q, hh);
  h.push(hh);
  for (std::size_t i = 1; i < e.n; ++i) {
    double p1, p0, sum;
    Product::apply(e.c[i], b, p1, p0);
    two_sum(q, p0, sum, hh);
    h.push(hh);
    two_sum(p1, sum, q, hh);  // |p1| >= |sum| so Fast-Two-Sum would do; Two-Sum is always safe
    h.push(hh);
  }
  if (q != 0.0 || h.n == 0) h.c[h.n++] = q;
  if (h.n == 1 && h.c[0] == 0.0) h.n = 0;
  return h;
}

// e * f as the sum of e scaled by each component of f.
template <std::size_t N, std::size_t M>
Expansion<2 * N * M> operator*(const Expansion<N>& e, const Expansion<M>& f) noexcept {
  Expansion<2 * N * M> acc;
  for (std::size_t j = 0; j < f.n; ++j) {
    const Expansion<2 * N> part = scale(e, f.c[j]);
    // Accumulate into the fixed-capacity result; the true size never exceeds 2NM.
    Expansion<2 * N * M + 2 * N> sum = acc + part;
    for (std::size_t i = 0; i < sum.n; ++i) acc.c[i] = sum.c[i];
    acc.n = sum.n;
  }
  return acc;
}

inline Sign sign_of(const auto& e) noexcept { return e.sign(); }

}  // namespace sightline::expansion
