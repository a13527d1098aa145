// Kernels by name, as eval and the CLI spell them: float, double, filtered, exact, mpfr:N,
// cgal-epick, cgal-epeck, implicit. `with_kernel` turns a name into a kernel object for generic code;
// it includes CGAL, so only the op translation units include this header's dispatch part.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <sightline/predicates/sign.hpp>

namespace sightline {

enum class KernelFamily { float_, double_, filtered, exact, mpfr, cgal_epick, cgal_epeck, implicit };

struct KernelSpec {
  KernelFamily family = KernelFamily::exact;
  int bits = 0;  // mpfr only
  std::string name() const;
  // The kernel whose answers count as exact for differential comparisons with this one:
  // `filtered` for every kernel but `filtered` itself, which is checked against `exact`.
  KernelSpec reference() const;
  bool operator==(const KernelSpec&) const = default;
};

// Parses a kernel name; throws Error(unknown_kernel) naming the valid ones.
KernelSpec parse_kernel(std::string_view name);
std::vector<KernelSpec> parse_kernel_list(std::string_view comma_separated);

struct KernelInfo {
  std::string name;
  PrecisionTag predicates;
  bool exact_constructions;
  std::string numbers;
  std::string role;
};
// Every kernel family (mpfr listed as "mpfr:N").
std::vector<KernelInfo> kernel_catalogue();

// The refusal of an op (named `op`, or empty) for a kernel its algorithm bodies do not
// support yet: Error(bad_argument) naming both (today: `implicit` outside bsp_build and
// bsp_order).
[[noreturn]] void throw_unsupported_kernel(std::string_view op, const KernelSpec& spec);

}  // namespace sightline
