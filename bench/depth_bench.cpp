// The depth buffer's speed targets (issue 12), as ratios measured in one run:
//
//   raster/filtered, raster/float   10^5 small triangles (about 2 pixels across) at 1024^2,
//                                   coverage by filtered (exact signs) or naive float edge
//                                   functions, depth in binary32 for both (the float32
//                                   compute path). Target: filtered / float <= 1.2.
//   hzb/hierarchical/N, hzb/flat/N  a 10^4-node BVH over 5,000 boxes behind a wall of
//                                   32 x 32 occluder tiles, one in N missing (N = 8, 64),
//                                   at 1024^2: the BVH descended,
//                                   each node's box queried hierarchically against the HZB
//                                   (a hidden node's subtree is skipped), against every
//                                   node's box tested pixel by pixel against the
//                                   full-resolution buffer. Target: flat / hierarchical >= 10.
//
// The table at the end gives the ratios of CPU times (docs/depth.md, "Speed").
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <sightline/geom/depth/hzb.hpp>
#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

namespace sightline {
namespace {

constexpr int kSide = 1024;
using Tri = std::array<std::array<double, 3>, 3>;

template <Kernel K>
RasterCamera<typename K::FT> axis_camera(const K& k) {
  const auto z = k.zero(), o = k.one();
  return {{z, z, z}, {o, z, z}, {z, o, z}, {z, z, -o}, o, o, kSide, kSide};
}

template <Kernel K>
Scene<typename K::FT> to_scene(const K& k, const std::vector<Tri>& tris) {
  Scene<typename K::FT> s;
  for (const auto& t : tris) {
    Polygon3<typename K::FT> p;
    for (const auto& v : t) p.push_back({k.number(v[0]), k.number(v[1]), k.number(v[2])});
    s.polygons.push_back(std::move(p));
  }
  return s;
}

// 10^5 triangles about two pixels across, anywhere in the frame, at distances 2 ... 10.
const std::vector<Tri>& small_triangles() {
  static const std::vector<Tri> tris = [] {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-1, 1), dist(2, 10), off(-2.0 / kSide, 2.0 / kSide);
    std::vector<Tri> out;
    for (int i = 0; i < 100000; ++i) {
      const double x = u(rng), y = u(rng), d = dist(rng);
      Tri t;
      for (auto& v : t) v = {(x + off(rng)) * d, (y + off(rng)) * d, -d};
      out.push_back(t);
    }
    return out;
  }();
  return tris;
}

template <Kernel K>
void bm_raster(benchmark::State& st) {
  const K k;
  const FloatKernel c;
  const auto scene = to_scene(k, small_triangles());
  const auto scene_c = to_scene(c, small_triangles());
  const RasterDepth<float> range{DepthEncoding::hyperbolic, 0.5f, 100.0f};
  RasterOptions options;
  options.max_work = std::size_t(1) << 30;
  std::size_t covered = 0;
  for (auto _ : st) {
    const RasterResult r = raster(k, c, scene, scene_c, axis_camera(k), axis_camera(c), range, k.number(0.5), UnroundedDepthStorage<FloatKernel>{c},
                                  options);
    covered = static_cast<std::size_t>(std::count_if(r.ids.begin(), r.ids.end(), [](long id) { return id >= 0; }));
    benchmark::DoNotOptimize(r.ids.data());
  }
  st.counters["covered_pixels"] = static_cast<double>(covered);
}

// ---- HZB against a BVH of boxes ----
using Box = std::array<std::array<double, 3>, 2>;

// A binary BVH over boxes, median split on the longer screen axis: written here because
// geom/ray/bvh.hpp's hierarchy traverses rays only (no box-predicate traversal).
struct BoxBvh {
  struct Node {
    Box box;
    int left = -1, right = -1;  // leaves: -1
  };
  std::vector<Node> nodes;
  int build(std::vector<Box>& boxes, std::size_t first, std::size_t last) {
    Box b = boxes[first];
    for (std::size_t i = first; i < last; ++i)
      for (int a = 0; a < 3; ++a) b[0][a] = std::min(b[0][a], boxes[i][0][a]), b[1][a] = std::max(b[1][a], boxes[i][1][a]);
    const int index = static_cast<int>(nodes.size());
    nodes.push_back({b, -1, -1});
    if (last - first > 1) {
      const int axis = b[1][0] - b[0][0] > b[1][1] - b[0][1] ? 0 : 1;
      const std::size_t mid = (first + last) / 2;
      std::nth_element(boxes.begin() + static_cast<long>(first), boxes.begin() + static_cast<long>(mid), boxes.begin() + static_cast<long>(last),
                       [axis](const Box& p, const Box& q) { return p[0][axis] + p[1][axis] < q[0][axis] + q[1][axis]; });
      const int l = build(boxes, first, mid), r = build(boxes, mid, last);
      nodes[static_cast<std::size_t>(index)].left = l, nodes[static_cast<std::size_t>(index)].right = r;
    }
    return index;
  }
};

// Six quads of a box, in kernel k.
template <Kernel K>
Scene<typename K::FT> box_scene(const K& k, const Box& b) {
  static constexpr int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  Scene<typename K::FT> s;
  for (const auto& f : faces) {
    Polygon3<typename K::FT> p;
    for (int m : f) p.push_back({k.number(b[m & 1][0]), k.number(b[(m >> 1) & 1][1]), k.number(b[(m >> 2) & 1][2])});
    s.polygons.push_back(std::move(p));
  }
  return s;
}

struct HzbScene {
  FilteredKernel k;
  DepthPyramid<double> pyramid;
  HzbSamples<FilteredKernel, FilteredKernel> samples;  // the camera's, computed once for every query
  BoxBvh bvh;
  explicit HzbScene(int hole_one_in) {
    // A wall at distance 5: 32 x 32 tiles over the frame, one in `hole_one_in` missing.
    std::mt19937_64 rng(3);
    std::vector<Tri> wall;
    const double d = 5, step = 2.0 / 32;
    for (int i = 0; i < 32; ++i)
      for (int j = 0; j < 32; ++j) {
        if (rng() % static_cast<unsigned>(hole_one_in) == 0) continue;
        const double x0 = -1 + i * step, x1 = x0 + step, y0 = -1 + j * step, y1 = y0 + step;
        wall.push_back({{{x0 * d, y0 * d, -d}, {x1 * d, y0 * d, -d}, {x1 * d, y1 * d, -d}}});
        wall.push_back({{{x0 * d, y0 * d, -d}, {x1 * d, y1 * d, -d}, {x0 * d, y1 * d, -d}}});
      }
    const auto occ = to_scene(k, wall);
    const auto cam = axis_camera(k);
    samples = hzb_samples(k, k, cam, cam);
    pyramid = build_hzb(k, k, samples, occ, occ, cam, cam, 0.5, 0.5, 100.0);
    // 5,000 boxes behind it, 4 ... 16 pixels across: a BVH of 9,999 nodes.
    std::uniform_real_distribution<double> u(-0.95, 0.95), dist(6, 20), size(4.0 / kSide, 16.0 / kSide);
    std::vector<Box> boxes;
    for (int i = 0; i < 5000; ++i) {
      const double x = u(rng), y = u(rng), z = dist(rng), r = size(rng);
      boxes.push_back({{{(x - r) * z, (y - r) * z, -z - 1}, {(x + r) * z, (y + r) * z, -z}}});
    }
    bvh.build(boxes, 0, boxes.size());
  }
  OcclusionAnswer query(const Box& b, bool hierarchical) const {
    const auto s = box_scene(k, b);
    const auto cam = axis_camera(k);
    return hzb_query(k, k, pyramid, samples, s, s, cam, cam, 0.5, 0.5, 100.0, HzbQueryOptions{hierarchical});
  }
};

const HzbScene& hzb_scene(int hole_one_in) {
  static std::map<int, HzbScene> scenes;
  auto it = scenes.find(hole_one_in);
  if (it == scenes.end()) it = scenes.emplace(hole_one_in, HzbScene(hole_one_in)).first;
  return it->second;
}

void bm_hzb_hierarchical(benchmark::State& st) {
  const HzbScene& s = hzb_scene(static_cast<int>(st.range(0)));
  std::size_t visible_leaves = 0, queries = 0;
  for (auto _ : st) {
    visible_leaves = 0, queries = 0;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const auto& n = s.bvh.nodes[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      ++queries;
      if (!s.query(n.box, true).visible) continue;
      if (n.left < 0) ++visible_leaves;
      else stack.push_back(n.left), stack.push_back(n.right);
    }
  }
  st.counters["nodes"] = static_cast<double>(s.bvh.nodes.size());
  st.counters["queries"] = static_cast<double>(queries);
  st.counters["visible_leaves"] = static_cast<double>(visible_leaves);
}

void bm_hzb_flat(benchmark::State& st) {
  const HzbScene& s = hzb_scene(static_cast<int>(st.range(0)));
  std::size_t visible_leaves = 0;
  for (auto _ : st) {
    visible_leaves = 0;
    for (const auto& n : s.bvh.nodes)
      if (s.query(n.box, false).visible && n.left < 0) ++visible_leaves;
  }
  st.counters["nodes"] = static_cast<double>(s.bvh.nodes.size());
  st.counters["queries"] = static_cast<double>(s.bvh.nodes.size());
  st.counters["visible_leaves"] = static_cast<double>(visible_leaves);
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) seconds[r.benchmark_name()] = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
  }
  std::map<std::string, double> seconds;
};

}  // namespace
}  // namespace sightline

int main(int argc, char** argv) {
  using namespace sightline;
  // Each raster call allocates its 1024^2 buffers (20 MB). With glibc's defaults they are
  // mapped fresh (or the heap is trimmed back) depending on what ran before, and the page
  // faults then dominate and depend on the benchmarks' order (measured: float alone 76 ms,
  // after filtered 36 ms). Keeping freed memory in the heap makes every row pay the same
  // clearing cost, so the ratio compares the rasterizers.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  benchmark::RegisterBenchmark("raster/filtered", bm_raster<FilteredKernel>)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("raster/float", bm_raster<FloatKernel>)->Unit(benchmark::kMillisecond);
  // The argument: one wall tile in that many is missing.
  benchmark::RegisterBenchmark("hzb/hierarchical", bm_hzb_hierarchical)->Arg(8)->Arg(64)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("hzb/flat", bm_hzb_flat)->Arg(8)->Arg(64)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  auto ratio = [&](const char* a, const char* b, const char* what, const char* target) {
    const auto x = rep.seconds.find(a), y = rep.seconds.find(b);
    if (x != rep.seconds.end() && y != rep.seconds.end())
      std::printf("| %s | %.1f ms | %.1f ms | %.2f | %s |\n", what, 1e3 * x->second, 1e3 * y->second, x->second / y->second, target);
  };
  // CPU time: the machine that measures may be shared (wall-clock time then mostly waits).
  std::printf("\n| ratio (CPU time) | numerator | denominator | value | target |\n|---|---:|---:|---:|---|\n");
  ratio("raster/filtered", "raster/float", "filtered / float edge functions, 10^5 triangles at 1024^2", "<= 1.2");
  ratio("hzb/flat/8", "hzb/hierarchical/8", "every node's box at full resolution / BVH + HZB, 10^4 nodes, 1 wall tile in 8 missing", ">= 10");
  ratio("hzb/flat/64", "hzb/hierarchical/64", "every node's box at full resolution / BVH + HZB, 10^4 nodes, 1 wall tile in 64 missing", ">= 10");
  return 0;
}
