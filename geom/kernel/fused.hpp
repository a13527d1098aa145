// Fused multiply-add in a kernel's arithmetic: a * b + c rounded once. For binary floating
// point FT (float, double kernels and the ones built on double) that is std::fma, what FMA
// hardware and LLVM's llvm.fmuladd compute; for exact number types it is the exact value.
// The depth models that reproduce a GPU's operation order (geom/depth/llvmpipe_depth.hpp)
// need it where the GPU fuses.
#pragma once

#include <cmath>
#include <type_traits>

#include <sightline/geom/kernel/concept.hpp>

namespace sightline {

template <Kernel K>
typename K::FT fused_multiply_add(const K&, const typename K::FT& a, const typename K::FT& b, const typename K::FT& c) {
  using FT = typename K::FT;
  if constexpr (std::is_floating_point_v<FT>) return std::fma(a, b, c);
  else return FT(a * b + c);
}

}  // namespace sightline
