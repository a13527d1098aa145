// The depth buffer's storage as differential-oracle ops (docs/depth.md, docs/eval.md "Depth"):
//   depth_encode     the stored value and code of a surface at one distance;
//   depth_resolve    what the depth test decides between two surfaces (tag z-fight);
//   depth_precision  the resolvable step at one distance.
// The model (encodings from geom/depth/encoding.hpp, formats from predicates/depth_format.hpp,
// and the three compute paths) is shared with `sightline depth`.
#include <sightline/fuzz/ops/depth_ops.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <sightline/fuzz/engine/json_io.hpp>
#include <sightline/fuzz/engine/request.hpp>
#include <sightline/fuzz/engine/spec_op.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/hexfloat.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>

using nlohmann::json;

namespace sightline {
namespace depth {

Compute parse_compute(std::string_view name) {
  for (std::size_t i = 0; i < std::size(compute_names); ++i)
    if (compute_names[i] == name) return static_cast<Compute>(i);
  throw Error(ErrorCode::bad_argument, "compute: unknown compute path \"" + std::string(name) + "\"; paths are exact, float32, double (and llvmpipe for raster)");
}

std::string_view to_string(Compute c) { return compute_names[static_cast<std::size_t>(c)]; }

Compute default_compute(const KernelSpec& kernel) {
  if (kernel.family == KernelFamily::float_) return Compute::float32;
  if (kernel.family == KernelFamily::double_) return Compute::double_;
  return Compute::exact;
}

namespace {
// A number for a message: the exact rational when short, else its nearest double.
std::string show(const mpq_class& q) {
  std::string t = q.get_str();
  if (t.size() <= 40) return t;
  const double d = q.get_d();
  if (!std::isfinite(d)) return sgn(q) > 0 ? "a number beyond 1.8e308" : "a number below -1.8e308";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", d);
  return std::string("about ") + b;
}
}  // namespace

void validate(const Setup& s) {
  if (sgn(s.near_) <= 0) throw Error(ErrorCode::bad_argument, "near: the near distance must be positive, got " + show(s.near_));
  if (!is_infinite(s.encoding) && s.far_ <= s.near_)
    throw Error(ErrorCode::bad_argument, "far: the far distance must exceed near (" + show(s.near_) + "), got " + show(s.far_));
  if (s.encoding == DepthEncoding::w && is_unorm(s.format))
    throw Error(ErrorCode::bad_argument, "format: encoding w stores the distance itself, which " + std::string(to_string(s.format)) +
                                             " cannot hold; use float16, float32, float64 or exact (or the linear encoding)");
}

void check_distance(const Setup& s, const mpq_class& d, std::string_view what) {
  if (d < s.near_)
    throw Error(ErrorCode::out_of_range, std::string(what) + ": distance " + show(d) + " is nearer than near (" + show(s.near_) +
                                             "): the near plane clips it");
  if (!is_infinite(s.encoding) && d > s.far_)
    throw Error(ErrorCode::out_of_range,
                std::string(what) + ": distance " + show(d) + " is beyond far (" + show(s.far_) + "): the far plane clips it");
}

namespace {

// The far distance given to depth_row: the infinite encodings ignore it.
mpq_class row_far(const Setup& s) { return is_infinite(s.encoding) ? mpq_class(s.near_ + 1) : s.far_; }

DepthRow<mpq_class> exact_row(const Setup& s) { return depth_row(ExactKernel{}, s.encoding, s.near_, row_far(s)); }

// A rounded compute path: the exact row rounded into K's numbers, then K's arithmetic.
template <class K>
struct RoundedPath {
  using T = typename K::FT;
  const Setup& s;
  K k;
  DepthRow<T> row;
  explicit RoundedPath(const Setup& setup) : s(setup), row(convert_row(k, ExactKernel{}, exact_row(setup))) {}
  T distance(const mpq_class& d) const { return k.number(d, nullptr); }
  mpq_class window(T d) const {
    const T w = window_depth(k, row, d);
    if (!std::isfinite(w))
      throw Error(ErrorCode::non_finite_result, std::string("the ") + std::string(to_string(s.compute)) +
                                                    " window depth is not finite (the distance or the projection underflowed)");
    return mpq_class(static_cast<double>(w));
  }
};

mpq_class exact_window(const Setup& s, const mpq_class& d) { return window_depth(ExactKernel{}, exact_row(s), d); }

// Unsigned integer with T's bit pattern.
template <class T>
using BitsOf = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;

template <class K>
std::optional<mpq_class> rounded_step(const Setup& s, const mpq_class& distance) {
  using T = typename K::FT;
  using Bits = BitsOf<T>;
  const RoundedPath<K> path(s);
  const T d0 = path.distance(distance);
  const StoredDepth s0 = store_depth(path.window(d0), s.format);
  const DepthCell cell = depth_cell(s0, s.format);
  const Bits b0 = std::bit_cast<Bits>(d0);
  const Bits max_steps = std::bit_cast<Bits>(std::numeric_limits<T>::infinity()) - b0;  // x_j finite for j < max_steps
  auto x = [&](Bits j) { return std::bit_cast<T>(static_cast<Bits>(b0 + j)); };
  // The infimum of the reals that round to x_j (ties to even: the midpoint either way).
  auto inf_of = [&](Bits j) -> mpq_class { return (mpq_class(static_cast<double>(x(j - 1))) + mpq_class(static_cast<double>(x(j)))) / 2; };
  auto in_range = [&](Bits j) { return j < max_steps && (is_infinite(s.encoding) || inf_of(j) <= s.far_); };
  auto differs = [&](Bits j) {
    const mpq_class w = path.window(x(j));
    const bool inside = (!cell.has_lo || w > cell.lo) && (!cell.has_hi || w < cell.hi);
    if (inside) return false;
    return store_depth(w, s.format).value != s0.value;
  };
  constexpr Bits kScan = 1024;
  for (Bits j = 1; j <= kScan; ++j) {
    if (!in_range(j)) return std::nullopt;
    if (differs(j)) return mpq_class(inf_of(j) - distance);
  }
  Bits same = kScan, hi = 2 * kScan;
  while (in_range(hi) && !differs(hi)) {
    same = hi;
    if (hi > max_steps / 2) {
      hi = max_steps;
      break;
    }
    hi *= 2;
  }
  if (!in_range(hi)) {  // the last index in range, by bisection (in_range is monotone)
    Bits ok = same, out = hi;
    while (out - ok > 1) {
      const Bits mid = ok + (out - ok) / 2;
      (in_range(mid) ? ok : out) = mid;
    }
    if (ok == same || !differs(ok)) return std::nullopt;
    hi = ok;
  }
  while (hi - same > 1) {
    const Bits mid = same + (hi - same) / 2;
    (differs(mid) ? hi : same) = mid;
  }
  return mpq_class(inf_of(hi) - distance);
}

std::optional<mpq_class> exact_step(const Setup& s, const mpq_class& distance) {
  const StoredDepth s0 = store(s, distance);
  const DepthCell cell = depth_cell(s0, s.format);
  const bool decreasing = is_decreasing(s.encoding);
  if (decreasing ? !cell.has_lo : !cell.has_hi) return std::nullopt;
  const auto at = distance_at(ExactKernel{}, s.encoding, s.near_, row_far(s), decreasing ? cell.lo : cell.hi);
  if (!at) return std::nullopt;
  if (!is_infinite(s.encoding)) {
    if (*at > s.far_) return std::nullopt;
    if (*at == s.far_ && store(s, s.far_).value == s0.value) return std::nullopt;
  }
  return mpq_class(*at - distance);
}

}  // namespace

mpq_class window(const Setup& s, const mpq_class& d) {
  switch (s.compute) {
    case Compute::float32: {
      const RoundedPath<FloatKernel> p(s);
      return p.window(p.distance(d));
    }
    case Compute::double_: {
      const RoundedPath<DoubleKernel> p(s);
      return p.window(p.distance(d));
    }
    case Compute::exact: break;
    case Compute::llvmpipe: throw Error(ErrorCode::internal, "depth: the llvmpipe path is the raster op's");
  }
  return exact_window(s, d);
}

StoredDepth store(const Setup& s, const mpq_class& d) { return store_depth(window(s, d), s.format); }

int resolve(const Setup& s, const mpq_class& a, const mpq_class& b) {
  const int c = cmp(store(s, a).value, store(s, b).value);
  if (c == 0) return 0;
  return (c < 0) != is_decreasing(s.encoding) ? -1 : 1;
}

std::optional<mpq_class> step(const Setup& s, const mpq_class& d) {
  switch (s.compute) {
    case Compute::float32: return rounded_step<FloatKernel>(s, d);
    case Compute::double_: return rounded_step<DoubleKernel>(s, d);
    case Compute::exact: break;
    case Compute::llvmpipe: throw Error(ErrorCode::internal, "depth: the llvmpipe path is the raster op's");
  }
  return exact_step(s, d);
}

}  // namespace depth

namespace {

using depth::Setup;

// --- Requests --------------------------------------------------------------------------------

std::string string_param(io::Args& req, std::string_view key, std::string_view valid) {
  const json& v = req.param(key);
  if (!v.is_string()) throw Error(ErrorCode::bad_argument, std::string(key) + ": expected a string, one of " + std::string(valid));
  return v.get<std::string>();
}

}  // namespace

Setup depth::read_setup(io::Args& req, const KernelSpec& kernel, bool rasterizer) {
  Setup s;
  s.encoding = parse_depth_encoding(string_param(req, "encoding", depth_encoding_list()));
  s.format = parse_depth_format(string_param(req, "format", depth_format_list()));
  const auto default_path = depth::to_string(depth::default_compute(kernel));
  s.compute = depth::parse_compute(rasterizer ? req.choice("compute", default_path, {"exact", "float32", "double", "llvmpipe"})
                                              : req.choice("compute", default_path, {"exact", "float32", "double"}));
  s.near_ = io::parse_number(req.input("near"), "near");
  if (is_infinite(s.encoding)) {
    if (req.has("far"))
      throw Error(ErrorCode::bad_argument, "far: the infinite encodings (hyperbolic-infinite, reversed-infinite) take no far distance");
  } else {
    s.far_ = io::parse_number(req.input("far"), "far");
  }
  depth::validate(s);
  return s;
}

namespace {

using depth::read_setup;

mpq_class read_distance(io::Args& req, const Setup& s, std::string_view key) {
  const mpq_class d = io::parse_number(req.input(key), key);
  depth::check_distance(s, d, key);
  return d;
}

// --- Cases -----------------------------------------------------------------------------------
// A case is (encoding index, format index, near, far, distances...): far is kept for the
// infinite encodings too (their requests omit it).

Setup case_setup(const double* c, depth::Compute compute) {
  auto index = [](double x, std::size_t count, const char* what) {
    if (!(x >= 0 && x < double(count)) || x != std::floor(x))
      throw Error(ErrorCode::bad_argument, std::string(what) + ": not an index");
    return static_cast<std::size_t>(x);
  };
  Setup s;
  s.encoding = static_cast<DepthEncoding>(index(c[0], depth_encoding_names.size(), "encoding"));
  s.format = static_cast<DepthFormat>(index(c[1], depth_format_names.size(), "format"));
  s.compute = compute;
  if (!std::isfinite(c[2]) || !std::isfinite(c[3])) throw Error(ErrorCode::non_finite, "near or far is not finite");
  s.near_ = mpq_class(c[2]);
  s.far_ = mpq_class(c[3]);
  depth::validate(s);
  return s;
}

mpq_class case_distance(const Setup& s, double x) {
  if (!std::isfinite(x)) throw Error(ErrorCode::non_finite, "distance is not finite");
  const mpq_class d(x);
  depth::check_distance(s, d, "distance");
  return d;
}

// The request of a case; an index that names no encoding or format (a case that no
// generator made) is passed on as the number, for eval to refuse.
json case_base(const double* c) {
  auto name = [](double x, const auto& names) -> json {
    if (x >= 0 && x < double(names.size()) && x == std::floor(x)) return std::string(names[static_cast<std::size_t>(x)]);
    return hexfloat(x);
  };
  json r = {{"encoding", name(c[0], depth_encoding_names)}, {"format", name(c[1], depth_format_names)}, {"near", hexfloat(c[2])}};
  const bool infinite = r["encoding"] == "hyperbolic-infinite" || r["encoding"] == "reversed-infinite";
  if (!infinite) r["far"] = hexfloat(c[3]);
  return r;
}

float to_float(double x) { return static_cast<float>(x); }

// A random float-representable distance range and encoding/format pair.
void generate_setup(Rng& rng, double* c) {
  const auto enc = rng.uniform_int(0, static_cast<std::int64_t>(depth_encoding_names.size()) - 1);
  auto fmt = rng.uniform_int(0, static_cast<std::int64_t>(depth_format_names.size()) - 1);
  if (static_cast<DepthEncoding>(enc) == DepthEncoding::w && is_unorm(static_cast<DepthFormat>(fmt))) fmt += 3;  // a float format
  // One draw per statement: the order of a call's arguments is unspecified, so two draws in one call
  // would make a seed's cases depend on the compiler. This order (exponent first) is the one GCC used
  // when the recorded campaigns were made.
  const int near_exponent = static_cast<int>(rng.uniform_int(-10, 4));
  const double near = std::ldexp(1.0 + double(rng.uniform_int(0, 15)) / 16, near_exponent);
  int span = static_cast<int>(rng.uniform_int(2, 24));
  if (static_cast<DepthEncoding>(enc) == DepthEncoding::w && static_cast<DepthFormat>(fmt) == DepthFormat::float16)
    span = std::min(span, 14 - std::max(0, std::ilogb(near)));  // keep far below 65504
  const double far = to_float(near * std::ldexp(1.0 + double(rng.uniform_int(1, 15)) / 16, span));
  c[0] = double(enc), c[1] = double(fmt), c[2] = near, c[3] = far;
}

// A distance log-uniform in [near, far], float-representable.
double log_uniform(Rng& rng, double near, double far) {
  const double d = to_float(near * std::exp(rng.uniform(0, 1) * std::log(far / near)));
  return std::clamp(d, near, far);
}

double clamp_float(double d, double near, double far) { return std::clamp(static_cast<double>(to_float(d)), near, far); }

// --- The specs -------------------------------------------------------------------------------

// The compute path a kernel stands for (depth::default_compute, by the kernel's type).
template <class K>
depth::Compute compute_of(const K&) {
  if constexpr (std::is_same_v<K, FloatKernel>) return depth::Compute::float32;
  else if constexpr (std::is_same_v<K, DoubleKernel>) return depth::Compute::double_;
  else return depth::Compute::exact;
}

// An answer: the op's result keys as eval writes them, and the compute path that made it
// (an eval answer echoes it in "params"; one without it is judged as the exact path's).
struct DepthAnswer {
  json value;
  depth::Compute compute = depth::Compute::exact;
};

// What the depth ops share: the section, the metadata, the answer's keys and the path.
// Self provides the tags (first: what a wrong answer is), keys, answer(s, c) and failed.
template <class Self>
struct DepthSpec {
  using Answer = DepthAnswer;
  spec::Metadata metadata() const {
    spec::Metadata m;
    m.section = "Depth buffer";  // values and steps are constructions of the compute path
    m.exact_under_exact_kernels = Self::exact_under_exact_kernels;
    return m;
  }
  template <Kernel K>
  Answer run(const K& k, const double* c) const {
    const depth::Compute compute = compute_of(k);
    return {self().answer(case_setup(c, compute), c), compute};
  }
  json answer_json(const Answer& a) const { return a.value; }
  Answer parse_answer(const json& j) const {
    Answer a{json::object(), depth::Compute::exact};
    for (const char* key : Self::keys) {
      if (Self::optional_key(key) && (!j.is_object() || !j.contains(key))) continue;
      a.value[key] = spec::answer_member(j, key);
    }
    if (j.contains("params") && j["params"].is_object() && j["params"].contains("compute") && j["params"]["compute"].is_string())
      a.compute = depth::parse_compute(j["params"]["compute"].get<std::string>());
    return a;
  }
  std::uint32_t judge(const double* c, const Answer& got, const Answer& exact) const {
    return self().failed(got.value, exact.value, c, got.compute) ? Self::tags.bit(Self::first_tag) : 0u;
  }

 private:
  const Self& self() const { return static_cast<const Self&>(*this); }
};

// depth_encode and depth_precision: (encoding, format, near, far, depth).
template <class Self>
struct DistanceSpec : DepthSpec<Self> {
  static constexpr std::size_t case_size = 5;
  static constexpr bool exact_under_exact_kernels = true;
  std::vector<std::string> families() const { return {"log-spaced", "near-plane", "far-plane"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    generate_setup(rng, c);
    const double near = c[2], far = c[3];
    if (family == 0) c[4] = log_uniform(rng, near, far);
    else if (family == 1) c[4] = clamp_float(near * (1 + std::ldexp(double(rng.uniform_int(0, 255)), -23)), near, far);
    else c[4] = clamp_float(far * (1 - std::ldexp(double(rng.uniform_int(0, 255)), -23)), near, far);
  }
  json request(const double* c) const {
    json r = case_base(c);
    r["depth"] = hexfloat(c[4]);
    return r;
  }
};

struct DepthEncodeSpec : DistanceSpec<DepthEncodeSpec> {
  static constexpr auto tags = spec::tag_table(tags::depth_arithmetic, tags::non_finite);
  static constexpr const tags::TagInfo& first_tag = tags::depth_arithmetic;
  static constexpr const char* keys[] = {"value", "code"};
  static bool optional_key(std::string_view key) { return key == "code"; }  // the float formats store no code
  std::string name() const { return "depth_encode"; }
  std::string summary() const {
    return "the depth buffer's stored value and code for a surface at distance `depth` under an encoding, a format and a compute path";
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const Setup s = read_setup(req, kernel);
    return encode(s, read_distance(req, s, "depth"));
  }
  json example() const {
    return {{"encoding", "hyperbolic"}, {"format", "unorm24"}, {"compute", "exact"}, {"near", 1}, {"far", 101}, {"depth", "101/11"}};
  }
  json answer(const Setup& s, const double* c) const { return encode(s, case_distance(s, c[4])); }
  bool failed(const json& kernel, const json& exact, const double*, depth::Compute) const { return kernel != exact; }

 private:
  static json encode(const Setup& s, const mpq_class& d) {
    const StoredDepth v = depth::store(s, d);
    json a = {{"value", io::coordinate(v.value)}};
    if (v.has_code) a["code"] = v.code;
    return a;
  }
};

json step_json(const std::optional<mpq_class>& step) { return step ? io::coordinate(*step) : json(nullptr); }

struct DepthPrecisionSpec : DistanceSpec<DepthPrecisionSpec> {
  static constexpr auto tags = spec::tag_table(tags::depth_arithmetic, tags::non_finite);
  static constexpr const tags::TagInfo& first_tag = tags::depth_arithmetic;
  static constexpr const char* keys[] = {"step"};
  static bool optional_key(std::string_view) { return false; }
  std::string name() const { return "depth_precision"; }
  std::string summary() const {
    return "the resolvable step at distance `depth`: how much farther the next distance stored differently is (null: none in range)";
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const Setup s = read_setup(req, kernel);
    return {{"step", step_json(depth::step(s, read_distance(req, s, "depth")))}};
  }
  json example() const {
    return {{"encoding", "reversed"}, {"format", "float32"}, {"compute", "float32"}, {"near", "1/10"}, {"far", 1000}, {"depth", 500}};
  }
  json answer(const Setup& s, const double* c) const { return {{"step", step_json(depth::step(s, case_distance(s, c[4])))}}; }
  // A rounded path resolves distances of its own precision only: its step ends half-way
  // between two of them. It fails when it differs from the exact step by more than two
  // spacings of its distances there (or one step is null and the other not).
  bool failed(const json& kernel, const json& exact, const double* c, depth::Compute compute) const {
    const json& k = kernel.at("step");
    const json& e = exact.at("step");
    if (k.is_null() || e.is_null()) return k.is_null() != e.is_null();
    if (compute == depth::Compute::exact) return k != e;
    const mpq_class ks = io::parse_number(k, "answer.step"), es = io::parse_number(e, "step");
    const double at = mpq_class(es + c[4]).get_d();
    const int bits = compute == depth::Compute::float32 ? 23 : 52;
    const mpq_class spacing(std::ldexp(2.0, std::ilogb(at) - bits));
    return abs(ks - es) > spacing;
  }
};

std::string nearer_word(int r) { return r < 0 ? "a" : (r > 0 ? "b" : "tie"); }

// depth_resolve: (encoding, format, near, far, a, b).
struct DepthResolveSpec : DepthSpec<DepthResolveSpec> {
  static constexpr std::size_t case_size = 6;
  static constexpr auto tags = spec::tag_table(tags::z_fight, tags::non_finite);
  static constexpr const tags::TagInfo& first_tag = tags::z_fight;
  static constexpr const char* keys[] = {"nearer"};
  static bool optional_key(std::string_view) { return false; }
  // Storage rounding ties surfaces even in exact arithmetic: z-fighting is measured there too.
  static constexpr bool exact_under_exact_kernels = false;
  std::string name() const { return "depth_resolve"; }
  std::string summary() const {
    return "which of two surfaces at distances a and b the depth test keeps (less, or greater for the reversed encodings); tie when "
           "their stored depths are equal";
  }
  json eval(io::Args& req, const KernelSpec& kernel) const {
    const Setup s = read_setup(req, kernel);
    const mpq_class a = read_distance(req, s, "a"), b = read_distance(req, s, "b");
    return {{"nearer", nearer_word(depth::resolve(s, a, b))}};
  }
  json example() const {
    return {{"encoding", "hyperbolic"}, {"format", "unorm16"}, {"compute", "float32"}, {"near", "1/10"}, {"far", 1000}, {"a", 500}, {"b", 500.5}};
  }
  std::vector<std::string> families() const { return {"near-coplanar", "separated", "random"}; }
  void generate(std::size_t family, Rng& rng, double* c) const {
    generate_setup(rng, c);
    const double near = c[2], far = c[3];
    const double a = log_uniform(rng, near, far);
    double b;
    if (family == 0) {  // a few float ulps apart, or the same surface
      const auto k = rng.uniform_int(-64, 64);
      b = clamp_float(a + double(k) * std::ldexp(1.0, std::ilogb(a) - 23), near, far);
    } else if (family == 1) {  // a relative gap of 2^-4 ... 2^-30
      const double gap = std::ldexp(1.0, -static_cast<int>(rng.uniform_int(4, 30)));
      b = clamp_float(rng.coin() ? a * (1 + gap) : a * (1 - gap), near, far);
    } else {
      b = log_uniform(rng, near, far);
    }
    c[4] = a, c[5] = b;
  }
  json request(const double* c) const {
    json r = case_base(c);
    r["a"] = hexfloat(c[4]);
    r["b"] = hexfloat(c[5]);
    return r;
  }
  json answer(const Setup& s, const double* c) const {
    return {{"nearer", nearer_word(depth::resolve(s, case_distance(s, c[4]), case_distance(s, c[5])))}};
  }
  // The exact answer is the nearer surface (tie only for equal distances), whatever the
  // exact path's storage says.
  bool failed(const json& kernel, const json&, const double* c, depth::Compute) const {
    const int truth = c[4] < c[5] ? -1 : (c[4] > c[5] ? 1 : 0);
    return kernel.at("nearer") != nearer_word(truth);
  }
  // Invariant: with the exact format and the exact path the test always keeps the nearer.
  std::optional<std::string> invariant_violation(const double* c) const {
    try {
      Setup s = case_setup(c, depth::Compute::exact);
      s.format = DepthFormat::exact;
      const mpq_class a = case_distance(s, c[4]), b = case_distance(s, c[5]);
      const int truth = a < b ? -1 : (a > b ? 1 : 0);
      if (depth::resolve(s, a, b) != truth) return std::string("misorders the surfaces with the exact format and path");
    } catch (const Error&) {
    }
    return std::nullopt;
  }
  // The two surfaces on a distance axis around them, the edges of the depth cells there
  // (as the kernel's path stores them), and what the test kept.
  std::string picture(const double* c, const std::optional<Answer>&, const std::optional<Answer>&, const std::string& kernel, int w,
                      int h) const {
    try {
      const Setup s = case_setup(c, depth::default_compute(parse_kernel(kernel)));
      const mpq_class a = case_distance(s, c[4]), b = case_distance(s, c[5]);
      const double lo = std::min(c[4], c[5]), hi = std::max(c[4], c[5]);
      const double pad = hi > lo ? (hi - lo) * 1.5 : std::max(lo * 1e-6, 1e-300);
      const double x0 = lo - pad, x1 = hi + pad;
      auto X = [&](double d) { return 20 + (d - x0) / (x1 - x0) * (w - 40); };
      const double y = h / 2.0 + 6;
      std::string body = svg::line(20, y, w - 20, y, "#888", 1);
      // Cell edges from the left end, at most 40 of them.
      mpq_class at = std::max(mpq_class(x0), s.near_);
      for (int i = 0; i < 40; ++i) {
        const auto st = depth::step(s, at);
        if (!st) break;
        at += *st;
        if (at.get_d() > x1) break;
        body += svg::line(X(at.get_d()), y - 14, X(at.get_d()), y + 14, "#bf8700", 1);
        at += mpq_class(*st == 0 ? mpq_class(at / mpq_class(mpz_class(1) << 40)) : mpq_class(*st / mpq_class(mpz_class(1) << 30)));
      }
      body += svg::circle(X(c[4]), y, 5, "#1f6feb") + svg::text(X(c[4]), y - 18, "a", 12, "#1f6feb", "middle");
      body += svg::circle(X(c[5]), y, 5, "#d1242f") + svg::text(X(c[5]), y + 26, "b", 12, "#d1242f", "middle");
      const int truth = a < b ? -1 : (a > b ? 1 : 0);
      std::string out = svg::open(w, h) + svg::rect(0, 0, w, h, "#fbfbf8", "#ddd") + body;
      out += svg::text(6, 14, "exact: " + nearer_word(truth) + " nearer; " + std::string(to_string(s.encoding)) + " " +
                                  std::string(to_string(s.format)) + " (" + std::string(depth::to_string(s.compute)) + ")",
                       11);
      out += svg::text(6, 28, kernel + ": " + nearer_word(depth::resolve(s, a, b)), 11, "#d1242f");
      out += svg::text(6, h - 6, "orange: edges of the stored depth cells", 9, "#777");
      return out + svg::close();
    } catch (const Error&) {
      return {};
    }
  }
};

}  // namespace

void add_depth_ops(std::vector<OpPtr>& ops) {
  ops.push_back(make_spec_op<DepthEncodeSpec>());
  ops.push_back(make_spec_op<DepthResolveSpec>());
  ops.push_back(make_spec_op<DepthPrecisionSpec>());
}

}  // namespace sightline
