// Testing your own geometry code with sightline's generators and its exact oracle.
//
// `my_orient2d` below is what most code does: the textbook determinant in double. The
// RapidCheck property compares it with sightline's filtered (exact) predicate on nearly
// collinear points, and RapidCheck reports a counterexample, because the textbook code is
// wrong there. Swap in your own function to test it the same way.
#include <rapidcheck.h>

#include <cstdio>

#include <sightline/fuzz/rapidcheck.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace {

int my_orient2d(const sightline::Point2<double>& p, const sightline::Point2<double>& q, const sightline::Point2<double>& r) {
  const double det = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  return (det > 0) - (det < 0);
}

}  // namespace

int main() {
  using namespace sightline;
  const bool random_ok = rc::check("my_orient2d is right on random points", [] {
    const auto t = *gen::points2(gen::Family::random);
    RC_ASSERT(my_orient2d(t[0], t[1], t[2]) == to_int(FilteredKernel{}.orient2d(t[0], t[1], t[2])));
  });
  const bool degenerate_ok = rc::check("my_orient2d is right on nearly collinear points", [] {
    const auto t = *gen::nearly_collinear_2d();
    RC_ASSERT(my_orient2d(t[0], t[1], t[2]) == to_int(FilteredKernel{}.orient2d(t[0], t[1], t[2])));
  });
  std::printf("random points: %s; nearly collinear points: %s\n", random_ok ? "passed" : "FAILED",
              degenerate_ok ? "passed (try more cases: RC_PARAMS=max_success=10000)" : "failed, as expected: see the counterexample above");
  // The point of the example is the failure on degenerate input; random input must pass.
  return random_ok ? 0 : 1;
}
