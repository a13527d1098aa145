// geom/convex_polygon.hpp: the one validator of scene polygons. Each defect has one error
// code, and every caller (BSP trees, depth sorts via source_plane, backface's planarity
// check) reports the code the validator reports.
#include <sightline/geom/convex_polygon.hpp>

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include <sightline/geom/bsp/bsp_tree.hpp>
#include <sightline/geom/clip/backface.hpp>
#include <sightline/geom/depth_sort/newell.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

template <class F>
std::optional<ErrorCode> code_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return std::nullopt;
}

template <class K>
Polygon3<typename K::FT> polygon(const K& k, std::vector<std::array<double, 3>> pts) {
  Polygon3<typename K::FT> p;
  for (const auto& v : pts) p.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2])});
  return p;
}

struct Defect {
  const char* what;
  std::vector<std::array<double, 3>> points;
  std::optional<ErrorCode> code;  // nullopt: accepted
};

const std::vector<Defect>& defects() {
  static const std::vector<Defect> d = {
      {"two vertices", {{0, 0, 0}, {1, 0, 0}}, ErrorCode::wrong_arity},
      {"collinear", {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, ErrorCode::degenerate},
      {"non-planar", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}}, ErrorCode::bad_argument},
      {"non-convex", {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {2, 2, 0}, {0, 2, 0}}, ErrorCode::bad_argument},
      {"non-convex, projected on x", {{0, 0, 0}, {0, 2, 0}, {0, 1, 1}, {0, 2, 2}, {0, 0, 2}}, ErrorCode::bad_argument},
      {"non-convex at vertex 0 (the wrap-around)", {{1, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {2, 0, 0}}, ErrorCode::bad_argument},
      // Every turn has one sign, but the boundary winds twice around its inside.
      {"non-convex, a pentagram", {{0, 10, 0}, {6, -8, 0}, {-9, 3, 0}, {9, 3, 0}, {-6, -8, 0}}, ErrorCode::bad_argument},
      {"non-convex, a pentagram in the plane x = y", {{0, 0, 10}, {6, 6, -8}, {-9, -9, 3}, {9, 9, 3}, {-6, -6, -8}}, ErrorCode::bad_argument},
      {"non-planar at the last vertex", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}}, ErrorCode::bad_argument},
      {"square", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, std::nullopt},
      {"repeated and straight vertices", {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}}, std::nullopt},
      {"first vertices coincide", {{0, 0, 0}, {0, 0, 0}, {1, 0, 5}, {0, 1, 5}}, std::nullopt},
  };
  return d;
}

template <class K>
class ConvexPlanar : public ::testing::Test {};
using Kernels = ::testing::Types<ExactKernel, FilteredKernel>;
TYPED_TEST_SUITE(ConvexPlanar, Kernels);

TYPED_TEST(ConvexPlanar, OneCodePerDefect) {
  const TypeParam k;
  for (const auto& d : defects()) {
    SCOPED_TRACE(d.what);
    const auto p = polygon(k, d.points);
    EXPECT_EQ(code_of([&] { check_convex_planar(k, p, "polygon 0"); }), d.code);
  }
}

TYPED_TEST(ConvexPlanar, EveryCallerReportsTheValidatorsCode) {
  const TypeParam k;
  for (const auto& d : defects()) {
    SCOPED_TRACE(d.what);
    const auto p = polygon(k, d.points);
    const Scene<typename TypeParam::FT> scene{{p}};
    EXPECT_EQ(code_of([&] { source_plane(k, p, 0); }), d.code);
    EXPECT_EQ(code_of([&] { BspTree<TypeParam> tree(k, scene, {}); }), d.code);
    EXPECT_EQ(code_of([&] { source_planes(k, scene); }), d.code);  // what newell_sort and the painters check
    // Backface needs planarity only: its non-convex polygons are accepted.
    const bool convexity_only = d.code == ErrorCode::bad_argument && std::string(d.what).find("non-convex") == 0;
    EXPECT_EQ(code_of([&] { check_planar_polygon(k, p); }), convexity_only ? std::nullopt : d.code);
  }
}

TEST(ConvexPlanar, MessagesNameThePolygonAndTheVertex) {
  const ExactKernel k;
  try {
    check_convex_planar(k, polygon(k, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}}), "scene polygon 4");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "scene polygon 4 is not planar (vertex 3 is off the plane of vertices 0, 1, 2)");
  }
}

}  // namespace
}  // namespace sightline
