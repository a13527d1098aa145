#include <sightline/fuzz/engine/shrink.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include <sightline/fuzz/generators.hpp>

namespace sightline {

namespace {

int significant_bits(double x) {
  if (x == 0) return 0;
  int e;
  const double m = std::frexp(std::fabs(x), &e);  // m in [0.5, 1)
  auto bits = static_cast<std::uint64_t>(std::ldexp(m, 53));
  int n = 53;
  while ((bits & 1u) == 0 && n > 0) bits >>= 1, --n;
  return n;
}

// x with its mantissa cut to `bits` significant bits (toward zero).
double truncate_bits(double x, int bits) {
  if (x == 0) return 0;
  int e;
  const double m = std::frexp(x, &e);
  return std::ldexp(std::trunc(std::ldexp(m, bits)), e - bits);
}

bool usable(const std::vector<double>& c) {
  for (double x : c)
    if (!std::isfinite(x) || !gen::is_float(x)) return false;
  return true;
}

}  // namespace

double case_complexity(const std::vector<double>& c) {
  double total = 0;
  for (double x : c) {
    if (x == 0) continue;
    total += significant_bits(x) + std::abs(std::ilogb(x)) / 8.0;
  }
  return total;
}

std::vector<double> shrink_case(const Op& op, const KernelSpec& kernel, std::uint32_t tag_mask, std::vector<double> c,
                                int max_evaluations, double max_seconds) {
  auto judge = [&](const double* x) {
    std::uint32_t mask = 0;
    op.differential(kernel, x, 1, &mask);
    return mask;
  };
  return shrink_case(judge, tag_mask, std::move(c), max_evaluations, max_seconds);
}

std::vector<double> shrink_case(const std::function<std::uint32_t(const double*)>& judge, std::uint32_t tag_mask,
                                std::vector<double> c, int max_evaluations, double max_seconds) {
  int evaluations = 0;
  const auto start = std::chrono::steady_clock::now();
  auto fails = [&](const std::vector<double>& x) {
    if (!usable(x) || evaluations >= max_evaluations) return false;
    // Out of time: stop evaluating (the loops below then end on max_evaluations).
    if (max_seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > max_seconds) {
      evaluations = max_evaluations;
      return false;
    }
    ++evaluations;
    return (judge(x.data()) & tag_mask) != 0;
  };
  double best = case_complexity(c);
  auto try_candidate = [&](std::vector<double> candidate) {
    const double cost = case_complexity(candidate);
    if (cost < best && fails(candidate)) {
      c = std::move(candidate);
      best = cost;
      return true;
    }
    return false;
  };
  bool improved = true;
  while (improved && evaluations < max_evaluations) {
    improved = false;
    // Move the whole case toward exponent 0 (exact scaling keeps most failures).
    for (int k : {-32, 32, -8, 8, -1, 1}) {
      std::vector<double> s = c;
      for (double& x : s) x = std::ldexp(x, k);
      improved |= try_candidate(std::move(s));
    }
    for (std::size_t i = 0; i < c.size() && evaluations < max_evaluations; ++i) {
      if (c[i] == 0) continue;
      std::vector<double> z = c;
      z[i] = 0;
      if (try_candidate(std::move(z))) {
        improved = true;
        continue;
      }
      // Fewer significant bits, smallest first.
      const int bits = significant_bits(c[i]);
      for (int b = 1; b < bits && evaluations < max_evaluations; ++b) {
        std::vector<double> t = c;
        t[i] = truncate_bits(c[i], b);
        if (try_candidate(std::move(t))) {
          improved = true;
          break;
        }
      }
      // A smaller exponent for this coordinate alone.
      for (int k : {-16, -4, -1}) {
        if (std::ilogb(c[i]) == 0) break;
        std::vector<double> t = c;
        t[i] = std::ldexp(c[i], std::ilogb(c[i]) > 0 ? k : -k);
        if (try_candidate(std::move(t))) {
          improved = true;
          break;
        }
      }
    }
  }
  return c;
}

}  // namespace sightline
