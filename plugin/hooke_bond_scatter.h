/* ----------------------------------------------------------------------
   Sub-particle DEM toolkit: bond strength scatter of the hooke/bond model.

   Each bond draws one strength factor w at formation; its normal and tangential
   strengths are w R_NB and w R_TB. w follows a Weibull law of modulus m and unit
   mean, F(w) = 1 - exp(-(w / lambda)^m), lambda = 1 / Gamma(1 + 1/m), and is a pure
   function of the pair's two atom ids and a seed: the same bond gets the same factor
   on any number of MPI ranks, in any order of the pair loop, after a restart and when
   a healed bond forms again. See plugin/doc/hooke_bond.md ("Bond strength scatter").

   Distributed under the GNU General Public License, version 2 or later,
   as LIGGGHTS itself.
------------------------------------------------------------------------- */

#ifndef HOOKE_BOND_SCATTER_H_
#define HOOKE_BOND_SCATTER_H_

#include <cmath>
#include <stdint.h>

namespace LIGGGHTS {
namespace HookeBond {

// splitmix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer; successive
// outputs of x + k * 0x9E3779B97F4A7C15 pass BigCrush.
inline uint64_t splitmix64(uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform u in (0, 1) for the unordered pair {tag_a, tag_b} and a seed:
// 53 random bits, centred in their interval (never 0, never 1).
inline double pair_uniform(int tag_a, int tag_b, uint64_t seed)
{
  const uint64_t lo = static_cast<uint32_t>(tag_a < tag_b ? tag_a : tag_b);
  const uint64_t hi = static_cast<uint32_t>(tag_a < tag_b ? tag_b : tag_a);
  const uint64_t h = splitmix64(splitmix64(seed) ^ ((lo << 32) | hi));
  return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);   // 2^-53
}

// Largest quantile drawn: the one bond in 10^6 above it is given this value, so
// that the strongest bond's breaking stretch is known in advance (the contact
// distance must reach it).
inline double weibull_top_quantile() { return 1.0 - 1.0e-6; }

// Weibull factor of unit mean for a probability u: w = lambda (-ln(1 - u))^(1/m).
inline double weibull_unit_mean(double u, double m)
{
  if (u > weibull_top_quantile()) u = weibull_top_quantile();
  const double lambda = 1.0 / tgamma(1.0 + 1.0 / m);
  return lambda * pow(-log1p(-u), 1.0 / m);
}

// The strongest factor any bond can get (for the contact distance).
inline double weibull_max_factor(double m) { return weibull_unit_mean(weibull_top_quantile(), m); }

// The strength factor of the bond between atoms tag_a and tag_b.
inline double bond_strength_factor(int tag_a, int tag_b, double m, uint64_t seed)
{
  return weibull_unit_mean(pair_uniform(tag_a, tag_b, seed), m);
}

}  // namespace HookeBond
}  // namespace LIGGGHTS

#endif
