// The ray and painter peers on bounded campaigns through the engine, as `sightline fuzz
// --subject` runs them: every case is answered and judged (no timeout, no answer out of
// shape, no crash: these libraries are working programs), and each shows the failure
// docs/peers.md measures for it on the degenerate families (Embree double-counts crossings
// at shared edges and vertices, embree issue 188) or none where it measured none (CGAL's
// exact segment-triangle predicates).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/subject.hpp>

namespace sightline {
namespace {

std::size_t tag_index(const CampaignResult& r, const std::string& tag) {
  const auto it = std::find(r.tag_names.begin(), r.tag_names.end(), tag);
  EXPECT_NE(it, r.tag_names.end()) << tag;
  return static_cast<std::size_t>(it - r.tag_names.begin());
}

// Runs `cases` cases of `op` against the subject and checks that it behaved as a program;
// returns the campaign for the op-specific checks.
CampaignResult bounded_campaign(const std::string& op, const std::string& command, std::uint64_t cases) {
  SubjectOptions o;
  o.command = command;
  o.name = "peer";
  Subject subject(o);
  CampaignConfig cfg;
  cfg.op = &find_op(op);
  cfg.subjects = {&subject};
  cfg.cases = cases;
  cfg.seed = 5;
  cfg.shrink = true;  // the shrinker asks the subject again, on candidates the op may reject
  cfg.shrink_seconds = 2;
  const CampaignResult r = run_campaign(cfg);
  std::uint64_t judged = 0;
  for (const TagCounts& t : r.counts[0]) {
    judged += t.cases;
    for (const char* tag : {"subject-crash", "subject-timeout", "subject-bad-answer"}) EXPECT_EQ(t.tags[tag_index(r, tag)], 0u) << op << " " << tag;
  }
  EXPECT_EQ(judged, cases) << op;
  return r;
}

std::uint64_t total(const CampaignResult& r, const std::string& tag) { return r.tag_total(0, tag_index(r, tag)); }

#ifdef SIGHTLINE_PEER_EMBREE
TEST(RayPeerCampaigns, EmbreeDoubleCountsSharedEdgesAndAnswersEveryRayOp) {
  const CampaignResult leak = bounded_campaign("leak_watertight", SIGHTLINE_PEER_EMBREE, 300);
  EXPECT_GT(total(leak, "double-hit"), 50u) << "embree issue 188: a crossing at a shared edge counted twice";
  bounded_campaign("ray_triangle", SIGHTLINE_PEER_EMBREE, 300);
  bounded_campaign("first_hit", SIGHTLINE_PEER_EMBREE, 300);
  bounded_campaign("depth_complexity", SIGHTLINE_PEER_EMBREE, 300);
}
#endif

#ifdef SIGHTLINE_PEER_CGAL_VISIBLE
TEST(RayPeerCampaigns, CgalSegmentTriangleVisibilityIsExact) {
  const CampaignResult r = bounded_campaign("visible", SIGHTLINE_PEER_CGAL_VISIBLE, 300);
  EXPECT_EQ(total(r, "edge-leak"), 0u);
}
#endif

#ifdef SIGHTLINE_MPLOT3D_SUBJECT
TEST(RayPeerCampaigns, Mplot3dPainterRunsAndMisordersSomeCase) {
  const CampaignResult r = bounded_campaign("painter", "/usr/bin/python3 " SIGHTLINE_MPLOT3D_SUBJECT, 240);
  EXPECT_EQ(total(r, "rejected-input"), 0u) << "refusals of eye cases and min/max keys are not judged";
  EXPECT_GT(total(r, "misordered-sample"), 0u) << "one depth per polygon misorders cyclic and interpenetrating polygons";
}
#endif

}  // namespace
}  // namespace sightline
