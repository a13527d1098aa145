// A conservative potentially visible set per sector by portal-sequence frustum tests
// (Teller and Séquin 1991; Quake's vis): from the source sector, recurse through the
// portals not yet on the sequence; a candidate next portal is kept if it survives clipping
// by the planes that separate the (clipped) source portal from the last portal passed,
// through an edge of one and a vertex of the other. Every line through all portals of a
// sequence lies on the kept side of each such plane, so a sector that some segment from the
// source sector reaches through portals is in the set (the set is conservative; it may
// hold sectors that no line reaches). With PvsOptions::stabbing_lines, each sequence that
// survives the clips must also pass Teller's stabbing-line LP on its unclipped portals
// (predicates/stabbing_lines.hpp): exact, and still conservative, since a line through
// every portal is a point of the LP's cone; the set can only shrink.
//
// Precision: every decision is side_of_plane of three stored points (orient3d), exact in
// every kernel with exact predicates on the points as stored; the clipped portals' cut
// points are constructions (geom/cut.hpp), exact under exact kernels, rounded otherwise,
// so under float or double a clipped portal may shrink and a visible sector go missing
// (`missed-visible`, measured by the `pvs` op). The stabbing-line LP decides exactly on the
// unclipped portals' stored coordinates (k.to_rational), in every kernel.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/portal/sectors.hpp>
#include <sightline/predicates/error.hpp>
#include <sightline/predicates/stabbing_lines.hpp>
#include <sightline/predicates/sign.hpp>

namespace sightline {

struct PvsOptions {
  std::size_t max_sequences = 1'000'000;  // portal sequences tried per source sector
  // Also require a stabbing line through the sequence's portals (Teller's LP): a tighter,
  // still conservative set, at the cost of an exact LP per sequence that survives the clips.
  bool stabbing_lines = false;
};

// A portal sequence that passed the test, as the PVS keeps it: the portals crossed and the
// sectors entered (first first), the first portal clipped to the near side of the last's
// plane (`source`) and the last portal clipped by the separating planes (`target`): the
// part of it that lines through every portal of the sequence may cross.
template <class FT>
struct KeptSequence {
  std::vector<std::size_t> portals, sectors;
  Polygon3<FT> source, target;
};

template <class FT>
using SequenceVisitor = std::function<void(const KeptSequence<FT>&)>;

struct PvsResult {
  std::vector<bool> visible;  // per sector: in the set
  std::size_t sequences = 0;  // portal sequences tried
  std::size_t depth = 0;      // the longest sequence kept
  std::size_t stabbing_rejected = 0;  // sequences the clips kept and the stabbing-line LP refuted
};

namespace detail {

// A portal crossed from sector `from` into sector `to`; `forward` is the side of its
// plane that `to` lies on.
struct PortalStep {
  std::size_t portal, to;
  Sign forward;
};

template <Kernel K>
class PortalFlow {
 public:
  using FT = typename K::FT;
  PortalFlow(const K& k, const Sectors<K>& s, const PvsOptions& o, SequenceVisitor<FT> visit = {}) : k_(k), s_(s), o_(o), visit_(std::move(visit)) {}

  PvsResult run(std::size_t source) {
    if (source >= s_.sectors().size())
      throw Error(ErrorCode::bad_argument, "sector " + std::to_string(source) + " does not exist (" + std::to_string(s_.sectors().size()) + " sectors)");
    r_.visible.assign(s_.sectors().size(), false);
    on_stack_.assign(s_.sectors().size(), false);
    r_.visible[source] = true;
    on_stack_[source] = true;
    for (const PortalStep& p : steps(source)) {
      if (on_stack_[p.to]) continue;
      count();
      mark(p.to, 1);
      const Polygon3<FT>& poly = s_.portals()[p.portal].polygon;
      push(p, poly, poly);
      on_stack_[p.to] = true;
      chain_.assign(1, p);
      flow(p.to, poly, plane(p), nullptr, 2);
      on_stack_[p.to] = false;
      pop();
    }
    return r_;
  }

 private:
  struct Oriented {
    const SectorPlane<FT>* plane;
    Sign forward;
  };

  Oriented plane(const PortalStep& p) const { return {&s_.planes()[s_.portals()[p.portal].plane], p.forward}; }

  std::vector<PortalStep> steps(std::size_t sector) const {
    std::vector<PortalStep> out;
    for (std::size_t i : s_.sector_portals()[sector]) {
      const Portal<FT>& p = s_.portals()[i];
      out.push_back(p.back == sector ? PortalStep{i, p.front, Sign::positive} : PortalStep{i, p.back, Sign::negative});
    }
    return out;
  }

  void count() {
    if (++r_.sequences > o_.max_sequences)
      throw Error(ErrorCode::limit_exceeded, "pvs: more than " + std::to_string(o_.max_sequences) + " portal sequences from one sector");
  }
  void mark(std::size_t sector, std::size_t depth) {
    r_.visible[sector] = true;
    r_.depth = std::max(r_.depth, depth);
  }
  // The sequence so far, for the visitor only.
  void push(const PortalStep& p, const Polygon3<FT>& src, const Polygon3<FT>& target) {
    if (!visit_) return;
    kept_.portals.push_back(p.portal), kept_.sectors.push_back(p.to);
    kept_.source = src, kept_.target = target;
    visit_(kept_);
  }
  void pop() {
    if (!visit_) return;
    kept_.portals.pop_back(), kept_.sectors.pop_back();
  }

  static Sign flip(Sign s) { return s == Sign::positive ? Sign::negative : s == Sign::negative ? Sign::positive : Sign::zero; }

  // Clips `target` by the planes through an edge of `source` and a vertex of `pass` that
  // have all of `source` on one side and all of `pass` on the other: a line through both
  // continues on pass's side, so the target keeps that closed side. Called with the roles
  // swapped too (planes through an edge of the pass).
  Polygon3<FT> clip_to_separators(const Polygon3<FT>& source, const Polygon3<FT>& pass, Polygon3<FT> target, bool pass_has_edge) const {
    const Polygon3<FT>& edged = pass_has_edge ? pass : source;
    const Polygon3<FT>& pointed = pass_has_edge ? source : pass;
    std::vector<Sign> signs;
    for (std::size_t i = 0; i < edged.size() && !target.empty(); ++i) {
      const Point3<FT>& a = edged[i];
      const Point3<FT>& b = edged[(i + 1) % edged.size()];
      for (const Point3<FT>& c : pointed) {
        if (collinear3(k_, a, b, c)) continue;
        const SectorPlane<FT> h = plane_through<K>(a, b, c);
        // Where the edged and pointed polygons lie (they touch the plane at a, b and c).
        Sign edged_side = Sign::zero, pointed_side = Sign::zero;
        bool separates = true;
        for (const auto& p : edged) {
          const Sign s = k_.side_of_plane(h.through, p);
          if (s == Sign::zero) continue;
          if (edged_side == Sign::zero) edged_side = s;
          else if (s != edged_side) separates = false;
        }
        for (const auto& p : pointed) {
          const Sign s = k_.side_of_plane(h.through, p);
          if (s == Sign::zero) continue;
          if (pointed_side == Sign::zero) pointed_side = s;
          else if (s != pointed_side) separates = false;
        }
        if (!separates || edged_side == pointed_side) continue;
        // The side of the pass (away from the source): the source's side flipped when
        // known, else the pass's own side.
        const Sign source_side = pass_has_edge ? pointed_side : edged_side;
        const Sign pass_side = pass_has_edge ? edged_side : pointed_side;
        const Sign keep = source_side != Sign::zero ? flip(source_side) : pass_side;
        if (keep == Sign::zero) continue;  // both in the plane: no separation
        signs.resize(target.size());
        for (std::size_t v = 0; v < target.size(); ++v) signs[v] = k_.side_of_plane(h.through, target[v]);
        target = keep_side(k_, h.equation, target, signs, keep);
        if (target.empty()) break;
      }
    }
    return target;
  }

  // In `sector`, reached through the sequence whose first portal (clipped) is `source`
  // (plane `sp`) and whose last portal (clipped) is `pass` (null at the second step).
  void flow(std::size_t sector, const Polygon3<FT>& source, Oriented sp, const Polygon3<FT>* pass, std::size_t depth) {
    for (const PortalStep& p : steps(sector)) {
      if (on_stack_[p.to]) continue;  // a line enters a convex sector once
      count();
      Polygon3<FT> src, target;
      if (!step(source, sp, pass, p, src, target)) continue;
      chain_.push_back(p);
      if (o_.stabbing_lines && !stabbed(chain_)) {
        ++r_.stabbing_rejected;
        chain_.pop_back();
        continue;
      }
      mark(p.to, depth);
      push(p, src, target);
      on_stack_[p.to] = true;
      flow(p.to, src, sp, &target, depth + 1);
      on_stack_[p.to] = false;
      pop();
      chain_.pop_back();
    }
  }

  // A portal as the LP takes it: its stored polygon in rationals, and its plane's normal
  // (q - p) x (r - p) turned to the side the sequence goes to.
  stabbing::Portal lp_portal(const PortalStep& p) const {
    auto q = [&](const Point3<FT>& v) { return stabbing::Point{k_.to_rational(v.x), k_.to_rational(v.y), k_.to_rational(v.z)}; };
    stabbing::Portal out;
    for (const auto& v : s_.portals()[p.portal].polygon) out.polygon.push_back(q(v));
    const auto& t = s_.planes()[s_.portals()[p.portal].plane].through;
    const auto a = q(t.p), b = q(t.q), c = q(t.r);
    out.forward = stabbing::detail::cross(stabbing::detail::sub(b, a), stabbing::detail::sub(c, a));
    if (p.forward == Sign::negative)
      for (auto& x : out.forward) x = -x;
    return out;
  }

 public:
  // Whether some line passes through every portal of `chain` in its direction (Teller's
  // LP; false proves none does).
  bool stabbed(const std::vector<PortalStep>& chain) const {
    std::vector<stabbing::Portal> lp;
    for (const PortalStep& p : chain) lp.push_back(lp_portal(p));
    return stabbing::stabbing_cone_nonempty(lp);
  }

  // One step of a sequence: the candidate portal `p` clipped to the lines through the
  // source and the last pass (`target`), and the source behind p (`src`); false when
  // either is empty.
  bool step(const Polygon3<FT>& source, Oriented sp, const Polygon3<FT>* pass, const PortalStep& p, Polygon3<FT>& src,
            Polygon3<FT>& target) const {
    const Oriented tp = plane(p);
    // The target beyond the source's plane, the source behind the target's plane.
    target = clip_to_plane(k_, *sp.plane, s_.portals()[p.portal].polygon, sp.forward);
    if (target.empty()) return false;
    src = clip_to_plane(k_, *tp.plane, source, flip(tp.forward));
    if (src.empty()) return false;
    if (pass) {
      target = clip_to_separators(src, *pass, std::move(target), false);
      if (target.empty()) return false;
      target = clip_to_separators(src, *pass, std::move(target), true);
      if (target.empty()) return false;
    }
    return true;
  }

  // Whether the sequence of portals (indices into portals(), each leaving the sector the
  // previous one entered, the first leaving `source`) passes the test.
  bool sequence_passes(std::size_t source, const std::vector<std::size_t>& portals) const {
    std::size_t at = source;
    std::vector<PortalStep> chain;
    for (std::size_t i : portals) {
      if (i >= s_.portals().size()) throw Error(ErrorCode::bad_argument, "portal " + std::to_string(i) + " does not exist");
      const Portal<FT>& p = s_.portals()[i];
      if (p.back != at && p.front != at)
        throw Error(ErrorCode::bad_argument, "portal " + std::to_string(i) + " does not leave sector " + std::to_string(at));
      chain.push_back(p.back == at ? PortalStep{i, p.front, Sign::positive} : PortalStep{i, p.back, Sign::negative});
      at = chain.back().to;
    }
    if (chain.size() < 2) return !chain.empty();
    Polygon3<FT> source_poly = s_.portals()[chain[0].portal].polygon, pass_poly;
    const Oriented sp = plane(chain[0]);
    for (std::size_t i = 1; i < chain.size(); ++i) {
      Polygon3<FT> src, target;
      if (!step(source_poly, sp, i == 1 ? nullptr : &pass_poly, chain[i], src, target)) return false;
      source_poly = std::move(src), pass_poly = std::move(target);
    }
    return !o_.stabbing_lines || stabbed(chain);
  }

 private:
  const K& k_;
  const Sectors<K>& s_;
  PvsOptions o_;
  SequenceVisitor<FT> visit_;
  KeptSequence<FT> kept_;
  PvsResult r_;
  std::vector<bool> on_stack_;
  std::vector<PortalStep> chain_;  // the portals of the sequence being followed
};

}  // namespace detail

// The conservative PVS of sector `source` (Error(bad_argument) for a sector that does not
// exist, Error(limit_exceeded) beyond options.max_sequences portal sequences).
template <Kernel K>
PvsResult potentially_visible_sectors(const K& k, const Sectors<K>& sectors, std::size_t source, const PvsOptions& options = {}) {
  return detail::PortalFlow<K>(k, sectors, options).run(source);
}

// The same, calling `visit` with every sequence kept, in the order the search keeps them
// (depth first): what `sightline pvs` draws as each sequence's shrinking frustum.
template <Kernel K>
PvsResult potentially_visible_sectors(const K& k, const Sectors<K>& sectors, std::size_t source, const PvsOptions& options,
                                      SequenceVisitor<typename K::FT> visit) {
  return detail::PortalFlow<K>(k, sectors, options, std::move(visit)).run(source);
}

// Whether the portal sequence `portals` from sector `source` passes the same test (some
// line may pass through all of them); Error(bad_argument) for a sequence that is not a
// path of portals from `source`.
template <Kernel K>
bool portal_sequence_passes(const K& k, const Sectors<K>& sectors, std::size_t source, const std::vector<std::size_t>& portals,
                            const PvsOptions& options = {}) {
  return detail::PortalFlow<K>(k, sectors, options).sequence_passes(source, portals);
}

}  // namespace sightline
