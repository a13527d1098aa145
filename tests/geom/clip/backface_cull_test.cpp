// Back-face culling of closed meshes: the culled polygons are exactly the ones whose plane
// has the eye on the solid's side (an independent criterion for convex meshes, in GMP
// rationals: the eye and the mesh's centroid on the same side), open and inconsistently
// oriented meshes and eyes inside the bounding box cull nothing, inward orientation is
// detected, views at infinity cull by n·d.
#include <sightline/geom/clip/backface_cull.hpp>

#include <gtest/gtest.h>

#include <sightline/fuzz/meshes.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {
namespace {

using Q = mpq_class;

template <class K>
struct Input {
  Scene<typename K::FT> scene;
  std::vector<std::vector<std::size_t>> ids;
};

template <class K>
Input<K> input(const K& k, const meshes::Mesh& m) {
  Input<K> in;
  for (const auto& f : m.faces) {
    Polygon3<typename K::FT> p;
    for (std::size_t i : f) p.push_back({k.number(m.points[i][0]), k.number(m.points[i][1]), k.number(m.points[i][2])});
    in.scene.polygons.push_back(p);
    in.ids.push_back(f);
  }
  return in;
}

meshes::Mesh reversed(meshes::Mesh m) {
  for (auto& f : m.faces) std::reverse(f.begin(), f.end());
  return m;
}

// The reference for a convex closed mesh: face f is hidden iff the eye is strictly on the
// side of its plane where the mesh's vertex centroid lies (exact, in rationals; the
// plane's normal from the face's first three vertices, which are not collinear here).
std::vector<bool> hidden_reference(const meshes::Mesh& m, const std::array<Q, 3>& eye) {
  std::array<Q, 3> c{0, 0, 0};
  for (const auto& p : m.points)
    for (int a = 0; a < 3; ++a) c[a] += Q(p[a]);
  for (int a = 0; a < 3; ++a) c[a] /= static_cast<long>(m.points.size());
  std::vector<bool> out;
  for (const auto& f : m.faces) {
    std::array<Q, 3> p0, u, v;
    for (int a = 0; a < 3; ++a)
      p0[a] = m.points[f[0]][a], u[a] = Q(m.points[f[1]][a]) - p0[a], v[a] = Q(m.points[f[2]][a]) - p0[a];
    const std::array<Q, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    auto side = [&](const std::array<Q, 3>& x) { return sgn(n[0] * (x[0] - p0[0]) + n[1] * (x[1] - p0[1]) + n[2] * (x[2] - p0[2])); };
    out.push_back(side(eye) != 0 && side(eye) == side(c));
  }
  return out;
}

meshes::Mesh quantized_icosphere() {
  meshes::Mesh m = meshes::icosphere(2);
  meshes::quantize(m, 1000);
  return m;
}

TEST(BackfaceCull, ConvexMeshesCullExactlyTheHiddenFaces) {
  const ExactKernel k;
  for (const auto& [m, scale] : {std::pair{meshes::box({-1, -2, -3}, {4, 5, 6}), 1.0}, std::pair{quantized_icosphere(), 200.0}})
    for (auto e : {std::array<double, 3>{9, 11, 13}, {0.5, 20, 0.25}, {-30, 1, 2}, {3, -4, 5000}}) {
      for (double& c : e) c *= scale;  // outside the icosphere of radius 1000
      for (const meshes::Mesh& mesh : {m, reversed(m)}) {  // inward orientation is detected
        const auto in = input(k, mesh);
        const auto r = backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(e[0]), Q(e[1]), Q(e[2])}));
        const auto ref = hidden_reference(mesh, {Q(e[0]), Q(e[1]), Q(e[2])});
        std::size_t hidden = 0;
        for (std::size_t f = 0; f < ref.size(); ++f) {
          EXPECT_EQ(r.keep[f], !ref[f]) << "face " << f;
          hidden += ref[f];
        }
        EXPECT_GT(hidden, 0u);
        EXPECT_EQ(r.culled, hidden);
        EXPECT_EQ(r.components, 1u);
        EXPECT_EQ(r.closed_components, 1u);
        EXPECT_EQ(r.culled_components, 1u);
      }
    }
}

TEST(BackfaceCull, FilteredAgreesWithExactOnATorus) {
  const FilteredKernel f;
  const ExactKernel x;
  const meshes::Mesh m = meshes::torus(24, 12);
  const auto fi = input(f, m);
  const auto xi = input(x, m);
  const auto rf = backface_cull(f, fi.scene, fi.ids, Viewpoint<double>::from_eye({2.5, 1.5, 3.5}));
  const auto rx = backface_cull(x, xi.scene, xi.ids, Viewpoint<Q>::from_eye({Q(2.5), Q(1.5), Q(3.5)}));
  EXPECT_EQ(rf.keep, rx.keep);
  EXPECT_GT(rx.culled, m.faces.size() / 4);
}

TEST(BackfaceCull, OpenOrInconsistentMeshesAreKept) {
  const ExactKernel k;
  const auto eye = Viewpoint<Q>::from_eye({Q(9), Q(11), Q(13)});
  meshes::Mesh open = meshes::box({0, 0, 0}, {1, 1, 1});
  open.faces.pop_back();
  meshes::Mesh flipped = meshes::box({0, 0, 0}, {1, 1, 1});
  std::reverse(flipped.faces[2].begin(), flipped.faces[2].end());
  meshes::Mesh doubled = meshes::box({0, 0, 0}, {1, 1, 1});  // an edge with four faces
  doubled.faces.push_back(doubled.faces[0]);
  for (const meshes::Mesh& m : {open, flipped, doubled}) {
    const auto in = input(k, m);
    const auto r = backface_cull(k, in.scene, in.ids, eye);
    EXPECT_EQ(r.culled, 0u);
    EXPECT_EQ(r.closed_components, 0u);
    EXPECT_EQ(std::count(r.keep.begin(), r.keep.end(), true), static_cast<long>(m.faces.size()));
  }
}

// An eye inside the bounding box may be inside the solid, where every face is seen from
// its inner side: nothing is culled. Just outside the box, culling resumes.
TEST(BackfaceCull, EyesInsideTheBoundingBoxCullNothing) {
  const ExactKernel k;
  const auto in = input(k, meshes::box({0, 0, 0}, {4, 4, 4}));
  EXPECT_EQ(backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(1), Q(2), Q(3)})).culled, 0u);
  EXPECT_EQ(backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(2), Q(2), Q(4)})).culled, 0u);  // on the box
  EXPECT_EQ(backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(2), Q(2), Q(4) + Q(1, 1000)})).culled, 5u);
}

// A view direction d (rays travel along d): faces whose outward normal has n·d > 0 are culled.
TEST(BackfaceCull, DirectionsCullFacesTurnedAlongTheRays) {
  const ExactKernel k;
  const meshes::Mesh m = quantized_icosphere();
  const Vector3<Q> d{Q(-1, 3), Q(1, 5), Q(-1)};
  const auto in = input(k, m);
  const auto r = backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_direction(d));
  std::size_t expected = 0;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& p = in.scene.polygons[f];
    const auto n = cross(p[1] - p[0], p[2] - p[0]);  // outward: the mesh is counter-clockwise seen from outside
    const bool along = sgn(n.x * d.x + n.y * d.y + n.z * d.z) > 0;
    EXPECT_EQ(r.keep[f], !along);
    expected += along;
  }
  EXPECT_EQ(r.culled, expected);
  EXPECT_GT(expected, m.faces.size() / 3);
}

// Components are judged separately: a closed box beside an open square.
TEST(BackfaceCull, ComponentsAreJudgedSeparately) {
  const ExactKernel k;
  meshes::Mesh m = meshes::box({0, 0, 0}, {1, 1, 1});
  const std::size_t base = m.points.size();
  for (const auto& p : std::vector<std::array<double, 3>>{{3, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0}}) m.points.push_back(p);
  m.faces.push_back({base + 3, base + 2, base + 1, base});  // facing down, away from the eye
  const auto in = input(k, m);
  const auto r = backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(9), Q(11), Q(13)}));
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.closed_components, 1u);
  EXPECT_EQ(r.culled, 3u);
  EXPECT_TRUE(r.keep.back());
  EXPECT_FALSE(backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(9), Q(11), Q(13)}), {false}).culled);
}

TEST(BackfaceCull, MismatchedVertexIdsAreATypedError) {
  const ExactKernel k;
  auto in = input(k, meshes::box({0, 0, 0}, {1, 1, 1}));
  in.ids[3].pop_back();
  try {
    backface_cull(k, in.scene, in.ids, Viewpoint<Q>::from_eye({Q(9), Q(11), Q(13)}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_argument);
  }
}

}  // namespace
}  // namespace sightline
