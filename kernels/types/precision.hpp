#pragma once
// The floating-point type of grain and grid data, chosen at configure time (GRT_PRECISION).
// The pressure unknown is always double (DESIGN.md §1: overpressures are ~0.3 % of P0).

namespace grt {

#if defined(GRT_PRECISION_FLOAT)
using Real = float;
inline constexpr const char* precision_name = "float";
#else
using Real = double;
inline constexpr const char* precision_name = "double";
#endif

}  // namespace grt
