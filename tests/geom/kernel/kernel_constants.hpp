// Checks of a kernel's constants k.zero(), k.one() and k.unit_roundoff() against
// independent references: the rational values 0 and 1, and the unit roundoff found by
// halving (the largest power of two u with fl(1 + u) == 1 in the kernel's own arithmetic,
// none for exact constructions). Shared by kernel_laws_test.cpp and cgal_kernel_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <optional>

#include <gmpxx.h>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/predicates/sign.hpp>

namespace sltest {

// The unit roundoff by halving from 1 (at most `steps` halvings), or nothing when 1 + u
// stays distinct from 1 throughout (exact constructions).
template <sightline::Kernel K>
std::optional<mpq_class> halved_unit_roundoff(const K& k, int steps = 5000) {
  using FT = typename K::FT;
  const FT one = k.number(1.0), half = k.number(0.5);
  FT u = one;
  for (int i = 0; i < steps; ++i) {
    const FT next = FT(u * half);
    if (k.to_rational(FT(one + next)) == 1) return k.to_rational(next);
    u = next;
  }
  return std::nullopt;
}

template <sightline::Kernel K>
void expect_kernel_constants(const K& k, int steps = 5000) {
  using FT = typename K::FT;
  SCOPED_TRACE(k.name());
  const FT zero = k.zero(), one = k.one(), u = k.unit_roundoff();
  EXPECT_EQ(k.to_rational(zero), 0);
  EXPECT_EQ(k.to_rational(one), 1);
  EXPECT_EQ(k.sign(zero), sightline::Sign::zero);
  EXPECT_EQ(k.sign(one), sightline::Sign::positive);
  // Identities in the kernel's arithmetic, on a value that is not a power of two.
  const FT x = k.number(0.8125);
  EXPECT_EQ(k.to_rational(FT(x + zero)), k.to_rational(x));
  EXPECT_EQ(k.to_rational(FT(x * one)), k.to_rational(x));
  const std::optional<mpq_class> reference = halved_unit_roundoff(k, steps);
  if (K::exact_constructions) {
    EXPECT_FALSE(reference.has_value());
    EXPECT_EQ(k.to_rational(u), 0);
  } else {
    ASSERT_TRUE(reference.has_value());
    EXPECT_EQ(k.to_rational(u), *reference);
    // 1 + u rounds to 1 (a tie, to even), 1 + 2u is the next number after 1.
    EXPECT_EQ(k.compare(FT(one + u), one), sightline::Sign::zero);
    EXPECT_EQ(k.compare(FT(one + FT(u + u)), one), sightline::Sign::positive);
  }
}

}  // namespace sltest
