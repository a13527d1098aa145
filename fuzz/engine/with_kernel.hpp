// Runs generic code with the kernel object a KernelSpec names. Includes CGAL's kernels
// (slow to compile): only op translation units include it.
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
  }
  return f(ExactKernel{});
}

}  // namespace sightline
