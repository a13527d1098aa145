// A small, fast, seedable random generator (SplitMix64, Steele et al. 2014). Campaigns
// derive one generator per case from (seed, stream, case index), so a case is the same
// whatever the number of jobs or shards.
#pragma once

#include <cstdint>
#include <limits>

namespace sightline {

class Rng {
 public:
  using result_type = std::uint64_t;
  explicit Rng(std::uint64_t seed = 0) : state_(seed) {}
  // A generator for one case: mixes the campaign seed, a stream id and the case index.
  static Rng for_case(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
    Rng r(seed ^ (stream * 0x9E3779B97F4A7C15ull));
    r.state_ ^= r() + index * 0xD1B54A32D192ED03ull;
    return r;
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // A double uniform in [lo, hi) (53 random bits; not float-representable in general:
  // round it with gen::float_ulps helpers when every kernel must see the same input).
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>((*this)() >> 11) * 0x1p-53); }
  // Uniform integer in [lo, hi].
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<std::int64_t>(span == 0 ? (*this)() : (*this)() % span);
  }
  bool coin() { return ((*this)() >> 63) != 0; }

 private:
  std::uint64_t state_;
};

}  // namespace sightline
