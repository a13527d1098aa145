// geom/point.hpp constructions and the kernels' decisions on constructed numbers: exact in
// the exact kernel, rounded (and measurably so) in double.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/geom/point.hpp>
#include <sightline/predicates/error.hpp>

namespace {

using namespace sightline;

TEST(PointConstructions, ExactKernelIsExact) {
  ExactKernel k;
  const Point3<mpq_class> a{mpq_class(1, 3), mpq_class(2), mpq_class(-5, 7)};
  const Point3<mpq_class> b{mpq_class(1), mpq_class(1, 2), mpq_class(3)};
  const Vector3<mpq_class> d = b - a;
  EXPECT_EQ(d.x, mpq_class(2, 3));
  EXPECT_EQ(d.z, mpq_class(26, 7));
  const Point3<mpq_class> back = a + d;
  EXPECT_EQ(k.compare(back.x, b.x), Sign::zero);
  EXPECT_EQ(k.compare(back.y, b.y), Sign::zero);
  EXPECT_EQ(k.compare(back.z, b.z), Sign::zero);
  const Vector3<mpq_class> c = cross(Vector3<mpq_class>{1, 0, 0}, Vector3<mpq_class>{0, 1, 0});
  EXPECT_EQ(c.z, 1);
  EXPECT_EQ(dot(c, Vector3<mpq_class>{2, 3, 4}), 4);
  EXPECT_EQ(k.sign(mpq_class(-1, 3)), Sign::negative);
}

TEST(PointConstructions, DoubleKernelRounds) {
  DoubleKernel k;
  // 0.1 + 0.2 - 0.3 is not zero in double: the construction rounds, the decision on the
  // rounded value is exact (it is positive, 2^-54).
  const Point2<double> a{0.1, 0.0};
  const Point2<double> b = a + Vector2<double>{0.2, 0.0};
  EXPECT_EQ(k.sign(b.x - 0.3), Sign::positive);
  EXPECT_EQ(k.compare(b.x, 0.3), Sign::positive);
  // A NaN construction is reported, never given a sign.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(k.sign(nan), Error);
  EXPECT_THROW(k.compare(nan, 1.0), Error);
  FilteredKernel f;
  EXPECT_THROW(f.compare(1.0, nan), Error);
}

TEST(PointConstructions, MpfrRoundsAtItsPrecision) {
  MpfrKernel k(8);
  const MpfrNumber one = k.number(1.0), tiny = k.number(std::ldexp(1.0, -10));
  EXPECT_EQ(k.compare(MpfrNumber(one + tiny), one), Sign::zero);  // 1 + 2^-10 rounds to 1 at 8 bits
  EXPECT_EQ(k.sign(MpfrNumber(-tiny)), Sign::negative);
}

}  // namespace
