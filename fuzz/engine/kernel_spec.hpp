// Kernels by name, as eval and the CLI spell them: float, double, filtered, exact, mpfr:N,
// cgal-epick, cgal-epeck. `with_kernel` turns a name into a kernel object for generic code;
// it includes CGAL, so only the op translation units include this header's dispatch part.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <sightline/predicates/sign.hpp>

namespace sightline {

enum class KernelFamily { float_, double_, filtered, exact, mpfr, cgal_epick, cgal_epeck };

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

}  // namespace sightline
