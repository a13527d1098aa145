// Runs generic code with the kernel object a KernelSpec names. Includes CGAL's kernels
// (slow to compile): only op translation units include it.
//
// `implicit` runs only where the algorithm bodies support implicit points: an op that
// supports it calls with_kernel_or_implicit (and says so in Op::supports_kernel); plain
// with_kernel refuses it with Error(bad_argument), so an op that does not support it yet
// never computes a (rounded, wrong) answer under its name.
#pragma once

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/geom/kernel/cgal.hpp>
#include <sightline/geom/kernel/kernels.hpp>

namespace sightline {

template <class F>
decltype(auto) with_kernel(const KernelSpec& spec, F&& f) {
  switch (spec.family) {
    case KernelFamily::float_: return f(FloatKernel{});
    case KernelFamily::double_: return f(DoubleKernel{});
    case KernelFamily::filtered: return f(FilteredKernel{});
    case KernelFamily::exact: return f(ExactKernel{});
    case KernelFamily::mpfr: return f(MpfrKernel{spec.bits});
    case KernelFamily::cgal_epick: return f(CgalEpickKernel{});
    case KernelFamily::cgal_epeck: return f(CgalEpeckKernel{});
    case KernelFamily::implicit: throw_unsupported_kernel({}, spec);
  }
  return f(ExactKernel{});
}

// with_kernel, and the implicit kernel too (for bodies that support implicit points).
template <class F>
decltype(auto) with_kernel_or_implicit(const KernelSpec& spec, F&& f) {
  if (spec.family == KernelFamily::implicit) return f(ImplicitKernel{});
  return with_kernel(spec, std::forward<F>(f));
}

}  // namespace sightline
