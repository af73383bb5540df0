/* ----------------------------------------------------------------------
   Sub-particle DEM toolkit: parameters of the hooke/bond contact model.

   Reads and checks the per-type-pair coefficients of model hooke/bond
   (fix property/global ... peratomtypepair) and its pair_style keywords.
   Every bad value stops the run with a message naming the coefficient,
   the type pair and the value. See plugin/doc/hooke_bond.md.

   Distributed under the GNU General Public License, version 2 or later,
   as LIGGGHTS itself.
------------------------------------------------------------------------- */

#ifndef HOOKE_BOND_PARAMETERS_H_
#define HOOKE_BOND_PARAMETERS_H_

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include "error.h"
#include "input.h"
#include "lammps.h"
#include "property_registry.h"
#include "global_properties.h"
#include "settings.h"

namespace LIGGGHTS {
namespace HookeBond {

using namespace LAMMPS_NS;

// Stop unless every entry of a per-type-pair matrix lies in [lo, hi] (strict lower
// bound when lo_open). Called once per run from connectToProperties().
inline void check_matrix(LAMMPS *lmp, double **m, int ntypes, const char *name,
                         double lo, bool lo_open, const char *what)
{
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      const double v = m[i][j];
      const bool bad = !std::isfinite(v) || (lo_open ? v <= lo : v < lo);
      if (bad) {
        char buf[512];
        snprintf(buf, sizeof(buf),
                 "model hooke/bond: coefficient %s for atom types %d %d is %g; it must be %s",
                 name, i, j, v, what);
        lmp->error->all(FLERR, buf);
      }
    }
}

inline MatrixProperty *createBondNormalStrength(PropertyRegistry &registry, const char *caller, bool)
{
  return MODEL_PARAMS::createPerTypePairProperty(registry, "bondNormalStrength", caller);
}

inline MatrixProperty *createBondTangentialStrength(PropertyRegistry &registry, const char *caller, bool)
{
  return MODEL_PARAMS::createPerTypePairProperty(registry, "bondTangentialStrength", caller);
}

// Find "keyword value" among the arguments of the pair_style command being executed
// (input->arg holds them while pair_style runs). LIGGGHTS' DoubleSetting reads numbers
// with atof, which turns a typo into 0 without a word; this reads them strictly.
// Returns NULL when the keyword is absent.
inline const char *keyword_value(LAMMPS *lmp, const char *keyword)
{
  Input *in = lmp->input;
  if (!in || !in->arg) return NULL;
  for (int a = 0; a + 1 < in->narg; a++)
    if (strcmp(in->arg[a], keyword) == 0) return in->arg[a + 1];
  return NULL;
}

inline double strict_number(LAMMPS *lmp, const char *keyword, const char *text)
{
  char *end = NULL;
  errno = 0;
  const double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    char buf[512];
    snprintf(buf, sizeof(buf), "model hooke/bond: keyword %s expects a number, got '%s'", keyword, text);
    lmp->error->all(FLERR, buf);
  }
  return v;
}

// Read a numeric keyword strictly, check its range, return default when absent.
inline double number_keyword(LAMMPS *lmp, const char *keyword, double def,
                             double lo, bool lo_open, const char *what)
{
  const char *text = keyword_value(lmp, keyword);
  if (!text) return def;
  const double v = strict_number(lmp, keyword, text);
  if (lo_open ? v <= lo : v < lo) {
    char buf[512];
    snprintf(buf, sizeof(buf), "model hooke/bond: %s %g is out of range; it must be %s", keyword, v, what);
    lmp->error->all(FLERR, buf);
  }
  return v;
}

// ---------------------------------------------------------------------------------
// The keywords of `pair_style gran model hooke/bond`: one table each, the only place
// where a keyword's name, default, range and message are written.

// numeric keywords
enum NumberKeyword {
  TEMPERATURE_FACTOR,     // f, a number or v_name (resolved by the model)
  BOND_FORM_UNTIL,        // last time step at which bonds form
  BOND_GAP,               // bonds form at r <= (1 + gap)(r_i + r_j)
  ROLLING_FACTOR,         // k_roll = factor K_N a^2
  TWISTING_FACTOR,        // k_twist = factor K_T a^2
  MAX_OVERLAP,            // overlap guard, fraction of the smaller radius
  STRENGTH_WEIBULL,       // Weibull modulus m of the bond strengths (0: no scatter)
  STRENGTH_SEED,          // seed of the bond strength draw
  CREEP_TIME,             // Maxwell time tau0 of the bond creep at f = 1 (0: no creep)
  CREEP_EXPONENT,         // tau(f) = tau0 f^q
  CREEP_YIELD,            // creep only beyond this fraction of the bond's strengths
  CREEP_MAX_STRETCH,      // a bond crept longer than (1 + this) x its formed length breaks
  CREEP_MIN_LENGTH,       // the rest length never creeps below this fraction of its formed length
  CREEP_STRESS_EXPONENT,  // Norton exponent n of the creep rate (1: linear, a Maxwell dashpot)
  CREEP_SHEAR_YIELD,      // the tangential spring creeps beyond this fraction of R_TB (-1: CREEP_YIELD)
  CREEP_HARDENING,        // the normal yield force rises by this x K_N x the crept length (0: none)
  ADHESION_AGE,           // new contacts bond after touching this long (s)
  ADHESION_STRENGTH,      // strength of a bond formed by adhesion, fraction of R_NB, R_TB
  N_NUMBER_KEYWORDS
};

struct NumberSpec {
  const char *name;
  double def;             // value when the keyword is absent
  double lo;              // lower bound ...
  bool lo_open;           // ... excluded (true) or included (false)
  const char *range;      // the bound in words, for the error message
};

inline const NumberSpec &number_spec(int k)
{
  static const NumberSpec table[N_NUMBER_KEYWORDS] = {
    { "temperatureFactor",       1.0,   0.0,     true,  "> 0" },
    { "bondFormUntil",           0.0,   -1.0e18, false, "a time step number" },
    { "bondGap",                 0.0,   0.0,     false, ">= 0 (a fraction of r_i + r_j)" },
    { "rollingStiffnessFactor",  0.25,  0.0,     false, ">= 0" },
    { "twistingStiffnessFactor", 0.5,   0.0,     false, ">= 0" },
    { "maxOverlap",              0.5,   0.0,     true,  "> 0 (a fraction of the smaller radius)" },
    { "bondStrengthWeibull",     0.0,   0.0,     false, ">= 0 (the Weibull modulus m of the bond strengths; 0: no scatter)" },
    { "bondStrengthSeed",        1.0,   0.0,     false, "an integer >= 0" },
    { "bondCreepTime",           0.0,   0.0,     false, ">= 0 (s; the bonds' Maxwell time at temperatureFactor 1, 0: no creep)" },
    { "bondCreepExponent",       1.0,   -1.0e3,  false, "a number (tau = bondCreepTime f^q)" },
    { "bondCreepYield",          0.5,   0.0,     false, ">= 0 (a fraction of the bond's strengths)" },
    { "bondCreepMaxStretch",     0.2,   0.0,     true,  "> 0 (a fraction of the bond's formed length)" },
    { "bondCreepMinLength",      1.0,   0.0,     true,  "> 0 and <= 1 (a fraction of the bond's formed length)" },
    { "bondCreepStressExponent", 1.0,   1.0,     false, ">= 1 (Norton exponent n of the creep rate; 1: linear)" },
    { "bondCreepShearYield",     -1.0,  -1.0,    false, ">= 0 (a fraction of the bond's R_TB), or -1: bondCreepYield's value" },
    { "bondCreepHardening",      0.0,   0.0,     false, ">= 0 (the hardening modulus, a fraction of K_N; 0: none)" },
    { "adhesionAge",             0.0,   0.0,     false, ">= 0 (s)" },
    { "adhesionStrength",        0.5,   0.0,     true,  "> 0 (a fraction of R_NB and R_TB)" },
  };
  return table[k];
}

// on/off keywords
enum SwitchKeyword {
  TANGENTIAL_DAMPING,       // tangential dashpot C_T
  ABSOLUTE_DAMPING,         // gamman_abs/gammat_abs (kg/s) instead of mass-scaled gamman/gammat
  DAMPING_FOLLOWS_FACTOR,   // damping times sqrt(f): constant damping ratio
  BOND_REFERENCE_FORMATION, // rest length = distance at formation (else r_i + r_j)
  BOND_HEALING,             // a broken bond may form again while formation is on
  BOND_SHEAR_YIELD,         // eq. 5 read literally: slip back to mu F_N, the bond holds
  BOND_ADHESION,            // sub-particles of an agglomerate touching after formation bond again
  N_SWITCH_KEYWORDS
};

struct SwitchSpec {
  const char *name;
  bool def;
};

inline const SwitchSpec &switch_spec(int k)
{
  static const SwitchSpec table[N_SWITCH_KEYWORDS] = {
    { "tangential_damping",        true  },
    { "absolute_damping",          false },
    { "dampingFollowsTemperature", true  },
    { "bondReferenceFormation",    false },
    { "bondHealing",               false },
    { "bondShearYield",            false },
    { "bondAdhesion",              false },
  };
  return table[k];
}

// The values of all keywords. LIGGGHTS' Settings parser must know every keyword (it
// refuses unknown ones) and reads numbers with atof, which turns a typo into 0 without
// a word; the numbers registered with it are therefore read again strictly (parse()).
struct Keywords {
  double number[N_NUMBER_KEYWORDS];
  bool on[N_SWITCH_KEYWORDS];

  Keywords()
  {
    for (int k = 0; k < N_NUMBER_KEYWORDS; k++) number[k] = number_spec(k).def;
    for (int k = 0; k < N_SWITCH_KEYWORDS; k++) on[k] = switch_spec(k).def;
  }

  void register_all(Settings &settings)
  {
    for (int k = 0; k < N_SWITCH_KEYWORDS; k++)
      settings.registerOnOff(switch_spec(k).name, on[k], switch_spec(k).def);
    for (int k = 0; k < N_NUMBER_KEYWORDS; k++)
      settings.registerDoubleSetting(number_spec(k).name, number[k], number_spec(k).def);
  }

  // Every numeric keyword read strictly and checked against its range; `skip` is left
  // as the parser set it (a keyword the caller reads itself, e.g. one naming a variable).
  void parse(LAMMPS *lmp, int skip = -1)
  {
    for (int k = 0; k < N_NUMBER_KEYWORDS; k++) {
      if (k == skip) continue;
      const NumberSpec &s = number_spec(k);
      number[k] = number_keyword(lmp, s.name, s.def, s.lo, s.lo_open, s.range);
    }
  }
};

}  // namespace HookeBond
}  // namespace LIGGGHTS

#endif
