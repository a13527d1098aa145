// fuzz/meshes.hpp: the test meshes are closed and consistently oriented (every edge is used
// exactly twice, once in each direction) and enclose a positive volume.
#include <gtest/gtest.h>

#include <map>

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

}  // namespace
