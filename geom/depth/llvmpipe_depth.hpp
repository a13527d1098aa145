// A triangle's window depth as Mesa's llvmpipe computes it (the software GPU behind OSMesa,
// Mesa 22.3: draw_llvm.c, draw_pipe_clip.c, lp_setup_tri.c, lp_state_setup.c,
// lp_bld_interp.c), operation for operation in the compute kernel C: under the float kernel
// it gives llvmpipe's binary32 values, so that raster() predicts a real depth buffer pixel
// for pixel (docs/depth.md, "A real depth buffer"). Where raster.hpp's TriangleDepth models a
// GPU in general (per-vertex values, their plane at a vertex), llvmpipe differs in three
// ways that decide near-ties:
//   1. it clips in clip space against every plane of the view volume that a vertex is
//      outside of (no guard band while a depth buffer is bound), so a triangle larger than
//      the picture becomes a fan of pieces whose vertices clipping made;
//   2. it divides by w through the reciprocal 1 / w and fuses the viewport's multiply-add
//      for input vertices (the clipper's new vertices are transformed unfused, in C code);
//   3. each piece's plane of window z is set up at the framebuffer origin and evaluated at
//      the pixel's integer coordinates with two fused multiply-adds.
// Pipeline, per triangle (camera-space vertices, the projection row of the encoding, the
// symmetric frustum of the raster camera as glFrustum builds it):
//   clip coordinates  xc = X x, yc = Y y, zc = (a z) + b, wc = -z, with X = 2n / (r - l),
//                     r = n tan_x, l = -r (and Y alike): glFrustum's matrix in C's arithmetic;
//   clipping          planes in draw's order: w - x, x + w, w - y, y + w, then z + w
//                     (hyperbolic-signed: GL's [-1, 1] range) or z (the [0, 1] encodings),
//                     then w - z; each plane only when some vertex of the polygon is outside
//                     it; draw_pipe_clip.c's rule for t and for which end it starts from;
//   window            x = xc (1 / wc) (w / 2) + w / 2, y = yc (1 / wc) (-h / 2) + h / 2 (row 0
//                     at the top), z = zc (1 / wc) s + t with s = t = 1/2 for the signed range,
//                     s = 1, t = 0 otherwise; fused for input vertices;
//   setup, per piece  (v[i-1], v[i], v[0]) of the clipped polygon (the unclipped triangle as
//                     given), v0 and v1 swapped when the piece is clockwise on the screen;
//                     ooa = 1 / (dx01 dy20 - dy01 dx20), dadx = da01 (dy20 ooa) - da20 (dy01 ooa),
//                     dady = da20 (dx01 ooa) - da01 (dx20 ooa), a0 = z0 - (dadx (x0 - 1/2) +
//                     dady (y0 - 1/2));
//   fragment          z = fma(dady, j, fma(dadx, i, a0)) at pixel (i, j) of the piece that
//                     contains the pixel centre, clamped to [0, 1].
// Precision: every step is a construction in C; the piece a centre falls in is decided by
// C's orient2d on C's window points. Under exact kernels it is the exact window depth, as
// every model gives. The conversion to the stored format is the caller's (unorm24 as
// llvmpipe does it: v (2^24 - 1) rounded to nearest, which the formats' exact rounding
// matches except at half-way products).
// Preconditions: an encoding whose window depth is zc / wc (not linear,
// linear-complementary or w: those are not a GPU's projective depth; Error(bad_argument)).
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <sightline/geom/depth/raster.hpp>
#include <sightline/geom/kernel/fused.hpp>

namespace sightline {

template <Kernel C>
class LlvmpipeTriangleDepth {
 public:
  using FT = typename C::FT;

  LlvmpipeTriangleDepth(const C& c, const DepthRow<FT>& row, const RasterDepth<FT>& range, const RasterCamera<FT>& camera,
                        const Point3<FT>& a, const Point3<FT>& b, const Point3<FT>& t)
      : c_(c) {
    const DepthEncoding e = range.encoding;
    if (e == DepthEncoding::linear || e == DepthEncoding::linear_complementary || e == DepthEncoding::w)
      throw Error(ErrorCode::bad_argument, "compute llvmpipe: the encoding must be a projective one (hyperbolic, hyperbolic-signed, "
                                           "reversed or their infinite forms), not " + std::string(to_string(e)));
    const FT one = c.one(), two = one + one, half = one / two;
    signed_range_ = row.signed_range;
    const FT n = range.near_;
    const FT r = n * camera.tan_x, top = n * camera.tan_y;
    const FT cx = FT(two * n) / FT(r + r), cy = FT(two * n) / FT(top + top);
    const FT w = detail::small_integer(c, camera.width), h = detail::small_integer(c, camera.height);
    scale_[0] = w / two, scale_[1] = FT(-(h / two)), scale_[2] = signed_range_ ? half : one;
    trans_[0] = w / two, trans_[1] = h / two, trans_[2] = signed_range_ ? half : c.zero();

    std::vector<Vertex> polygon;
    for (const Point3<FT>* p : {&a, &b, &t}) polygon.push_back({{FT(cx * p->x), FT(cy * p->y), FT(FT(row.a * p->z) + row.b), FT(-p->z)}, {}, true});
    clip(polygon);
    if (polygon.size() < 3) return;
    for (auto& v : polygon)
      if (v.input) window(v);
    if (polygon.size() == 3 && polygon[0].input && polygon[1].input && polygon[2].input) {
      add_piece(polygon[0], polygon[1], polygon[2]);
    } else {
      for (std::size_t i = 2; i < polygon.size(); ++i) add_piece(polygon[i - 1], polygon[i], polygon[0]);
    }
  }

  // The window depth at pixel (i, j) (row 0 at the top), or nothing where no piece of the
  // clipped triangle contains the centre in C's arithmetic (beyond the view volume).
  std::optional<FT> at(std::size_t i, std::size_t j, const FT&, const FT&) const {
    const FT one = c_.one(), half = one / (one + one);
    const FT px = detail::small_integer(c_, static_cast<int>(i)), py = detail::small_integer(c_, static_cast<int>(j));
    const Point2<FT> centre{FT(px + half), FT(py + half)};
    for (const Piece& piece : pieces_) {
      if (!contains(piece, centre)) continue;
      FT z = fused_multiply_add(c_, piece.dady, py, fused_multiply_add(c_, piece.dadx, px, piece.a0));
      if (c_.sign(z) == Sign::negative) z = c_.zero();
      if (c_.compare(z, one) == Sign::positive) z = one;
      return z;
    }
    return std::nullopt;
  }

 private:
  struct Vertex {
    FT clip[4];       // clip coordinates
    FT window[3];     // window coordinates (set once the vertex survives clipping)
    bool input;       // an input vertex (fused viewport) or one that clipping made
  };
  struct Piece {
    Point2<FT> p0, p1, p2;  // clockwise by orient2d once ordered as llvmpipe orders them
    FT a0, dadx, dady;
  };

  // The clip distance of v to plane p (positive inside), as draw's dot4 with the plane's
  // 0 / +-1 entries rounds it: once.
  FT distance(const Vertex& v, int p) const {
    const FT &x = v.clip[0], &y = v.clip[1], &z = v.clip[2], &w = v.clip[3];
    switch (p) {
      case 0: return w - x;
      case 1: return x + w;
      case 2: return w - y;
      case 3: return y + w;
      case 4: return signed_range_ ? FT(z + w) : z;
      default: return w - z;
    }
  }

  // LINTERP(t, out, in) = out + t (in - out) per clip coordinate, then the unfused viewport.
  Vertex interpolate(const FT& t, const Vertex& out, const Vertex& in) const {
    Vertex d{};
    d.input = false;
    for (int k = 0; k < 4; ++k) d.clip[k] = out.clip[k] + FT(t * FT(in.clip[k] - out.clip[k]));
    window(d);
    return d;
  }

  void window(Vertex& v) const {
    const FT oow = c_.one() / v.clip[3];
    for (int k = 0; k < 3; ++k) {
      const FT ndc = v.clip[k] * oow;
      v.window[k] = v.input ? fused_multiply_add(c_, ndc, scale_[k], trans_[k]) : FT(FT(ndc * scale_[k]) + trans_[k]);
    }
  }

  // draw_pipe_clip.c's do_clip_tri: Sutherland-Hodgman over the planes some vertex is
  // outside of, in plane order.
  void clip(std::vector<Vertex>& polygon) const {
    unsigned outside = 0;
    for (const auto& v : polygon)
      for (int p = 0; p < 6; ++p)
        if (c_.sign(distance(v, p)) == Sign::negative) outside |= 1u << p;
    for (int p = 0; p < 6 && polygon.size() >= 3; ++p) {
      if (!(outside & (1u << p))) continue;
      std::vector<Vertex> out;
      const Vertex* prev = &polygon[0];
      FT dp_prev = distance(*prev, p);
      for (std::size_t i = 1; i <= polygon.size(); ++i) {
        const Vertex& vert = polygon[i % polygon.size()];
        const FT dp = distance(vert, p);
        const bool dp_negative = c_.sign(dp) == Sign::negative;
        bool different_sign;
        if (c_.sign(dp_prev) != Sign::negative) {
          out.push_back(*prev);
          different_sign = dp_negative;
        } else {
          different_sign = !dp_negative;
        }
        if (different_sign) {
          const FT denom = dp - dp_prev;
          if (dp_negative) {
            if (c_.compare(FT(-dp), dp_prev) == Sign::negative) out.push_back(interpolate(FT(dp / denom), vert, *prev));
            else out.push_back(interpolate(FT(FT(-dp_prev) / denom), *prev, vert));
          } else {
            if (c_.compare(FT(-dp_prev), dp) == Sign::negative) out.push_back(interpolate(FT(FT(-dp_prev) / denom), *prev, vert));
            else out.push_back(interpolate(FT(dp / denom), vert, *prev));
          }
        }
        prev = &vert;
        dp_prev = dp;
      }
      polygon = std::move(out);
    }
  }

  // lp_setup_tri.c orders the piece counter-clockwise (swapping v0 and v1), then
  // lp_state_setup.c sets up the plane at the framebuffer origin.
  void add_piece(const Vertex& a, const Vertex& b, const Vertex& t) {
    const Vertex* v0 = &a;
    const Vertex* v1 = &b;
    const Vertex* v2 = &t;
    auto xy = [](const Vertex* v) { return Point2<FT>{v->window[0], v->window[1]}; };
    const Sign o = c_.orient2d(xy(v0), xy(v1), xy(v2));
    if (o == Sign::zero) return;  // no area: llvmpipe draws nothing
    // llvmpipe's area, (x0 - x1)(y2 - y0) - (x2 - x0)(y0 - y1), is -orient2d: negative means
    // orient2d positive, and then it swaps v0 and v1.
    if (o == Sign::positive) std::swap(v0, v1);
    const FT one = c_.one(), half = one / (one + one);
    const FT x0c = v0->window[0] - half, y0c = v0->window[1] - half;
    const FT dx01 = v0->window[0] - v1->window[0], dy01 = v0->window[1] - v1->window[1];
    const FT dx20 = v2->window[0] - v0->window[0], dy20 = v2->window[1] - v0->window[1];
    const FT ooa = one / FT(FT(dx01 * dy20) - FT(dy01 * dx20));
    const FT dx20o = dx20 * ooa, dy20o = dy20 * ooa, dx01o = dx01 * ooa, dy01o = dy01 * ooa;
    const FT da01 = v0->window[2] - v1->window[2], da20 = v2->window[2] - v0->window[2];
    Piece piece{xy(v0), xy(v1), xy(v2), {}, FT(FT(da01 * dy20o) - FT(da20 * dy01o)), FT(FT(da20 * dx01o) - FT(da01 * dx20o))};
    piece.a0 = v0->window[2] - FT(FT(piece.dadx * x0c) + FT(piece.dady * y0c));
    pieces_.push_back(piece);
  }

  // The closed piece (clockwise by orient2d) contains s.
  bool contains(const Piece& p, const Point2<FT>& s) const {
    return c_.orient2d(p.p0, p.p1, s) != Sign::positive && c_.orient2d(p.p1, p.p2, s) != Sign::positive &&
           c_.orient2d(p.p2, p.p0, s) != Sign::positive;
  }

  const C& c_;
  bool signed_range_ = false;
  FT scale_[3], trans_[3];
  std::vector<Piece> pieces_;
};

}  // namespace sightline
