#include <sightline/fuzz/engine/kernel_spec.hpp>

#include <charconv>

#include <sightline/predicates/error.hpp>
#include <sightline/predicates/mpfr_number.hpp>

namespace sightline {

std::string KernelSpec::name() const {
  switch (family) {
    case KernelFamily::float_: return "float";
    case KernelFamily::double_: return "double";
    case KernelFamily::filtered: return "filtered";
    case KernelFamily::exact: return "exact";
    case KernelFamily::mpfr: return "mpfr:" + std::to_string(bits);
    case KernelFamily::cgal_epick: return "cgal-epick";
    case KernelFamily::cgal_epeck: return "cgal-epeck";
    case KernelFamily::implicit: return "implicit";
  }
  return "?";
}

KernelSpec KernelSpec::reference() const {
  return family == KernelFamily::filtered ? KernelSpec{KernelFamily::exact, 0} : KernelSpec{KernelFamily::filtered, 0};
}

KernelSpec parse_kernel(std::string_view name) {
  if (name == "float") return {KernelFamily::float_, 0};
  if (name == "double") return {KernelFamily::double_, 0};
  if (name == "filtered") return {KernelFamily::filtered, 0};
  if (name == "exact") return {KernelFamily::exact, 0};
  if (name == "cgal-epick") return {KernelFamily::cgal_epick, 0};
  if (name == "cgal-epeck") return {KernelFamily::cgal_epeck, 0};
  if (name == "implicit") return {KernelFamily::implicit, 0};
  if (name.rfind("mpfr:", 0) == 0) {
    const auto digits = name.substr(5);
    int bits = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), bits);
    if (ec != std::errc() || ptr != digits.data() + digits.size() || digits.empty())
      throw Error(ErrorCode::unknown_kernel, "kernel \"" + std::string(name) + "\": mpfr:N needs an integer N");
    if (bits < MpfrNumber::min_bits || bits > MpfrNumber::max_bits)
      throw Error(ErrorCode::unknown_kernel, "kernel \"" + std::string(name) + "\": N must be between " +
                                                 std::to_string(MpfrNumber::min_bits) + " and " +
                                                 std::to_string(MpfrNumber::max_bits));
    return {KernelFamily::mpfr, bits};
  }
  throw Error(ErrorCode::unknown_kernel, "unknown kernel \"" + std::string(name) +
                                             "\"; kernels are float, double, filtered, exact, mpfr:N (2 <= N <= 4096), "
                                             "cgal-epick, cgal-epeck, implicit");
}

std::vector<KernelSpec> parse_kernel_list(std::string_view list) {
  std::vector<KernelSpec> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const auto comma = list.find(',', start);
    const auto item = list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item.empty()) throw Error(ErrorCode::unknown_kernel, "empty kernel name in \"" + std::string(list) + "\"");
    out.push_back(parse_kernel(item));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

void throw_unsupported_kernel(std::string_view op, const KernelSpec& spec) {
  throw Error(ErrorCode::bad_argument, "op " + (op.empty() ? std::string("(this one)") : std::string(op)) +
                                           " does not support kernel \"" + spec.name() +
                                           "\" yet (the implicit kernel runs bsp_build, bsp_order, clip2d and clip_crack; docs/kernels.md)");
}

std::vector<KernelInfo> kernel_catalogue() {
  return {
      {"float", PrecisionTag::inexact, false, "IEEE binary32", "what GPU and game code does"},
      {"double", PrecisionTag::inexact, false, "IEEE binary64", "what most modelling code does"},
      {"filtered", PrecisionTag::filtered, false, "IEEE binary64",
       "exact decisions at double speed: static filter, stack expansions, GMP last"},
      {"exact", PrecisionTag::exact, true, "GMP rationals", "the oracle"},
      {"mpfr:N", PrecisionTag::inexact, false, "MPFR, N-bit mantissa (2 <= N <= 4096)", "precision sweeps"},
      {"cgal-epick", PrecisionTag::exact, false, "double (CGAL Epick)", "interop and a second opinion"},
      {"cgal-epeck", PrecisionTag::exact, true, "lazy exact rationals (CGAL Epeck)", "interop and a second opinion"},
      {"implicit", PrecisionTag::filtered, true, "IEEE binary64 inputs; constructed points kept as the input points that define them",
       "exact answers at close to double speed (bsp_build and bsp_order so far; other ops refuse it)"},
  };
}

}  // namespace sightline
