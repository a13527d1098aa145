// peers/clip2d: every built clip2d peer (a library as an external subject) runs a bounded
// campaign through the engine, answers every case as a working program, and is judged
// wrong on a counterexample measured for docs/peers.md, where an exact check of its own
// answer, independent of the judge, shows a vertex outside the boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <gmpxx.h>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/fuzz/engine/subject.hpp>

namespace sightline {
namespace {

struct Peer {
  const char* name;
  const char* program;
  bool may_crash;  // a measured finding: the library crashes on some cases (docs/peers.md)
  std::vector<double> counterexample;  // a clip2d case: subject, boundary (4 points each), attribute α, β, γ
};

std::vector<Peer> built_peers() {
  std::vector<Peer> peers;
#ifdef SIGHTLINE_PEER_CLIPPER
  peers.push_back({"clipper", SIGHTLINE_PEER_CLIPPER, false, {0, 0, 0, 0, 0, -1, 1, 0, -1, 0, 1, -0x1.8p+0, 0, 0, -1, 1, 0, 0, 0}});
#endif
#ifdef SIGHTLINE_PEER_GEOS
  peers.push_back({"geos", SIGHTLINE_PEER_GEOS, false, {0, 0, 0, 0, 0, -1, 1, -4, 0, -2, 1, -1, 0, 0, -1, 0, 0, 0, 0}});
#endif
#ifdef SIGHTLINE_PEER_BOOST_GEOMETRY
  peers.push_back({"boost-geometry", SIGHTLINE_PEER_BOOST_GEOMETRY, true, {0, 0, 0, 0, 0, -0.5, 1, -3, 0, -1, 2, -2, 3.5, 0, -3.25, 1, 0, 0, 0}});
#endif
#ifdef SIGHTLINE_PEER_CGAL_BOOLEANS
  peers.push_back({"cgal-booleans", SIGHTLINE_PEER_CGAL_BOOLEANS, true, {0, 0, 0, 1, 1, 0, 0, -1, -1, 0, 0, 0, 3, 1.6875, 0, 1, 0, 0, 0}});
#endif
  return peers;
}

std::size_t tag_index(const CampaignResult& r, const std::string& tag) {
  const auto it = std::find(r.tag_names.begin(), r.tag_names.end(), tag);
  EXPECT_NE(it, r.tag_names.end()) << tag;
  return static_cast<std::size_t>(it - r.tag_names.begin());
}

TEST(Clip2dPeers, SomePeerIsBuilt) { EXPECT_FALSE(built_peers().empty()); }

// A few hundred cases of every family: the row exists, every case is judged, and the
// library never hangs or answers out of shape (nor crashes, unless that is its finding).
TEST(Clip2dPeers, ABoundedCampaignJudgesEveryCase) {
  for (const Peer& peer : built_peers()) {
    SubjectOptions o;
    o.command = peer.program;
    o.name = peer.name;
    Subject subject(o);
    CampaignConfig cfg;
    cfg.op = &find_op("clip2d");
    cfg.subjects = {&subject};
    cfg.cases = 300;
    cfg.seed = 13;
    cfg.shrink = false;
    const CampaignResult r = run_campaign(cfg);
    ASSERT_EQ(r.kernel_names, std::vector<std::string>{peer.name});
    std::uint64_t cases = 0, crash = 0, timeout = 0, bad = 0;
    for (const TagCounts& t : r.counts[0]) {
      cases += t.cases;
      crash += t.tags[tag_index(r, "subject-crash")];
      timeout += t.tags[tag_index(r, "subject-timeout")];
      bad += t.tags[tag_index(r, "subject-bad-answer")];
    }
    EXPECT_EQ(cases, 300u) << peer.name;
    EXPECT_EQ(timeout, 0u) << peer.name;
    EXPECT_EQ(bad, 0u) << peer.name;
    if (!peer.may_crash) EXPECT_EQ(crash, 0u) << peer.name;
  }
}

mpq_class rational(const nlohmann::json& x) { return mpq_class(std::strtod(x.get<std::string>().c_str(), nullptr)); }

// The measured counterexample: the judge tags the library's answer outside-boundary, and
// exact rational orientation tests on the answer itself find a vertex strictly outside.
TEST(Clip2dPeers, AMeasuredCounterexampleIsWrongByAnExactCheck) {
  const Op& op = find_op("clip2d");
  for (const Peer& peer : built_peers()) {
    const double* c = peer.counterexample.data();
    SubjectOptions o;
    o.command = peer.program;
    o.name = peer.name;
    Subject subject(o);
    const SubjectReply reply = subject.answer({op.case_request(c)}).at(0);
    ASSERT_EQ(reply.outcome, SubjectOutcome::answered) << peer.name << ": " << reply.detail;
    ASSERT_TRUE(reply.answer.at("ok").get<bool>()) << reply.answer.dump();
    const std::uint32_t mask = judge_reply(op, c, reply, op.reference_answer(c));
    const std::vector<std::string> tags = op.tags();
    const auto outside = std::find(tags.begin(), tags.end(), "outside-boundary") - tags.begin();
    EXPECT_NE(mask & (1u << outside), 0u) << peer.name << ": " << reply.answer.dump();
    // The boundary is counterclockwise in every counterexample: outside is to the right of an edge.
    const auto& b = c + 8;
    mpq_class area = 0;
    for (int j = 0; j < 4; ++j) area += mpq_class(b[2 * j]) * b[2 * ((j + 1) % 4) + 1] - mpq_class(b[2 * ((j + 1) % 4)]) * b[2 * j + 1];
    ASSERT_GT(area, 0) << peer.name;
    bool found = false;
    for (const auto& v : reply.answer.at("polygon")) {
      const mpq_class x = rational(v[0]), y = rational(v[1]);
      for (int j = 0; j < 4; ++j) {
        const mpq_class ax = b[2 * j], ay = b[2 * j + 1], bx = b[2 * ((j + 1) % 4)], by = b[2 * ((j + 1) % 4) + 1];
        if ((bx - ax) * (y - ay) - (by - ay) * (x - ax) < 0) found = true;
      }
    }
    EXPECT_TRUE(found) << peer.name << ": no vertex of " << reply.answer.dump() << " is outside the boundary";
  }
}

}  // namespace
}  // namespace sightline
