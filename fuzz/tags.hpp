// Failure-mode tags: stable identifiers shared by the tests, `sightline fuzz`,
// `sightline report` and docs/failure-modes.md.
#pragma once

#include <string_view>

namespace sightline::tags {

struct TagInfo {
  std::string_view id;
  std::string_view meaning;
  std::string_view avoid;
};

// Predicates.
inline constexpr TagInfo sign_flip{"sign-flip", "the kernel returned the opposite of the exact sign",
                                   "decide with an exact or filtered predicate (the `filtered` kernel)"};
inline constexpr TagInfo false_zero{"false-zero", "the kernel returned zero (degenerate) where the exact sign is not zero",
                                    "decide with an exact or filtered predicate; never compare a rounded value with an epsilon"};
inline constexpr TagInfo false_nonzero{"false-nonzero",
                                       "the kernel returned a sign where the input is exactly degenerate (collinear, coplanar)",
                                       "decide with an exact or filtered predicate; degenerate inputs need exact zero tests"};
inline constexpr TagInfo non_finite{"non-finite",
                                    "the kernel's evaluation overflowed to NaN (inf - inf), or the input did not fit its number type, so it had no answer",
                                    "use a kernel with a certified range that falls back (filtered), or rescale the input"};

// Rays and visibility.
inline constexpr TagInfo edge_leak{"edge-leak",
                                   "a ray through a closed mesh crossed it fewer times than the exact ray does (it slipped through a shared edge or vertex), or a segment through the mesh was reported visible",
                                   "use the watertight test (exact edge-function signs on the sheared coordinates) or the exact orient3d method"};
inline constexpr TagInfo double_hit{"double-hit",
                                    "a ray crossed a closed mesh more times than the exact ray does: a shared edge or vertex was counted by several triangles",
                                    "use a test with a tie-break rule on zero edge functions (watertight, exact); closed bounds u >= 0, v >= 0, u + v <= 1 count edges twice even in exact arithmetic"};
inline constexpr TagInfo self_hit{"self-hit",
                                  "a ray spawned from a surface point hit that same surface again (shadow acne)",
                                  "bump the origin by the hit point's own rounding error bound along the normal, rounded away (the error-bound policy)"};
inline constexpr TagInfo occluder_skipped{"occluder-skipped",
                                          "the bumped origin of a spawned ray jumped over geometry that the exact ray hits (light leak)",
                                          "offset by the error bound of the point rather than by a fixed epsilon; the offset must scale with the rounding, not with the scene"};
inline constexpr TagInfo wrong_first_hit{"wrong-first-hit",
                                         "the ray query returned a different nearest primitive (or hit where the exact ray misses, or the reverse)",
                                         "decide hits with exact predicates (filtered kernel, watertight or exact method); near-ties in t need exact depth comparisons"};

// Clipping and culling (issue 5).
inline constexpr TagInfo outside_boundary{"outside-boundary", "an output vertex lies strictly outside the clip boundary (or clip volume), by the exact test",
                                          "clip with exact constructions, or snap cut coordinates that lie on an axis-aligned plane (x = w), or accept a tolerance downstream"};
inline constexpr TagInfo behind_near_plane{"behind-near-plane", "an output vertex of near-plane clipping lies behind the near plane (z > zn)",
                                           "set the cut's z to zn exactly (sightline does), never rely on the rounded interpolation"};
inline constexpr TagInfo spurious_empty{"spurious-empty", "the clipped polygon is empty although the exact result is not",
                                        "decide inside/outside with exact predicates (filtered) and keep on-line vertices explicitly"};
inline constexpr TagInfo lost_area{"lost-area", "the clipped polygon's area differs from the exact one by more than 1 ppm (relative)",
                                   "use exact constructions where area matters, or measure the error against the exact kernel"};
inline constexpr TagInfo degenerate_edge{"degenerate-edge", "after cleanup, the output still has a vertex collinear with its neighbours (a 180-degree or zero-area spike), by the exact test",
                                         "clean up with exact predicates on exact points; rounded cut points defeat rounded collinearity tests"};
inline constexpr TagInfo duplicate_vertex{"duplicate-vertex", "the output has two consecutive equal vertices where the exact output has none",
                                          "cut only edges whose endpoints are strictly on opposite sides, and return the endpoint itself for a cut at t = 0 or 1"};
inline constexpr TagInfo crack{"crack",
                               "neighbours no longer meet: two polygons sharing an edge were cut at different points on it, or a polygon's fragments do not cover exactly its area (a sample meeting it is painted by none)",
                               "cut every edge from a canonical endpoint (geom/cut.hpp: lexicographic order, or outside to inside as Mesa does), and construct cut points exactly where coverage must be exact"};
inline constexpr TagInfo wrong_attribute{"wrong-attribute", "an interpolated attribute is off the exact (affine) attribute function at its vertex by more than 1 ppm of its magnitude",
                                         "interpolate attributes with the same parameter as the point, in clip space for perspective correctness"};
inline constexpr TagInfo false_cull{"false-cull",
                                    "a visible object was culled (cull_frustum: not entirely outside any plane, by exact tests; occlusion_query: the exact ray through some pixel centre meets it strictly in front of every occluder)",
                                    "decide culling with exact predicates; avoid square roots (compare squared distances); test occlusion against the full-resolution depth buffer, conservatively (hzb)"};
inline constexpr TagInfo backface_vertex_dependent{"backface-vertex-dependent", "the backface answer changed with the vertex chosen to define the polygon's plane",
                                                   "decide with exact orient3d (filtered); the textbook claim of vertex independence only holds exactly"};

// BSP trees and depth sorts.
inline constexpr TagInfo misordered_sample{"misordered-sample",
                                           "a sample ray is painted last by a polygon that is not the one it meets first (exact oracle)",
                                           "order by an exact BSP tree or Newell's sort under an exact kernel; a sort by one depth key per polygon is a heuristic"};
inline constexpr TagInfo wrong_side_fragment{"wrong-side-fragment",
                                             "a rounded cut vertex lies strictly on the wrong side of a splitting plane above its fragment",
                                             "construct cut points exactly, or classify with the source polygon's plane and tolerate on-plane cut points"};
inline constexpr TagInfo fragment_blowup{"fragment-blowup",
                                         "the kernel made more fragments than the exact tree or sort, or hit the fragment limit",
                                         "decide sides with exact predicates so rounding does not split polygons that lie on one side"};
inline constexpr TagInfo nontermination{"nontermination",
                                        "the depth sort did not reach an order within its step limit (contradictory rounded decisions)",
                                        "decide every depth-sort test with exact predicates; keep a step limit"};
inline constexpr TagInfo wrong_visibility{"wrong-visibility",
                                          "visible(P, Q) differs from the exact answer",
                                          "search both children when P or Q lies on a splitting plane, and decide with exact predicates"};
inline constexpr TagInfo rejected_input{"rejected-input",
                                        "the kernel rejected valid input (a polygon judged non-planar, non-convex or degenerate by rounded predicates)",
                                        "validate input with exact predicates (the filtered kernel)"};

// Sectors, portals and PVS (docs/portals.md).
inline constexpr TagInfo wrong_adjacency{"wrong-adjacency",
                                         "the sectors or the portal graph differ from the exact ones: a portal lost or invented (a sliver) by rounded cuts of the shared faces",
                                         "decide with exact predicates on the stored points (filtered) and snap cuts on axis-aligned planes to the plane; construct cuts exactly for general walls"};
inline constexpr TagInfo missed_visible{"missed-visible",
                                        "a sampled exact segment from the viewer's sector reaches a target's sector that the PVS left out: a leak, seen as flicker or holes",
                                        "clip portal sequences with exact predicates on the stored points, keep closed half-spaces (on-plane points stay), and construct the clipped portals exactly"};

// The depth buffer (docs/depth.md).
inline constexpr TagInfo z_fight{"z-fight",
                                 "the depth test did not pick the nearer of two surfaces (it tied their stored depths or chose the farther one)",
                                 "move the near plane out, use reversed depth in a float format (reversed with float32 resolves a relative step near 2^-24 at every distance), or separate the surfaces by more than `sightline depth` says the format resolves there"};
inline constexpr TagInfo depth_arithmetic{"depth-arithmetic",
                                          "the compute path stored a different depth than the exact value correctly rounded into the same format, or resolves a step that differs from the exact one by more than two spacings of its own distances: arithmetic error, not storage error",
                                          "compute the projection in higher precision, or use an encoding whose rounding errors stay below the format's step (reversed, float32)"};
// Rasterization (the raster op): per pixel centre, against the exact coverage and depth.
inline constexpr TagInfo pixel_gap{"pixel-gap",
                                   "a pixel centre that the exact rasterizer covers was covered by fewer triangles: a crack between triangles that share an edge, or a lost sliver",
                                   "decide coverage with exact edge functions on the projected vertices (filtered) and a top-left fill rule: a shared edge then covers each sample exactly once"};
inline constexpr TagInfo double_cover{"double-cover",
                                      "a pixel centre was covered by more triangles than the exact rasterizer covers it with: a sample on a shared edge drawn twice (blending and stencil counts go wrong)",
                                      "apply a top-left fill rule with exact edge-function signs, so that a sample on a shared edge belongs to exactly one triangle"};
// Occlusion queries (the occlusion_query op): against the exact ray through every pixel centre.
inline constexpr TagInfo missed_cull{"missed-cull",
                                     "an object that no pixel centre sees (the exact ray through every centre meets an occluder first, or misses it) was kept as visible: culling work left undone, not a wrong picture",
                                     "query a full-resolution hierarchical Z (hzb culls what an unbroken occluder hides); boxes and coarse buffers keep objects near silhouettes and edges"};
inline constexpr TagInfo wrong_visible_pixel{"wrong-visible-pixel",
                                             "the triangle shown at a pixel differs from the first one the exact ray through the pixel centre meets",
                                             "see the pixel's other tags: pixel-gap and double-cover are coverage, z-fight is the depth test; exact coverage and depth remove all three"};

// External subjects (programs answering eval lines, docs/subjects.md): what went wrong with the
// program itself rather than with its geometry. The offending request is kept as a failure.
inline constexpr TagInfo subject_crash{"subject-crash", "the subject program exited or closed its output before answering this request",
                                       "run the kept request through the subject by hand; the record's detail has its exit status and stderr"};
inline constexpr TagInfo subject_timeout{"subject-timeout", "the subject gave no answer within --timeout-ms and was killed",
                                         "look for a loop that does not terminate on this input (or raise --timeout-ms if it is only slow)"};
inline constexpr TagInfo subject_bad_answer{"subject-bad-answer",
                                            "the subject answered with a line that is not a JSON object, or without the op's result keys",
                                            "answer one JSON object per request line with \"ok\" and the op's result keys (docs/subjects.md); print logs to stderr"};
// Partial coverage (issue 18).
inline constexpr TagInfo coverage_error{"coverage-error",
                                        "the kernel's pixel coverage differs from the exact area by more than 2^-16 of the pixel (one level of a 16-bit channel)",
                                        "translate into the pixel's frame before clipping (sightline does), and use exact constructions for long edges: the error grows with the length of the edges that cross the pixel"};
inline constexpr TagInfo conflation{"conflation",
                                    "a mesh of polygons sharing edges and a vertex resolved to less pixel coverage than the union they tile does under the same scheme: the background leaks through the shared edges (a seam)",
                                    "resolve coverage per sample with an exact fill rule (MSAA, SSAA, the A-buffer with exact predicates), or composite by exact per-region area; OVER of analytic coverages assumes uncorrelated coverage and always leaks at shared edges"};

inline constexpr TagInfo all[] = {
    sign_flip,         false_zero,        false_nonzero,      non_finite,      edge_leak,        double_hit,
    self_hit,          occluder_skipped,  wrong_first_hit,    outside_boundary, behind_near_plane, spurious_empty,
    lost_area,         degenerate_edge,   duplicate_vertex,   crack,           wrong_attribute,  false_cull,
    backface_vertex_dependent, misordered_sample, wrong_side_fragment, fragment_blowup, nontermination, wrong_visibility,
    rejected_input,    wrong_adjacency,   missed_visible,    z_fight,           depth_arithmetic, coverage_error, conflation, pixel_gap, double_cover, wrong_visible_pixel, missed_cull, subject_crash, subject_timeout, subject_bad_answer};

}  // namespace sightline::tags
