// render --aa: the visible regions through geom/coverage/'s rasterizers, in the kernel the
// user chose, resolved per scheme into an 8-bit RGB picture.
#include "antialias.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

#include <sightline/fuzz/engine/with_kernel.hpp>
#include <sightline/geom/coverage/abuffer.hpp>
#include <sightline/geom/coverage/coverage_raster.hpp>
#include <sightline/geom/coverage/csaa.hpp>
#include <sightline/geom/coverage/sample_patterns.hpp>
#include <sightline/geom/coverage/sample_raster.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

AaScheme parse_aa(const std::string& text) {
  AaScheme s;
  s.text = text;
  const std::string expected = "; expected exact, ssaa:N (N = 1, 4, 9, ..., 256: an m x m grid), msaa:N (N = 1, 2, 4, 8 or 16), abuffer or csaa";
  if (text == "exact") return s;
  if (text == "abuffer") return s.kind = AaScheme::Kind::abuffer, s.samples = 32, s;
  if (text == "csaa") return s.kind = AaScheme::Kind::csaa, s.samples = 16, s;
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  if (colon == std::string::npos || (name != "ssaa" && name != "msaa")) {
    if (name == "ssaa" || name == "msaa") throw Error(ErrorCode::bad_argument, "--aa " + text + ": the number of samples is missing (" + name + ":N)" + expected);
    throw Error(ErrorCode::bad_argument, "--aa \"" + text + "\": unknown scheme" + expected);
  }
  const std::string count = text.substr(colon + 1);
  int n = 0;
  const bool digits = !count.empty() && count.size() <= 4 && std::all_of(count.begin(), count.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) n = std::stoi(count);
  s.kind = name == "ssaa" ? AaScheme::Kind::ssaa : AaScheme::Kind::msaa;
  s.samples = n;
  if (s.kind == AaScheme::Kind::ssaa) {
    int m = 1;
    while (m * m < n) ++m;
    if (!digits || n < 1 || n > 256 || m * m != n)
      throw Error(ErrorCode::bad_argument, "--aa " + text + ": ssaa takes a square number of samples from 1 to 256 (an m x m grid), got \"" + count + "\"");
  } else if (!digits || (n != 1 && n != 2 && n != 4 && n != 8 && n != 16)) {
    throw Error(ErrorCode::bad_argument, "--aa " + text + ": msaa takes 1, 2, 4, 8 or 16 samples (the standard patterns), got \"" + count + "\"");
  }
  return s;
}

namespace {

std::uint8_t channel(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

SamplePattern pattern_of(const AaScheme& s) {
  switch (s.kind) {
    case AaScheme::Kind::ssaa: return sample_patterns::grid(static_cast<int>(std::lround(std::sqrt(s.samples))));
    case AaScheme::Kind::msaa: return sample_patterns::standard(s.samples);
    case AaScheme::Kind::abuffer: return sample_patterns::abuffer();
    case AaScheme::Kind::csaa: return sample_patterns::standard(16);
    case AaScheme::Kind::exact: break;
  }
  throw Error(ErrorCode::internal, "--aa exact has no sample pattern");
}

template <class K>
std::vector<CoverageRing<typename K::FT>> kernel_rings(const K& k, const AaRegion& region, AaStats& stats) {
  std::vector<CoverageRing<typename K::FT>> rings;
  for (const auto& ring : region.rings) {
    rings.emplace_back();
    for (const auto& p : ring) {
      bool ix = false, iy = false;
      rings.back().push_back({k.number(p[0], &ix), k.number(p[1], &iy)});
      stats.inexact_vertices += ix || iy;
    }
  }
  return rings;
}

template <class K>
RgbImage rasterize_exact(const K& k, const std::vector<AaRegion>& regions, int w, int h, AaStats& stats) {
  using FT = typename K::FT;
  std::vector<CoverageRegion<FT, 3>> in;
  for (const auto& r : regions) in.push_back({kernel_rings(k, r, stats), {k.number(r.fill[0]), k.number(r.fill[1]), k.number(r.fill[2])}});
  const auto pic = rasterize_coverage(k, in, w, h, {k.one(), k.one(), k.one()});
  stats.pixel_visits = pic.pixel_visits, stats.fragments = pic.fragments;
  RgbImage image(w, h);
  for (std::size_t p = 0; p < pic.colour.size(); ++p)
    for (int c = 0; c < 3; ++c) image.pixels[p * 3 + c] = channel(k.to_double(pic.colour[p][c]));
  return image;
}

// SSAA, MSAA, A-buffer, CSAA: the regions' masks, then the scheme's resolve.
template <class K>
RgbImage rasterize_sampled(const K& k, const std::vector<AaRegion>& regions, int w, int h, const AaScheme& scheme, AaStats& stats) {
  const SamplePattern pattern = pattern_of(scheme);
  const auto integers = coverage_integers(k, std::max(w, h));
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const double n = static_cast<double>(pattern.size());
  std::vector<std::array<double, 3>> colour(pixels, {0, 0, 0});
  std::vector<double> covered(pixels, 0);
  // A-buffer and CSAA need each pixel's fragment list (region, mask), in region order.
  const bool lists = scheme.kind == AaScheme::Kind::abuffer || scheme.kind == AaScheme::Kind::csaa;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fragments(lists ? pixels : 0);
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const auto rings = kernel_rings(k, regions[i], stats);
    stats.pixel_visits += for_each_region_sample_mask(k, rings, w, h, pattern, integers, [&](int x, int y, const SampleMaskBits& m) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      ++stats.fragments;
      if (lists) {
        fragments[p].push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(m.to_ulong())});
        return;
      }
      const double a = static_cast<double>(m.count()) / n;
      for (int c = 0; c < 3; ++c) colour[p][c] += regions[i].fill[c] * a;
      covered[p] += a;
    });
  }
  if (scheme.kind == AaScheme::Kind::abuffer) {
    const DoubleKernel dk;
    for (std::size_t p = 0; p < pixels; ++p) {
      if (fragments[p].empty()) continue;
      for (int c = 0; c < 3; ++c) {
        std::vector<AbufferFragment<double>> list;
        for (const auto& [region, mask] : fragments[p]) list.push_back({mask, regions[region].fill[c]});
        const auto resolved = abuffer_resolve(dk, list);
        colour[p][c] = resolved.colour, covered[p] = resolved.coverage;
      }
    }
  } else if (scheme.kind == AaScheme::Kind::csaa) {
    for (std::size_t p = 0; p < pixels; ++p) {
      if (fragments[p].empty()) continue;
      std::vector<std::uint16_t> masks;
      for (auto f = fragments[p].rbegin(); f != fragments[p].rend(); ++f) masks.push_back(static_cast<std::uint16_t>(f->second));
      const CsaaPixel px = csaa_resolve(masks);
      stats.csaa_evictions += px.evictions, stats.csaa_dropped += px.dropped;
      for (int s = 0; s < 16; ++s) {
        if (px.slot_of_sample[s] < 0) continue;
        const std::size_t submitted = static_cast<std::size_t>(px.fragment_of_slot[px.slot_of_sample[s]]);
        const auto& fill = regions[fragments[p][fragments[p].size() - 1 - submitted].first].fill;
        for (int c = 0; c < 3; ++c) colour[p][c] += fill[c] / 16;
        covered[p] += 1.0 / 16;
      }
    }
  }
  RgbImage image(w, h);
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) image.pixels[p * 3 + c] = channel(colour[p][c] + (1 - covered[p]));  // white background
  return image;
}

}  // namespace

RgbImage rasterize_regions(const std::vector<AaRegion>& regions, int width, int height, const AaScheme& scheme, const KernelSpec& kernel,
                           AaStats& stats) {
  stats = {};
  return with_kernel(kernel, [&](const auto& k) {
    return scheme.kind == AaScheme::Kind::exact ? rasterize_exact(k, regions, width, height, stats)
                                                : rasterize_sampled(k, regions, width, height, scheme, stats);
  });
}

}  // namespace sightline
