// Every kernel that needs no CGAL headers (CGAL's adapters are in cgal.hpp, which is slow
// to compile: include it only where it is needed).
#pragma once

#include <sightline/geom/kernel/concept.hpp>
#include <sightline/geom/kernel/double_kernel.hpp>
#include <sightline/geom/kernel/exact_kernel.hpp>
#include <sightline/geom/kernel/filtered_kernel.hpp>
#include <sightline/geom/kernel/float_kernel.hpp>
#include <sightline/geom/kernel/implicit_kernel.hpp>
#include <sightline/geom/kernel/mpfr_kernel.hpp>

namespace sightline {
static_assert(Kernel<FloatKernel>);
static_assert(Kernel<DoubleKernel>);
static_assert(Kernel<FilteredKernel>);
static_assert(Kernel<ExactKernel>);
static_assert(Kernel<MpfrKernel>);
static_assert(Kernel<ImplicitKernel> && ImplicitPoints<ImplicitKernel>);
static_assert(!ImplicitPoints<ExactKernel>);
}  // namespace sightline
