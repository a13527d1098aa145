// fuzz/meshes.hpp: the test meshes are closed and consistently oriented (every edge is used
// exactly twice, once in each direction) and enclose a positive volume, and their
// coordinates are floats (so every kernel sees the same mesh).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/meshes.hpp>

namespace {

using namespace sightline;

void expect_closed_outward(const meshes::Mesh& m) {
  std::map<std::pair<std::size_t, std::size_t>, int> directed;
  mpq_class volume6 = 0;  // six times the signed volume, exactly
  for (const auto& f : m.faces) {
    for (std::size_t i = 0; i < f.size(); ++i) ++directed[{f[i], f[(i + 1) % f.size()]}];
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const auto &a = m.points[f[0]], &b = m.points[f[i]], &c = m.points[f[i + 1]];
      volume6 += mpq_class(a[0]) * (mpq_class(b[1]) * c[2] - mpq_class(b[2]) * c[1]) -
                 mpq_class(a[1]) * (mpq_class(b[0]) * c[2] - mpq_class(b[2]) * c[0]) +
                 mpq_class(a[2]) * (mpq_class(b[0]) * c[1] - mpq_class(b[1]) * c[0]);
    }
  }
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " used twice in one direction";
    EXPECT_EQ(directed.count({e.second, e.first}), 1u) << "edge " << e.first << "-" << e.second << " is a border";
  }
  EXPECT_GT(sgn(volume6), 0);
}

TEST(Meshes, ClosedAndOutward) {
  expect_closed_outward(meshes::icosphere(0));
  expect_closed_outward(meshes::icosphere(2));
  EXPECT_EQ(meshes::icosphere(2).faces.size(), 320u);
  expect_closed_outward(meshes::torus(12, 8));
  expect_closed_outward(meshes::box({0, 0, 0}, {1, 2, 3}));
  auto q = meshes::icosphere(1);
  meshes::quantize(q, 1000);
  expect_closed_outward(q);
  auto s = meshes::torus(6, 5);
  meshes::scale(s, 1e-8);
  expect_closed_outward(s);
}

// The round trip through float is checked through a volatile, so that the check cannot be
// folded the way GCC 12's SLP vectorizer dropped the round trip in meshes::round_to_float
// itself when it was written inline (two of each point's three coordinates kept their
// double values at -O2 and -O3; fuzz/float_grid.hpp's to_float_grid is out of line).
bool is_float(double x) {
  volatile float f = static_cast<float>(x);
  return static_cast<double>(f) == x;
}

void expect_float_coordinates(const meshes::Mesh& m, const char* name) {
  int off_grid = 0;
  for (const auto& p : m.points)
    for (double c : p) off_grid += !is_float(c);
  EXPECT_EQ(off_grid, 0) << name << ": " << off_grid << " of " << 3 * m.points.size() << " coordinates are not floats";
}

TEST(Meshes, CoordinatesAreFloats) {
  expect_float_coordinates(meshes::icosphere(1), "icosphere(1)");
  expect_float_coordinates(meshes::icosphere(3), "icosphere(3)");
  expect_float_coordinates(meshes::torus(10, 6, 1.0, 0.4), "torus");
  auto s = meshes::icosphere(2);
  meshes::scale(s, 0x1p-20);
  expect_float_coordinates(s, "scaled icosphere");
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < 42; ++i) v.push_back({1.0 / (i + 3), -1.0 / (i + 7), 1.0 / (i + 11)});
  meshes::Mesh raw{v, {}};
  meshes::round_to_float(raw);
  expect_float_coordinates(raw, "round_to_float");
}

}  // namespace
