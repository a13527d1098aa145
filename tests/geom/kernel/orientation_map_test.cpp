// The orientation map of Kettner et al. (fuzz/orientation_map.hpp), per kernel: inexact
// kernels are measured (how many of the 65,536 cells they get wrong), not excused; exact and
// filtered kernels must get every cell right.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include <sightline/fuzz/orientation_map.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/filtered.hpp>

#include "../../support/test_support.hpp"

namespace sltest {
namespace {

using sightline::count_differences;
using sightline::OrientationMap;
using sightline::orientation_map;

constexpr double kDoubleStep = 0x1p-53;  // every p a double
constexpr double kFloatStep = 0x1p-24;   // every p a float

// For q = (12, 12), r = (24, 24) and p = (a, b), det[q - p, r - p] = 12 (b - a): the exact map
// is the sign of Y - X, whatever the step.
OrientationMap diagonal_map() {
  OrientationMap m;
  for (int y = 0; y < OrientationMap::size; ++y)
    for (int x = 0; x < OrientationMap::size; ++x)
      m.cells[static_cast<std::size_t>(y) * OrientationMap::size + x] = sign_of_int(y - x);
  return m;
}

// How an inexact map fails, with the design's failure-mode tags.
struct Breakdown {
  int sign_flip = 0, false_zero = 0, false_nonzero = 0;
};
Breakdown breakdown(const OrientationMap& got, const OrientationMap& exact) {
  Breakdown b;
  for (std::size_t i = 0; i < got.cells.size(); ++i) {
    if (got.cells[i] == exact.cells[i]) continue;
    if (exact.cells[i] == Sign::zero) ++b.false_nonzero;
    else if (got.cells[i] == Sign::zero) ++b.false_zero;
    else ++b.sign_flip;
  }
  return b;
}

// An independent reference for a naive kernel's map: the textbook expression written out
// here in T (float or double) for every cell, judged against the exact answer from the
// geometry (the sign of Y - X), not against any kernel. Expects the kernel's map to match
// it cell for cell and returns how the reference fails.
template <class T>
Breakdown reference_breakdown(const OrientationMap& got, double step) {
  Breakdown b;
  const T qx = 12, qy = 12, rx = 24, ry = 24;
  int mismatches = 0;
  for (int y = 0; y < OrientationMap::size; ++y)
    for (int x = 0; x < OrientationMap::size; ++x) {
      const T px = static_cast<T>(0.5 + x * step), py = static_cast<T>(0.5 + y * step);
      const T ux = qx - px, uy = qy - py, vx = rx - px, vy = ry - py;
      const T l = ux * vy, r = uy * vx;
      const T v = l - r;
      const Sign naive = v > 0 ? Sign::positive : (v < 0 ? Sign::negative : Sign::zero);
      mismatches += got.at(x, y) != naive;
      const Sign exact = sign_of_int(y - x);
      if (naive == exact) continue;
      if (exact == Sign::zero) ++b.false_nonzero;
      else if (naive == Sign::zero) ++b.false_zero;
      else ++b.sign_flip;
    }
  EXPECT_EQ(mismatches, 0) << "the kernel's map differs from the textbook expression in its number type";
  return b;
}

void record(const std::string& key, int value) {
  ::testing::Test::RecordProperty(key, value);
  std::cout << "[ measured ] " << key << " = " << value << std::endl;
}

TEST(OrientationMap, ExactKernelDrawsTheDiagonal) {
  const auto want = diagonal_map();
  EXPECT_EQ(count_differences(orientation_map(sightline::ExactKernel{}, kDoubleStep), want), 0);
  EXPECT_EQ(count_differences(orientation_map(sightline::ExactKernel{}, kFloatStep), want), 0);
}

TEST(OrientationMap, FilteredKernelGetsEveryCellRight) {
  const auto exact53 = orientation_map(sightline::ExactKernel{}, kDoubleStep);
  const auto exact24 = orientation_map(sightline::ExactKernel{}, kFloatStep);
  const auto before = sightline::filtered::stats;
  const auto filtered53 = orientation_map(sightline::FilteredKernel{}, kDoubleStep);
  const auto mid = sightline::filtered::stats;
  const auto filtered24 = orientation_map(sightline::FilteredKernel{}, kFloatStep);
  const auto after = sightline::filtered::stats;
  EXPECT_EQ(count_differences(filtered53, exact53), 0);
  EXPECT_EQ(count_differences(filtered24, exact24), 0);
  const auto fallbacks53 = static_cast<int>((mid.expansion_fallbacks - before.expansion_fallbacks) +
                                            (mid.gmp_fallbacks - before.gmp_fallbacks));
  const auto fallbacks24 = static_cast<int>((after.expansion_fallbacks - mid.expansion_fallbacks) +
                                            (after.gmp_fallbacks - mid.gmp_fallbacks));
  record("filtered_fallbacks_step_2^-53", fallbacks53);
  record("filtered_fallbacks_step_2^-24", fallbacks24);
  // The 256 cells on the diagonal are exactly zero: no filter can certify them.
  EXPECT_GE(fallbacks53, OrientationMap::size);
  EXPECT_GE(fallbacks24, OrientationMap::size);
  // All of this is inside the expansions' range: no GMP.
  EXPECT_EQ(after.gmp_fallbacks, before.gmp_fallbacks);
}

TEST(OrientationMap, DoubleKernelIsMeasured) {
  const auto exact = orientation_map(sightline::ExactKernel{}, kDoubleStep);
  const auto naive = orientation_map(sightline::DoubleKernel{}, kDoubleStep);
  const int wrong = count_differences(naive, exact);
  const auto b = breakdown(naive, exact);
  record("double_wrong_cells", wrong);
  record("double_sign_flip", b.sign_flip);
  record("double_false_zero", b.false_zero);
  record("double_false_nonzero", b.false_nonzero);
  EXPECT_GT(wrong, 0) << "naive double is known to fail on this grid";
  const Breakdown want = reference_breakdown<double>(naive, kDoubleStep);
  EXPECT_EQ(b.sign_flip, want.sign_flip);
  EXPECT_EQ(b.false_zero, want.false_zero);
  EXPECT_EQ(b.false_nonzero, want.false_nonzero);
  EXPECT_EQ(wrong, want.sign_flip + want.false_zero + want.false_nonzero);
  EXPECT_LT(wrong, OrientationMap::size * OrientationMap::size);
}

TEST(OrientationMap, FloatKernelIsMeasured) {
  const auto exact = orientation_map(sightline::ExactKernel{}, kFloatStep);
  const auto naive = orientation_map(sightline::FloatKernel{}, kFloatStep);
  const int wrong = count_differences(naive, exact);
  const auto b = breakdown(naive, exact);
  record("float_wrong_cells", wrong);
  record("float_sign_flip", b.sign_flip);
  record("float_false_zero", b.false_zero);
  record("float_false_nonzero", b.false_nonzero);
  EXPECT_GT(wrong, 0) << "naive float is known to fail on this grid";
  const Breakdown want = reference_breakdown<float>(naive, kFloatStep);
  EXPECT_EQ(b.sign_flip, want.sign_flip);
  EXPECT_EQ(b.false_zero, want.false_zero);
  EXPECT_EQ(b.false_nonzero, want.false_nonzero);
  EXPECT_EQ(wrong, want.sign_flip + want.false_zero + want.false_nonzero);
  EXPECT_LT(wrong, OrientationMap::size * OrientationMap::size);
}

// Cross-checks of the rounded kernels: MPFR at 53 (resp. 24) bits rounds every operation of
// the same expression tree to nearest-even exactly as double (resp. float) hardware does, and
// nothing here overflows or underflows, so the maps must be identical cell by cell.
TEST(OrientationMap, MpfrMatchesHardwareAtTheSamePrecision) {
  EXPECT_EQ(count_differences(orientation_map(sightline::MpfrKernel{53}, kDoubleStep),
                              orientation_map(sightline::DoubleKernel{}, kDoubleStep)),
            0);
  EXPECT_EQ(count_differences(orientation_map(sightline::MpfrKernel{24}, kFloatStep),
                              orientation_map(sightline::FloatKernel{}, kFloatStep)),
            0);
  // Enough bits for this expression (inputs of 53 bits, degree 2): exact.
  EXPECT_EQ(count_differences(orientation_map(sightline::MpfrKernel{256}, kDoubleStep), diagonal_map()), 0);
}

}  // namespace
}  // namespace sltest
