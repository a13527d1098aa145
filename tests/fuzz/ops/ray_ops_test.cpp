// fuzz/ops/ray_ops.cpp through the eval protocol: known answers of every ray op, typed
// errors for bad scenes and arguments, and the leak/spawn differentials' guarantees.
#include <gtest/gtest.h>

#include <sightline/fuzz/engine/eval.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/ops/ray_ops.hpp>
#include <sightline/fuzz/ray_cases.hpp>

#include "implicit_equals_exact.hpp"

namespace sightline {
namespace {

using nlohmann::json;

std::string code(const json& a) { return a.at("ok").get<bool>() ? "" : a.at("error").at("code").get<std::string>(); }

const char* kTwo = R"("scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]],[[0,0,1],[1,0,1],[0,1,1]]]})";

// The ray_triangle fuzz target's reference (Cramer's rule, independent of the methods)
// accepts the exact kernel on every family and every method, and rejects wrong answers.
TEST(RayOps, RayTriangleTargetHasAnIndependentReference) {
  const Op& op = find_op("ray_triangle");
  ASSERT_EQ(op.case_size(), 16u);
  Rng rng(21);
  std::vector<double> c(op.case_size());
  int judged_hits = 0, judged_misses = 0;
  for (std::size_t family = 0; family < op.families().size(); ++family)
    for (int i = 0; i < 1500; ++i) {
      op.generate(family, rng, c.data());
      const auto v = ray_triangle_reference_violation(c.data());
      ASSERT_FALSE(v.has_value()) << *v << " on " << op.case_request(c.data()).dump();
      if (const auto h = ray_triangle_reference_hit(c.data())) (*h ? judged_hits : judged_misses) += 1;
    }
  EXPECT_GT(judged_hits, 20);
  EXPECT_GT(judged_misses, 100);
  // A ray straight through the interior, and one beside the triangle, under each method:
  // the reference judges both (so it is not vacuous), and the methods pass.
  double through[16] = {0.25, 0.25, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
  double beside[16] = {2, 2, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
  EXPECT_EQ(ray_triangle_reference_hit(through), std::optional<bool>(true));
  EXPECT_EQ(ray_triangle_reference_hit(beside), std::optional<bool>(false));
  for (double m : {0.0, 1.0, 2.0}) {
    through[15] = beside[15] = m;
    EXPECT_FALSE(ray_triangle_reference_violation(through).has_value());
    EXPECT_FALSE(ray_triangle_reference_violation(beside).has_value());
  }
}

TEST(RayOps, KnownAnswers) {
  const json rt = eval_line(R"({"op":"ray_triangle","origin":["1/3","1/3",1],"direction":[0,0,-1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})");
  EXPECT_EQ(rt["hit"], true);
  EXPECT_EQ(rt["t"], 1.0);
  const json fh = eval_line(std::string(R"({"op":"first_hit",)") + kTwo + R"(,"origin":["1/3","1/3",2],"direction":[0,0,-3]})");
  EXPECT_EQ(fh["primitive"], 1);
  EXPECT_EQ(fh["t"], "1/3");
  EXPECT_EQ(fh["point"], json::parse(R"(["1/3","1/3",1.0])"));
  EXPECT_FALSE(fh.contains("error"));  // exact constructions: no error bound
  EXPECT_TRUE(eval_line(std::string(R"({"op":"first_hit","kernel":"double",)") + kTwo + R"(,"origin":[0.25,0.25,2],"direction":[0,0,-1]})")
                  .contains("error"));
  const std::string vis = R"({"op":"visible","scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]]]},"p":[0,0,0],"q":[0,0,2],"bump":)";
  EXPECT_EQ(eval_line(vis + R"({"policy":"none"}})")["visible"], false);
  EXPECT_EQ(eval_line(vis + R"({"policy":"absolute","epsilon":1.5}})")["visible"], true);  // jumps the occluder
  EXPECT_EQ(eval_line(std::string(R"({"op":"depth_complexity",)") + kTwo + R"(,"origin":[0.25,0.25,2],"direction":[0,0,-1]})")["count"], 2);
  EXPECT_EQ(eval_line(std::string(R"({"op":"depth_complexity",)") + kTwo +
                      R"(,"origin":[0.25,0.25,-2],"direction":[0,0,1],"backfaces":"ignore"})")["count"], 0);
  EXPECT_EQ(eval_line(std::string(R"({"op":"quantitative_invisibility",)") + kTwo + R"(,"a":[0.25,0.25,2],"b":[0.25,0.25,0.5]})")["count"], 1);
  EXPECT_EQ(eval_line(R"({"op":"bump","policy":"normal","point":[1,2,3],"normal":[0,0,2],"epsilon":"1/8"})")["point"],
            json::parse("[1.0,2.0,3.125]"));
}

TEST(RayOps, TypedErrors) {
  EXPECT_EQ(code(eval_line(R"({"op":"ray_triangle","origin":[0,0,1],"direction":[0,0,0],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})")), "degenerate");
  EXPECT_EQ(code(eval_line(R"({"op":"ray_triangle","origin":[0,0,1],"direction":[0,0,1],"triangle":[[0,0,0],[1,0,0]]})")), "wrong_arity");
  EXPECT_EQ(code(eval_line(R"({"op":"ray_triangle","method":"x","origin":[0,0,1],"direction":[0,0,1],"triangle":[[0,0,0],[1,0,0],[0,1,0]]})")),
            "bad_argument");
  const std::string fh = R"({"op":"first_hit","origin":[0,0,1],"direction":[0,0,-1],"scene":)";
  EXPECT_EQ(code(eval_line(fh + R"({"polygons":[[[0,0,0],[1,0,0],[1,1,1],[0,1,0]]]}})")), "bad_argument");       // not planar
  EXPECT_EQ(code(eval_line(fh + R"({"polygons":[[[0,0,0],[2,0,0],[1,1,0],[2,2,0],[0,2,0]]]}})")), "bad_argument");  // not convex
  EXPECT_EQ(code(eval_line(fh + R"({"triangles":[[[0,0,0],[1,1,1],[2,2,2]]]}})")), "degenerate");               // collinear
  EXPECT_EQ(code(eval_line(fh + R"({"mesh":"/nonexistent.off"}})")), "bad_argument");  // outside the allowed directories
  EXPECT_EQ(code(eval_line(R"({"op":"visible","scene":{"triangles":[]},"p":[0,0,0],"q":[0,0,0]})")), "degenerate");
  EXPECT_EQ(code(eval_line(R"({"op":"bump","policy":"normal","point":[1,2,3],"normal":[0,0,2]})")), "bad_argument");  // no epsilon
  EXPECT_EQ(code(eval_line(R"({"op":"bump","policy":"ulp","point":[1,2,"nan"],"normal":[0,0,2]})")), "non_finite");
}

// The differential guarantees: watertight never leaks in float and double, error-bound never
// self-hits; Möller–Trumbore does show failures.
TEST(RayOps, DifferentialGuarantees) {
  const auto run = [](const std::string& name, KernelFamily kf, std::size_t family, int n) {
    const Op& op = find_op(name);
    std::vector<double> cases(op.case_size() * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      Rng rng = Rng::for_case(3, 4, static_cast<std::uint64_t>(i));
      op.generate(family, rng, cases.data() + op.case_size() * static_cast<std::size_t>(i));
    }
    std::vector<std::uint32_t> masks(static_cast<std::size_t>(n));
    op.differential(KernelSpec{kf, 0}, cases.data(), static_cast<std::size_t>(n), masks.data());
    std::array<int, 2> tags{0, 0};
    for (auto m : masks) tags[0] += (m & 1u) != 0, tags[1] += (m & 2u) != 0;
    return tags;
  };
  for (auto kf : {KernelFamily::float_, KernelFamily::double_})
    for (std::size_t f : {1u, 2u}) {
      const auto w = run("leak_watertight", kf, f, 300);
      EXPECT_EQ(w[0] + w[1], 0);
      EXPECT_EQ(run("spawn_error_bound", kf, f, 500)[0], 0);
    }
  EXPECT_GT(run("leak_moller_trumbore", KernelFamily::float_, 1, 300)[0] + run("leak_moller_trumbore", KernelFamily::float_, 1, 300)[1], 0);
  EXPECT_GT(run("spawn_none", KernelFamily::double_, 1, 300)[0], 0);
}

// Cases libFuzzer found: the box mesh (kind 3, scale 2^0) and rays with a tiny direction or
// a far origin, for which the filtered reference's q = fl(o + d) was o itself. The
// reference must count the case's own line (tiny directions are scaled up exactly; the far
// origin takes the exact kernel), and the exact kernel must then agree with it.
TEST(RayOps, ReferenceCountsTheCaseLineForTinyDirectionsAndFarOrigins) {
  struct Case {
    const char* op;
    std::array<double, raycases::leak_case_size> c;
    std::size_t crossings;  // of the exact line through the box: it enters and leaves once
  };
  const Case cases[] = {
      {"leak_exact", {3, 0, 0x1.01p-135, 0, -0x1.01814p+1, 0, 0, 0x1.814p-126}, 2},
      {"leak_watertight", {3, 0, 0x1.8p-128, 0x1.8p-142, -0x1.8ecp+61, 0x1p-136, 0x1.1d8p-135, 0x1.01804p+0}, 2},
      {"depth_complexity", {3, 0, -0x1.00006p+1, 0x1p-127, 0x1.fc0118p-128, 0x1.fcp-128, 0x1.01p-135, 0}, 2},
  };
  for (const auto& x : cases) {
    SCOPED_TRACE(x.op);
    EXPECT_EQ(raycases::leak_reference(x.c.data()), x.crossings);
    std::uint32_t mask = 0;
    find_op(x.op).differential(KernelSpec{KernelFamily::exact, 0}, x.c.data(), 1, &mask);
    EXPECT_EQ(mask, 0u);
  }
  EXPECT_FALSE(raycases::leak_reference_line_close(cases[1].c.data()));  // |o| = 2^61
  // Generated cases keep the fast filtered reference (its line is close) at every scale.
  const Op& op = find_op("leak_exact");
  for (int i = 0; i < 200; ++i) {
    Rng rng = Rng::for_case(5, 1, static_cast<std::uint64_t>(i));
    std::array<double, raycases::leak_case_size> c;
    op.generate(static_cast<std::size_t>(i % 3), rng, c.data());
    EXPECT_TRUE(raycases::leak_reference_line_close(c.data())) << "scale 2^" << c[1];
  }
}

// The quantitative_invisibility_fuzzer's reproducer: a segment from (5, 2, 0) up the box's
// vertical edge x = 5, y = 2 (its direction's x and y are subnormal, so its far end rounds
// onto the edge). Every axis shift of the origin leaves the count at 0 (outside, or in one
// face's plane); the inward diagonal makes it 1. Tangent, so not stable: the invariants
// skip it, and the watertight and exact counts may differ there.
TEST(RayOps, LineAlongAnEdgeIsNotAStableLeakCase) {
  const std::array<double, raycases::leak_case_size> c{3, 2, 5, 2, 0, 0x1.fep-142, 0x1p-143, 0x1.007fp+0};
  EXPECT_TRUE(raycases::leak_case_valid(c.data()));
  EXPECT_FALSE(raycases::leak_case_stable(c.data()));
  // The same line moved inside the box, off the edge, is stable: it crosses the top once.
  const std::array<double, raycases::leak_case_size> inside{3, 2, 4.5, 1.5, 0, 0x1.fep-142, 0x1p-143, 0x1.007fp+0};
  EXPECT_TRUE(raycases::leak_case_stable(inside.data()));
  EXPECT_EQ(raycases::leak_reference(inside.data()), 1u);
}

// visible under implicit gives the exact kernel's answer on every family (rays through
// vertices and edges of closed meshes, where the decisions are degenerate): no tag, the
// same outcome, and the libFuzzer invariant (which now includes implicit == exact) holds.
// A bump other than none is refused under implicit: a bumped end is a constructed point.
// libFuzzer's bytes make leak cases with a zero direction (non-finite floats become 0):
// the invariants take them as no case, and the far end is refused with bad_argument (its
// exponent was ilogb(0) = INT_MIN, an int overflow that UBSan caught in CI's fuzz stage).
TEST(RayOps, VisibleInvariantsTakeAZeroDirection) {
  const Op& op = find_op("visible");
  std::vector<double> c(op.case_size(), 0.0);
  Rng rng(3);
  op.generate(0, rng, c.data());
  c[5] = c[6] = c[7] = 0;
  EXPECT_NO_THROW(op.check_invariants(c.data()));
  std::uint32_t mask = 0;
  EXPECT_NO_THROW(op.differential(parse_kernel("exact"), c.data(), 1, &mask));
}

TEST(RayOps, VisibleImplicitEqualsExact) {
  Rng rng(41);
  const auto r = test::expect_implicit_equals_exact(find_op("visible"), rng, 150, 3);
  EXPECT_GT(r.compared, 400u);
  const json v = eval_line(R"({"op":"visible","kernel":"implicit","scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]]]},"p":[0,0,0],"q":[0,0,2],"bump":{"policy":"absolute","epsilon":0.001}})");
  EXPECT_EQ(code(v), "bad_argument");
  EXPECT_NE(v.at("error").at("message").get<std::string>().find("implicit"), std::string::npos);
  const json ok = eval_line(R"({"op":"visible","kernel":"implicit","scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]]]},"p":[0,0,0],"q":[0,0,2]})");
  EXPECT_EQ(ok.at("visible"), false) << ok.dump();
  // One open triangle (no neighbour to block instead): segments through its edge, its
  // vertex and beside it, in both directions, decided by zero orientations.
  for (const char* pq : {R"("p":[0,-1,0],"q":[0,-1,2])", R"("p":[0,-1,2],"q":[0,-1,0])", R"("p":[1,-1,0],"q":[1,-1,2])",
                         R"("p":[0.5,-1.5,0],"q":[-0.5,-0.5,2])", R"("p":[0.25,-1,0],"q":[0.25,"-0x1.000002p+0",2])"}) {
    const std::string r = std::string(R"({"op":"visible","scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]]]},)") + pq + "}";
    const json a = eval_line(r.substr(0, r.size() - 1) + R"(,"kernel":"implicit"})"), b = eval_line(r.substr(0, r.size() - 1) + R"(,"kernel":"exact"})");
    EXPECT_EQ(a.at("visible"), b.at("visible")) << r;
  }
}

// first_hit under implicit gives the exact kernel's answer on every family (rays exactly
// through shared vertices and edges of closed meshes: zero edge signs, the top-left rule):
// no tag, the same outcome (primitive, t and point as rationals), and the libFuzzer
// invariant (implicit == exact) holds. Eval: hand-made scenes where the decisions are
// degenerate, each answered as exact answers; the other methods and segments are refused.
TEST(RayOps, FirstHitImplicitEqualsExact) {
  Rng rng(43);
  const auto r = test::expect_implicit_equals_exact(find_op("first_hit"), rng, 300, 3);
  EXPECT_GT(r.compared, 800u);
  const auto both = [](const std::string& body) {
    json a = eval_line(R"({"op":"first_hit","kernel":"implicit",)" + body + "}");
    json b = eval_line(R"({"op":"first_hit","kernel":"exact",)" + body + "}");
    EXPECT_TRUE(a.at("ok").get<bool>()) << a.dump();
    a.erase("kernel"), b.erase("kernel");
    EXPECT_EQ(a, b) << body;
    return a;
  };
  // Two triangles sharing the edge x + y = 1 at z = 0, and a square of two triangles at
  // z = 1 sharing its diagonal; the ray through the shared edge, the shared vertex, a
  // third of the way (t = 1/3 after a rounded direction), and a hair (2^-52) off the edge.
  const std::string pair = R"("scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]],[[1,0,0],[1,1,0],[0,1,0]],[[0,0,1],[2,0,1],[2,2,1]],[[0,0,1],[2,2,1],[0,2,1]]]})";
  EXPECT_EQ(both(pair + R"(,"origin":[0.5,0.5,2],"direction":[0,0,-1])")["t"], 1.0);          // the diagonal of the square
  EXPECT_EQ(both(pair + R"(,"origin":[1,1,2],"direction":[0,0,-1])")["t"], 1.0);              // a vertex of both
  EXPECT_EQ(both(pair + R"(,"origin":[0.5,0.5,-2],"direction":[0,0,1])")["t"], 2.0);          // the shared edge, from below
  EXPECT_EQ(both(pair + R"(,"origin":[0.5,"0x1.0000000000001p-1",-1],"direction":[0,0,3])")["t"], "1/3");
  EXPECT_EQ(both(pair + R"(,"origin":[0.5,0.5,-1],"direction":[1e-300,0,1])")["primitive"], 1);
  // Coplanar overlapping triangles at equal t: the lower index; two planes crossing where the
  // ray meets them (z = 1 and z = 1 + y: t = 1 on both): the lower index again, and 2^-60
  // off the crossing line the nearer plane.
  const std::string twins = R"("scene":{"triangles":[[[0,0,0],[4,0,0],[0,4,0]],[[-1,-1,0],[3,-1,0],[-1,3,0]]]})";
  EXPECT_EQ(both(twins + R"(,"origin":[0.5,0.5,1],"direction":[0,0,-1])")["primitive"], 0);
  const std::string cross = R"("scene":{"triangles":[[[-2,-2,1],[2,-2,1],[0,2,1]],[[-2,-2,-1],[2,-2,-1],[0,2,3]]]})";
  EXPECT_EQ(both(cross + R"(,"origin":[0,0,0],"direction":[0,0,1])")["primitive"], 0);
  EXPECT_EQ(both(cross + R"(,"origin":[0,"0x1p-60",0],"direction":[0,0,1])")["primitive"], 0);
  EXPECT_EQ(both(cross + R"(,"origin":[0,"-0x1p-60",0],"direction":[0,0,1])")["primitive"], 1);
  // A near-tie: the second plane 2^-50 nearer than the first.
  const std::string near = R"("scene":{"triangles":[[[-1,-1,1],[1,-1,1],[0,1,1]],[[-1,-1,"0x1.ffffffffffffcp-1"],[1,-1,"0x1.ffffffffffffcp-1"],[0,1,"0x1.ffffffffffffcp-1"]]]})";
  EXPECT_EQ(both(near + R"(,"origin":[0,0,0],"direction":[0,0,1])")["primitive"], 1);
  // A miss, and a ray along a triangle's plane.
  EXPECT_EQ(both(pair + R"(,"origin":[5,5,2],"direction":[0,0,-1])")["hit"], false);
  EXPECT_EQ(both(R"("scene":{"triangles":[[[0,0,0],[1,0,0],[0,1,0]]]},"origin":[-1,0.25,0],"direction":[1,0,0])")["hit"], false);
  const json mt = eval_line(R"({"op":"first_hit","kernel":"implicit","method":"exact",)" + pair + R"(,"origin":[0.5,0.5,2],"direction":[0,0,-1]})");
  EXPECT_EQ(code(mt), "bad_argument");
  EXPECT_NE(mt.at("error").at("message").get<std::string>().find("implicit"), std::string::npos);
}

}  // namespace
}  // namespace sightline
