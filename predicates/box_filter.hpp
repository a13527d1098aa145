// A conservative ray/box filter in binary64: a 4-wide bounding volume hierarchy over
// double boxes, built by binned SAH, traversed in order with a slab test on four boxes at a
// time (AVX2 when the processor has it, else SSE2, else scalar: SimdPath), and a box test
// that never rejects a box the exact ray crosses. It decides nothing about the geometry
// inside a box: it only says which boxes cannot be crossed, so every kernel's BVH
// (geom/ray/bvh.hpp) runs it on boxes and rays rounded outward to doubles
// (geom/kernel/enclosure.hpp), and its leaves hand the primitives to the kernel's own exact
// or rounded tests.
//
// Inputs are enclosures [lo, hi] of exact values (lo <= x <= hi, both doubles). The filter
// first brings every number into a range where its arithmetic has only relative errors:
//   box coordinates and origins: 0 or magnitude in [2^-500, 2^500] (a box bound outside
//     is rounded outward: below 2^-500 to 0 or -+2^-500, above 2^500 to -+inf or -+2^500;
//     an origin beyond 2^500 leaves the ray unfiltered: every box passes);
//   directions: magnitude in [2^-400, 2^400], else the axis constrains nothing.
// Every such double is a multiple of 2^-552, so a nonzero difference of two of them has
// magnitude >= 2^-552, and times |1/d| >= 2^-401 it is >= 2^-953: no product underflows,
// and none overflows (|difference| <= 2^501, |1/d| <= 2^400).
//
// The slab test (Kay-Kajiya, with the error bound of pbrt-v4 section 6.8.2 and Ize's
// robust traversal, JCGT 2013, re-derived for interval inputs). On axis a with d > 0 the
// exact ray o + t d (t in (0, tmax)) is inside the slab [lo, hi] for t in [tn_a, tf_a],
// tn_a = (lo - o) / d >= (lo - o.hi) / d and tf_a = (hi - o) / d <= (hi - o.lo) / d (for
// d < 0 the roles of lo and hi, and of o.lo and o.hi, swap; the signs keep the same
// inequalities). The filter computes t~ = fl(fl(b - o') * fl(1 / d')), d' an end of d's
// enclosure (adjacent normal doubles, so d = d' (1 + e), |e| <= 2u):
//   t~ = X (1 + e1)(1 + e2)(1 + e3)(1 + e),  X = (b - o') / d,  each |ei| <= u = 2^-53,
// so X = t~ / P with |P - 1| <= c = 6u (5u + O(u^2)). With N = max(0, max_a tn~_a) and
// F = min_a tf~_a (NaN terms, from 0 * inf, are skipped), and the exact entry and exit
// TN = max_a tn_a, TF = min_a tf_a:
//   max(TN, 0) >= N / (1 + c)  (the axis that gave N, when N > 0; trivially when N = 0),
//   TF <= F / (1 - c) when F >= 0, and TF < 0 when F < 0.
// The exact ray crosses the box only if max(TN, 0) <= TF and TN < tmax, hence only if
//   N <= F (1 + c) / (1 - c)   and   N <= tmax (1 + c).
// The filter tests N <= min(fl(F K), L) with K = 1 + 2^-48 = 1 + 32u and the limit
// L = fl(tmax.hi K): fl(F K) >= F K (1 - u) >= F (1 + 30u) >= F (1 + c) / (1 - c) for F >= 0,
// and fl(F K) < 0 <= N for F < 0 (rejected, rightly); likewise L >= tmax (1 + c). A
// direction component that is exactly zero uses 1/d = +inf: (lo - o.hi) * inf is +inf
// (reject) exactly when lo > o.hi >= o, -inf or NaN (no constraint) otherwise, and the
// same for the exit. So a box is rejected only when the exact ray misses it.
// tests/predicates/box_filter_test.cpp shrinks K to 1 and sees rays through box corners
// and edges rejected; tests/geom/ray/bvh_test.cpp then sees wrong first hits.
//
// Slack. A kernel whose triangle test rounds effectively tests a slightly moved ray (the
// watertight shear is rounded), which may hit a triangle whose box the exact ray just
// misses. make_ray therefore takes a relative slack w >= 0 (0 for exact constructions) and
// tests N (1 - w) <= F (1 + w) and N (1 - w) <= tmax: K becomes (1 + 2^-48) (1 + w) / (1 - w),
// rounded up by a further 2^-50 (w < 1/4; a larger slack leaves the ray unfiltered).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// AVX2 is compiled in per function (target attribute) and chosen at run time.
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define SIGHTLINE_BOXFILTER_AVX2 1
#include <immintrin.h>
#endif

#include <sightline/predicates/sign.hpp>

namespace sightline::boxfilter {

// An exact number x known as lo <= x <= hi.
struct Enclosure {
  double lo, hi;
};

// The smallest enclosure of three enclosures (a triangle's extent on one axis).
inline Enclosure hull(const Enclosure& a, const Enclosure& b, const Enclosure& c) noexcept {
  return {std::min({a.lo, b.lo, c.lo}), std::max({a.hi, b.hi, c.hi})};
}

// A closed box lo <= x <= hi, coordinate by coordinate.
struct Box {
  std::array<double, 3> lo, hi;
};

inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr double coordinate_max = 0x1p500, coordinate_min = 0x1p-500;
inline constexpr double direction_max = 0x1p400, direction_min = 0x1p-400;
inline constexpr double widen = 1.0 + 0x1p-48;  // K in the header comment, without slack

namespace detail {

// A lower bound of an enclosure's low end inside the working range (header comment).
inline double lower_bound(double lo) noexcept {
  if (std::isnan(lo)) return -inf;
  const double a = std::fabs(lo);
  if (a > coordinate_max) return lo < 0 ? -inf : coordinate_max;
  if (a < coordinate_min && lo != 0.0) return lo < 0 ? -coordinate_min : 0.0;
  return lo;
}
inline double upper_bound(double hi) noexcept {
  if (std::isnan(hi)) return inf;
  const double a = std::fabs(hi);
  if (a > coordinate_max) return hi > 0 ? inf : -coordinate_max;
  if (a < coordinate_min && hi != 0.0) return hi > 0 ? coordinate_min : 0.0;
  return hi;
}

}  // namespace detail

// A box from the enclosures of its extent on each axis, brought into the working range.
inline Box make_box(const Enclosure& x, const Enclosure& y, const Enclosure& z) noexcept {
  return {{detail::lower_bound(x.lo), detail::lower_bound(y.lo), detail::lower_bound(z.lo)},
          {detail::upper_bound(x.hi), detail::upper_bound(y.hi), detail::upper_bound(z.hi)}};
}

// A ray prepared for the slab test: per axis the origin bound used for the entry and the
// exit, the rounded reciprocal of the direction (+inf for d = 0, NaN for "no constraint"),
// which box bound is the entry (1: hi, when d < 0), and the limit L on the parameter.
struct Ray {
  std::array<double, 3> o_near, o_far, inv;
  std::array<int, 3> near_hi;
  double widen;  // K, with the slack
  double limit;
};

// Bounds the ray's parameter by t (t.hi from now on; the limit only shrinks).
inline void limit(Ray& r, const Enclosure& t) noexcept {
  const double h = t.hi;
  double l;
  if (!(h > 0)) l = 0.0;                      // no t in (0, tmax): only boxes entered at 0 pass
  else if (h > 0x1p900) l = inf;              // beyond every parameter the filter computes
  else if (h < 0x1p-1000) l = 0x1p-1000;      // below every nonzero parameter (>= 2^-953)
  else l = h * r.widen;
  r.limit = std::min(r.limit, l);
}

// o, d: enclosures of the exact origin and direction (each equal or adjacent doubles, as
// geom/kernel/enclosure.hpp makes them); sd: the exact signs of d; slack: w (see above).
inline Ray make_ray(const std::array<Enclosure, 3>& o, const std::array<Enclosure, 3>& d, const std::array<Sign, 3>& sd,
                    double slack = 0.0) noexcept {
  Ray r{};
  r.limit = inf;
  bool filtered = slack >= 0 && slack < 0.25;
  r.widen = filtered ? widen * ((1.0 + slack) / (1.0 - slack)) * (1.0 + 0x1p-50) : inf;
  for (int a = 0; a < 3; ++a) {
    const double olo = detail::lower_bound(o[a].lo), ohi = detail::upper_bound(o[a].hi);
    if (std::isinf(olo) || std::isinf(ohi)) filtered = false;
    const bool neg = sd[a] == Sign::negative;
    r.near_hi[a] = neg ? 1 : 0;
    r.o_near[a] = neg ? olo : ohi;
    r.o_far[a] = neg ? ohi : olo;
    if (sd[a] == Sign::zero) {
      r.inv[a] = inf;
      continue;
    }
    // An end of the enclosure, when both ends are normal doubles of the working range and
    // of d's sign (adjacent doubles: relative distance <= 2u).
    const double lo = std::fabs(neg ? d[a].hi : d[a].lo), hi = std::fabs(neg ? d[a].lo : d[a].hi);
    const bool sign_ok = neg ? d[a].hi < 0 : d[a].lo > 0;
    if (sign_ok && lo >= direction_min && hi <= direction_max)
      r.inv[a] = 1.0 / d[a].lo;
    else
      r.inv[a] = std::numeric_limits<double>::quiet_NaN();
  }
  if (!filtered)
    for (int a = 0; a < 3; ++a) r.inv[a] = std::numeric_limits<double>::quiet_NaN();
  return r;
}

// Four boxes, structure of arrays: b[2a][i] the low bound on axis a of child i, b[2a + 1]
// the high one; child i is an inner node (count 0, ref its index), a leaf (count > 0, ref
// its first primitive in the order), or empty (count 0, ref `none`, an empty box).
struct alignas(32) Node4 {
  double b[6][4];
  std::uint32_t ref[4];
  std::uint32_t count[4];
};
inline constexpr std::uint32_t none = 0xffffffffu;

// Which instructions the slab test runs on: a scalar loop (always available, and the
// reference of the others), SSE2 (two doubles per register, every x86-64) or AVX2 (four,
// chosen at run time when the processor has it). All three compute the same roundings in
// the same order (no fused multiply-add: the build has -ffp-contract=off and no FMA
// target), so they give bit-identical entries and masks, and the bound above holds for each.
enum class SimdPath { scalar, sse2, avx2 };

// Whether this build and this processor can run the path.
inline bool simd_path_available(SimdPath p) noexcept {
  switch (p) {
    case SimdPath::scalar: return true;
    case SimdPath::sse2:
#if defined(__SSE2__)
      return true;
#else
      return false;
#endif
    case SimdPath::avx2:
#if defined(SIGHTLINE_BOXFILTER_AVX2)
      // libgcc's and compiler-rt's check include the OS's saving of the ymm registers (XCR0).
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

// The fastest available path, decided once.
inline SimdPath best_simd_path() noexcept {
  static const SimdPath best = simd_path_available(SimdPath::avx2)   ? SimdPath::avx2
                               : simd_path_available(SimdPath::sse2) ? SimdPath::sse2
                                                                     : SimdPath::scalar;
  return best;
}

// The slab test on the four boxes of a node, one class per path: made once per ray (the
// ray's numbers broadcast into registers for the whole traversal), then called on each node
// with the current limit. Bit i of the result is set when child i may be crossed (tn[i] is
// then its entry bound N). Each keeps a NaN term out of the maximum and the minimum (the
// header comment) in its own way.
class ScalarTest4 {
 public:
  explicit ScalarTest4(const Ray& r) noexcept : r_(r) {}
  unsigned operator()(const Node4& n, double limit, double* tn) const noexcept {
    unsigned mask = 0;
    for (int i = 0; i < 4; ++i) {
      double near = 0.0, far = inf;
      for (int a = 0; a < 3; ++a) {
        const double t0 = (n.b[2 * a + r_.near_hi[a]][i] - r_.o_near[a]) * r_.inv[a];
        const double t1 = (n.b[2 * a + 1 - r_.near_hi[a]][i] - r_.o_far[a]) * r_.inv[a];
        near = t0 > near ? t0 : near;  // a NaN term is skipped
        far = t1 < far ? t1 : far;
      }
      far = far * r_.widen;
      far = far < limit ? far : limit;  // as _mm_min_pd(far, limit)
      tn[i] = near;
      mask |= static_cast<unsigned>(near <= far) << i;
    }
    return mask;
  }

 private:
  const Ray& r_;
};

#if defined(__SSE2__)
class Sse2Test4 {
 public:
  explicit Sse2Test4(const Ray& r) noexcept : k_(_mm_set1_pd(r.widen)) {
    for (int a = 0; a < 3; ++a) {
      near_[a] = 2 * a + r.near_hi[a], far_[a] = 2 * a + 1 - r.near_hi[a];
      on_[a] = _mm_set1_pd(r.o_near[a]), of_[a] = _mm_set1_pd(r.o_far[a]), iv_[a] = _mm_set1_pd(r.inv[a]);
    }
  }
  [[gnu::always_inline]] unsigned operator()(const Node4& n, double limit, double* tn) const noexcept {
    __m128d n0 = _mm_setzero_pd(), n1 = _mm_setzero_pd();
    __m128d f0 = _mm_set1_pd(inf), f1 = f0;
    for (int a = 0; a < 3; ++a) {
      const double* bn = n.b[near_[a]];
      const double* bf = n.b[far_[a]];
      // max/min return their second operand when either is NaN: a NaN term is skipped.
      n0 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(_mm_load_pd(bn), on_[a]), iv_[a]), n0);
      n1 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(_mm_load_pd(bn + 2), on_[a]), iv_[a]), n1);
      f0 = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(_mm_load_pd(bf), of_[a]), iv_[a]), f0);
      f1 = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(_mm_load_pd(bf + 2), of_[a]), iv_[a]), f1);
    }
    const __m128d l = _mm_set1_pd(limit);
    f0 = _mm_min_pd(_mm_mul_pd(f0, k_), l);
    f1 = _mm_min_pd(_mm_mul_pd(f1, k_), l);
    _mm_storeu_pd(tn, n0);
    _mm_storeu_pd(tn + 2, n1);
    return static_cast<unsigned>(_mm_movemask_pd(_mm_cmple_pd(n0, f0)) | (_mm_movemask_pd(_mm_cmple_pd(n1, f1)) << 2));
  }

 private:
  int near_[3], far_[3];
  __m128d on_[3], of_[3], iv_[3], k_;
};
#endif

#if defined(SIGHTLINE_BOXFILTER_AVX2)
// The SSE2 test with the four boxes in one register. Not always_inline: GCC and clang refuse
// to force an AVX2 function into one compiled without it, and inline these anyway once the
// traversal that calls them has been inlined into its AVX2 entry (Hierarchy::traverse_avx2).
class Avx2Test4 {
 public:
  [[gnu::target("avx2")]] explicit Avx2Test4(const Ray& r) noexcept : k_(_mm256_set1_pd(r.widen)) {
    for (int a = 0; a < 3; ++a) {
      near_[a] = 2 * a + r.near_hi[a], far_[a] = 2 * a + 1 - r.near_hi[a];
      on_[a] = _mm256_set1_pd(r.o_near[a]), of_[a] = _mm256_set1_pd(r.o_far[a]), iv_[a] = _mm256_set1_pd(r.inv[a]);
    }
  }
  [[gnu::target("avx2")]] unsigned operator()(const Node4& n, double limit, double* tn) const noexcept {
    __m256d nr = _mm256_setzero_pd(), fr = _mm256_set1_pd(inf);
    for (int a = 0; a < 3; ++a) {
      // As in SSE2: max/min return their second operand when either is NaN.
      nr = _mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_load_pd(n.b[near_[a]]), on_[a]), iv_[a]), nr);
      fr = _mm256_min_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_load_pd(n.b[far_[a]]), of_[a]), iv_[a]), fr);
    }
    fr = _mm256_min_pd(_mm256_mul_pd(fr, k_), _mm256_set1_pd(limit));
    _mm256_storeu_pd(tn, nr);
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(nr, fr, _CMP_LE_OS)));  // _mm_cmple_pd's predicate
  }

 private:
  int near_[3], far_[3];
  __m256d on_[3], of_[3], iv_[3], k_;
};

[[gnu::target("avx2")]] inline unsigned test4_avx2(const Node4& n, const Ray& r, double* tn) noexcept {
  return Avx2Test4(r)(n, r.limit, tn);
}
#endif

// The slab test on one node by the given path (which must be available).
inline unsigned test4(const Node4& n, const Ray& r, double* tn, SimdPath path = best_simd_path()) noexcept {
  switch (path) {
#if defined(SIGHTLINE_BOXFILTER_AVX2)
    case SimdPath::avx2: return test4_avx2(n, r, tn);
#endif
#if defined(__SSE2__)
    case SimdPath::sse2: return Sse2Test4(r)(n, r.limit, tn);
#endif
    default: return ScalarTest4(r)(n, r.limit, tn);
  }
}

// The slab test on one box (the same arithmetic as test4).
inline bool test(const Box& b, const Ray& r, SimdPath path = best_simd_path()) noexcept {
  Node4 n{};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) n.b[2 * a][i] = b.lo[a], n.b[2 * a + 1][i] = b.hi[a];
  double tn[4];
  return (test4(n, r, tn, path) & 1u) != 0;
}

// The hierarchy. Any split is correct (the filter only prunes boxes the ray misses); the
// binned SAH (16 bins on the centroids, all three axes, Wald 2007) makes it fast, two
// binary splits per 4-wide node (as Embree's BVH4 builder does), leaves of at most
// leaf_size primitives, and an object-median split where the centroids coincide or the
// tree gets deep (which bounds the depth, so the traversal stack suffices).
class Hierarchy {
 public:
  static constexpr std::size_t leaf_size = 4;

  Hierarchy() = default;
  explicit Hierarchy(const std::vector<Box>& boxes) { build(boxes); }

  std::size_t node_count() const noexcept { return nodes_.size(); }
  const std::vector<std::uint32_t>& order() const noexcept { return order_; }

  // Calls visit(j) for every position j in the order (order()[j] is the primitive) of every
  // leaf whose box the ray may cross, nearer boxes first (by their entry bound), re-reading
  // r.limit so that a first-hit search can shrink it from inside visit; visit returns false
  // to stop. A leaf's primitives are consecutive positions.
  template <class Visit>
  void traverse(const Ray& r, Visit&& visit) const {
    traverse(r, visit, best_simd_path());
  }
  // The same by the given slab-test path (which must be available; tests compare them).
  template <class Visit>
  void traverse(const Ray& r, Visit&& visit, SimdPath path) const {
    switch (path) {
#if defined(SIGHTLINE_BOXFILTER_AVX2)
      case SimdPath::avx2: return traverse_avx2(r, visit);
#endif
#if defined(__SSE2__)
      case SimdPath::sse2: return traverse_with(r, visit, Sse2Test4(r));
#endif
      default: return traverse_with(r, visit, ScalarTest4(r));
    }
  }

 private:
#if defined(SIGHTLINE_BOXFILTER_AVX2)
  // The traversal compiled for AVX2 (traverse_with and the slab test inlined into it).
  template <class Visit>
  [[gnu::target("avx2")]] void traverse_avx2(const Ray& r, Visit& visit) const {
    traverse_with(r, visit, Avx2Test4(r));
  }
#endif

  template <class Visit, class Test4>
  [[gnu::always_inline]] void traverse_with(const Ray& r, Visit& visit, const Test4& test_node) const {
    if (nodes_.empty()) return;
    struct Entry {
      std::uint32_t ref, count;
      double t;
    };
    Entry stack[stack_size];
    int top = 0;
    stack[top++] = {0, 0, 0.0};
    while (top > 0) {
      const Entry e = stack[--top];
      if (!(e.t <= r.limit)) continue;
      if (e.count > 0) {
        for (std::uint32_t i = 0; i < e.count; ++i)
          if (!visit(static_cast<std::size_t>(e.ref + i))) return;
        continue;
      }
      const Node4& n = nodes_[e.ref];
      alignas(32) double tn[4];
      unsigned mask = test_node(n, r.limit, tn);
      // The crossed children, pushed farthest first so that the nearest is popped next.
      Entry hit[4];
      int h = 0;
      while (mask) {
        const int i = __builtin_ctz(mask);
        mask &= mask - 1;
        Entry c{n.ref[i], n.count[i], tn[i]};
        if (c.count == 0) __builtin_prefetch(&nodes_[c.ref]);  // its boxes are tested soon
        int j = h++;
        for (; j > 0 && hit[j - 1].t < c.t; --j) hit[j] = hit[j - 1];
        hit[j] = c;
      }
      for (int j = 0; j < h; ++j) stack[top++] = hit[j];
    }
  }

  // Binary depth <= max_depth + log2(n) <= 80 gives a 4-wide depth <= 40 and at most three
  // siblings waiting per level.
  static constexpr int max_depth = 48;
  static constexpr int stack_size = 4 * 64;
  static constexpr int bins = 16;

  struct Range {
    std::size_t first, last;
    Box box;
  };

  static Box empty() { return {{inf, inf, inf}, {-inf, -inf, -inf}}; }
  static void grow(Box& b, const Box& x) {
    for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], x.lo[a]), b.hi[a] = std::max(b.hi[a], x.hi[a]);
  }
  static double clamp(double x) { return std::clamp(x, -coordinate_max, coordinate_max); }
  // Half the surface area, of the box clamped to the working range (a heuristic only).
  static double area(const Box& b) {
    double e[3];
    for (int a = 0; a < 3; ++a) e[a] = std::max(0.0, clamp(b.hi[a]) - clamp(b.lo[a]));
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  }
  double centroid(std::size_t prim, int a) const { return 0.5 * (clamp(boxes_[prim].lo[a]) + clamp(boxes_[prim].hi[a])); }

  Box bound(std::size_t first, std::size_t last) const {
    Box b = empty();
    for (std::size_t i = first; i < last; ++i) grow(b, boxes_[order_[i]]);
    return b;
  }

  // Splits [first, last) in two by the binned SAH; returns the first index of the right part.
  std::size_t split(std::size_t first, std::size_t last, int depth) {
    double cmin[3] = {inf, inf, inf}, cmax[3] = {-inf, -inf, -inf};
    for (std::size_t i = first; i < last; ++i)
      for (int a = 0; a < 3; ++a) {
        const double c = centroid(order_[i], a);
        cmin[a] = std::min(cmin[a], c), cmax[a] = std::max(cmax[a], c);
      }
    int best_axis = -1, best_bin = 0;
    double best_cost = inf;
    if (depth < max_depth) {
      for (int a = 0; a < 3; ++a) {
        const double extent = cmax[a] - cmin[a];
        if (!(extent > 0)) continue;
        const double scale = bins * (1.0 - 0x1p-20) / extent;
        Box bb[bins];
        std::size_t cnt[bins] = {};
        for (int j = 0; j < bins; ++j) bb[j] = empty();
        for (std::size_t i = first; i < last; ++i) {
          const std::size_t p = order_[i];
          const int j = std::clamp(static_cast<int>((centroid(p, a) - cmin[a]) * scale), 0, bins - 1);
          ++cnt[j];
          grow(bb[j], boxes_[p]);
        }
        double right_area[bins];
        std::size_t right_count[bins];
        Box acc = empty();
        std::size_t n = 0;
        for (int j = bins - 1; j > 0; --j) {
          grow(acc, bb[j]);
          n += cnt[j];
          right_area[j] = area(acc), right_count[j] = n;
        }
        acc = empty();
        n = 0;
        for (int j = 0; j < bins - 1; ++j) {
          grow(acc, bb[j]);
          n += cnt[j];
          if (n == 0 || right_count[j + 1] == 0) continue;
          const double cost = area(acc) * static_cast<double>(n) + right_area[j + 1] * static_cast<double>(right_count[j + 1]);
          if (cost < best_cost) best_cost = cost, best_axis = a, best_bin = j + 1;
        }
      }
    }
    if (best_axis < 0) return first + (last - first) / 2;  // object median (any order)
    const int a = best_axis;
    const double scale = bins * (1.0 - 0x1p-20) / (cmax[a] - cmin[a]);
    const auto mid = std::partition(order_.begin() + static_cast<std::ptrdiff_t>(first), order_.begin() + static_cast<std::ptrdiff_t>(last),
                                    [&](std::uint32_t p) {
                                      return std::clamp(static_cast<int>((centroid(p, a) - cmin[a]) * scale), 0, bins - 1) < best_bin;
                                    });
    return static_cast<std::size_t>(mid - order_.begin());
  }

  // Builds the 4-wide node of [first, last) (more than leaf_size primitives, or the root).
  std::uint32_t build_node(std::size_t first, std::size_t last, int depth) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Range r[4];
    int n = 1;
    r[0] = {first, last, bound(first, last)};
    int splits = 0;
    while (n < 4) {
      // Split the child of largest area that is still too big for a leaf.
      int pick = -1;
      double best = -1;
      for (int i = 0; i < n; ++i)
        if (r[i].last - r[i].first > leaf_size && area(r[i].box) > best) best = area(r[i].box), pick = i;
      if (pick < 0) break;
      const std::size_t m = split(r[pick].first, r[pick].last, depth + splits);
      r[n] = {m, r[pick].last, bound(m, r[pick].last)};
      r[pick] = {r[pick].first, m, bound(r[pick].first, m)};
      ++n, ++splits;
    }
    Node4 node{};
    for (int i = 0; i < 4; ++i) {
      const Box b = i < n ? r[i].box : empty();
      for (int a = 0; a < 3; ++a) node.b[2 * a][i] = b.lo[a], node.b[2 * a + 1][i] = b.hi[a];
      node.ref[i] = none;
      node.count[i] = 0;
    }
    for (int i = 0; i < n; ++i) {
      const std::size_t count = r[i].last - r[i].first;
      if (count <= leaf_size) {
        node.ref[i] = static_cast<std::uint32_t>(r[i].first);
        node.count[i] = static_cast<std::uint32_t>(count);
      } else {
        node.ref[i] = build_node(r[i].first, r[i].last, depth + 2);
      }
    }
    nodes_[index] = node;
    return index;
  }

  void build(const std::vector<Box>& boxes) {
    boxes_ = boxes;
    order_.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
    nodes_.clear();
    if (boxes.empty()) return;
    nodes_.reserve(boxes.size() / 2 + 1);
    build_node(0, boxes.size(), 0);
    boxes_.clear();
    boxes_.shrink_to_fit();
  }

  std::vector<Node4> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<Box> boxes_;  // the primitive boxes, while building
};

}  // namespace sightline::boxfilter
