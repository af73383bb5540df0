/* ----------------------------------------------------------------------
   Sub-particle DEM toolkit: contact model hooke/bond

   Sub-spheres of one agglomerate are held by breakable adhesive bonds
   (Powder Technology 320 (2017) 586-593, section 2.1, eq. 1-5):

     bonded pair     normal:      F_N = K_N (d0 - r) - C_N v_n, carries tension
                                  until the elastic tension K_N (r - d0) > R_NB
                     tangential:  Cundall-Strack spring K_T, limit mu F_N + R_TB;
                                  beyond it the bond breaks and F_T = mu F_N
                                  (bondShearYield on: the bond slips back to
                                  F_T = mu F_N and holds; only tension breaks it)
                     rotation:    rolling and twisting springs (bond resistance)
     unbonded pair   Hooke spring-dashpot without tension, Coulomb friction mu F_N

   temperatureFactor F multiplies K_N, K_T, R_NB, R_TB and mu together
   (the paper's Table 2), evaluated every step: a number, an equal-style
   variable, or a field (an atom-style variable or a per-atom property: one
   factor per sub-particle, a pair at their harmonic mean; hooke_bond_field.h).

   The whole pair law lives in this one normal model (used with tangential
   and rolling models off) because a bond acts both when the spheres overlap
   (surfacesIntersect) and when they are pulled apart (surfacesClose), and
   the stock tangential/rolling models clear their history and cap friction
   at mu |F_N| there. Documentation: plugin/doc/hooke_bond.md

   Distributed under the GNU General Public License, version 2 or later,
   as LIGGGHTS itself.
------------------------------------------------------------------------- */

#ifdef NORMAL_MODEL
NORMAL_MODEL(HOOKE_BOND,hooke/bond,20)
#else
#ifndef NORMAL_MODEL_HOOKE_BOND_H_
#define NORMAL_MODEL_HOOKE_BOND_H_
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <vector>
#include "contact_models.h"
#include "normal_model_base.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"
#include "variable.h"
#include "hooke_bond_parameters.h"
#include "hooke_bond_scatter.h"
#include "hooke_bond_field.h"

// the pair law's parts, inlined into pair_force whatever the inliner's size limits say (the
// per-pair cost of the split law is that of one function: benchmarks/contact_kernel.py)
#define HOOKE_BOND_HOT __attribute__((always_inline))

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class NormalModel<HOOKE_BOND> : public NormalModelBase
  {
    // bond state kept in the contact history (slot 0)
    enum { UNBONDED = 0, BONDED = 1, BROKEN_TENSION = 2, BROKEN_SHEAR = 3 };
    // dt_crit = dt_crit_coeff() exp(-damping_stability() zeta) sqrt(m_min / k_max), zeta the
    // normal damping ratio of the lightest pair (both measured: plugin/doc/hooke_bond.md)
    static double dt_crit_coeff() { return HookeBond::Constants::dt_crit_coeff(); }
    static double damping_stability() { return HookeBond::Constants::damping_stability(); }

  public:
    NormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      NormalModelBase(lmp, hsetup, c),
      k_n(NULL), k_t(NULL), gamma_n(NULL), gamma_t(NULL), coeff_frict(NULL),
      strength_n(NULL), strength_t(NULL),
      factor(1.0), factor_var(-1), factor_property(false), h_strength(-1), h_length0(-1), h_age(-1),
      fix_adhered(NULL), bond_form_until(0), forming(false), adopting(true), damping_scale(1.0),
      fix_agglomerate(NULL), fix_broken(NULL), fix_intact(NULL),
      fix_broken_tension(NULL), fix_broken_shear(NULL),
      m_min(0.0), kn_max(0.0), kt_max(0.0), gamma_over_sqrt_kn(0.0), zeta_base(0.0), dt_crit_base(0.0)
    {
      if (c->is_wall())
        error->all(FLERR, "model hooke/bond bonds sub-particles to each other and cannot be used "
                          "on a fix wall/gran; give the wall 'model hooke/stiffness tangential history'");
      factor_name[0] = '\0';
      reach.stretch = reach.formed = reach.full = reach.floor = reach.seen = 0.0;
      reach.adaptive = false;
      pass.adopt = false;
      type_row = 0;
      h_state  = hsetup->add_history_value("bond_state", "0");
      h_shear  = hsetup->add_history_value("bond_shear_x", "1");
                 hsetup->add_history_value("bond_shear_y", "1");
                 hsetup->add_history_value("bond_shear_z", "1");
      h_roll   = hsetup->add_history_value("bond_roll_x", "1");
                 hsetup->add_history_value("bond_roll_y", "1");
                 hsetup->add_history_value("bond_roll_z", "1");
      h_twist  = hsetup->add_history_value("bond_twist", "0");
      h_length = hsetup->add_history_value("bond_length", "0");
    }

    void registerSettings(Settings & settings) { keywords.register_all(settings); }

    inline void postSettings(IContactHistorySetup * hsetup, ContactModelBase *)
    {
      using namespace LIGGGHTS::HookeBond;
      // the bond law has its own tangential and rolling parts: stock ones would act twice
      const char *slots[] = { "tangential", "rolling_friction", "cohesion" };
      for (int s = 0; s < 3; s++) {
        const char *v = keyword_value(lmp, slots[s]);
        if (v && strcmp(v, "off") != 0) {
          char buf[256];
          snprintf(buf, sizeof(buf), "model hooke/bond includes its own tangential, rolling and bond laws; "
                   "remove '%s %s' from pair_style (walls: hooke/stiffness tangential history)", slots[s], v);
          error->all(FLERR, buf);
        }
      }
      const char *f = keyword_value(lmp, number_spec(TEMPERATURE_FACTOR).name);
      const bool factor_is_variable = f && strncmp(f, "v_", 2) == 0;
      const bool factor_is_property = f && strncmp(f, "f_", 2) == 0;
      keywords.parse(lmp, factor_is_variable || factor_is_property ? TEMPERATURE_FACTOR : -1);
      if (factor_is_variable || factor_is_property) {
        snprintf(factor_name, sizeof(factor_name), "%s", f + 2);
        factor_var = factor_is_variable ? 0 : -1;   // resolved in connectToProperties (it may come later)
        factor_property = factor_is_property;
      } else {
        factor = keywords.value.temperature_factor;
        factor_var = -1;
      }
      opt = keywords.value;
      bond_form_until = static_cast<bigint>(floor(opt.bond_form_until));
      // a bad value stops the run with the value named
      auto refuse = [this](const char *format, double value) {
        char buf[256];
        snprintf(buf, sizeof(buf), format, value);
        error->all(FLERR, buf);
      };
      if (opt.strength_seed != floor(opt.strength_seed) || opt.strength_seed > 9.0e15)
        refuse("model hooke/bond: bondStrengthSeed %g is not an integer >= 0", opt.strength_seed);
      if (opt.strength_weibull > 0.0 && opt.strength_weibull < 0.5)
        error->all(FLERR, "model hooke/bond: bondStrengthWeibull below 0.5 makes the strongest bonds more than 100 times "
                          "the mean strength; use m >= 0.5 (brittle solids: 5-20) or 0 (no scatter)");
      if (opt.creep_shear_yield < 0.0 && opt.creep_shear_yield != -1.0)
        refuse("model hooke/bond: bondCreepShearYield %g must be >= 0 (a fraction of R_TB) or -1 (bondCreepYield's value)",
               opt.creep_shear_yield);
      if (opt.creep_shear_yield < 0.0) opt.creep_shear_yield = opt.creep_yield;   // -1: the normal yield's value
      if (opt.creep_min_length > 1.0)
        error->all(FLERR, "model hooke/bond: bondCreepMinLength must be at most 1 (a fraction of the bond's formed length)");
      // optional history values: only the laws switched on add theirs
      const bool per_bond_strength = opt.strength_weibull > 0.0 || opt.adhesion;
      h_strength = per_bond_strength ? hsetup->add_history_value("bond_strength_factor", "0") : -1;
      h_length0 = opt.creep_time > 0.0 ? hsetup->add_history_value("bond_length_formed", "0") : -1;
      h_age = opt.adhesion ? hsetup->add_history_value("contact_age", "0") : -1;

      fix_broken         = per_atom_counter("brokenBonds");
      fix_intact         = per_atom_counter("intactBonds");
      fix_broken_tension = per_atom_counter("brokenBondsTension");
      fix_broken_shear   = per_atom_counter("brokenBondsShear");
      fix_adhered        = opt.adhesion ? per_atom_counter("adhesionBonds") : NULL;
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      using namespace LIGGGHTS::HookeBond;
      const char *caller = "model hooke/bond";
      registry.registerProperty("k_n", &MODEL_PARAMS::createKn);
      registry.registerProperty("k_t", &MODEL_PARAMS::createKt);
      registry.registerProperty("coeffFrict", &MODEL_PARAMS::createCoeffFrict);
      registry.registerProperty("bondNormalStrength", &createBondNormalStrength);
      registry.registerProperty("bondTangentialStrength", &createBondTangentialStrength);
      registry.connect("k_n", k_n, caller);
      registry.connect("k_t", k_t, caller);
      registry.connect("coeffFrict", coeff_frict, caller);
      registry.connect("bondNormalStrength", strength_n, caller);
      registry.connect("bondTangentialStrength", strength_t, caller);
      if (opt.absolute_damping) {
        registry.registerProperty("gamman_abs", &MODEL_PARAMS::createGammanAbs);
        registry.registerProperty("gammat_abs", &MODEL_PARAMS::createGammatAbs);
        registry.connect("gamman_abs", gamma_n, caller);
        registry.connect("gammat_abs", gamma_t, caller);
      } else {
        registry.registerProperty("gamman", &MODEL_PARAMS::createGamman);
        registry.registerProperty("gammat", &MODEL_PARAMS::createGammat);
        registry.connect("gamman", gamma_n, caller);
        registry.connect("gammat", gamma_t, caller);
      }
      if (force->cg_active())
        error->cg(FLERR, caller);

      const int nt = registry.max_type();
      type_row = nt + 1;   // the coefficient matrices hold types 1..nt: the table's rows
      check_matrix(lmp, k_n, nt, "kn", 0.0, true, "> 0 (N/m)");
      check_matrix(lmp, k_t, nt, "kt", 0.0, true, "> 0 (N/m)");
      check_matrix(lmp, coeff_frict, nt, "coefficientFriction", 0.0, false, ">= 0");
      check_matrix(lmp, strength_n, nt, "bondNormalStrength", 0.0, false, ">= 0 (N)");
      check_matrix(lmp, strength_t, nt, "bondTangentialStrength", 0.0, false, ">= 0 (N)");
      check_matrix(lmp, gamma_n, nt, opt.absolute_damping ? "gamman_abs" : "gamman", 0.0, false, ">= 0");
      check_matrix(lmp, gamma_t, nt, opt.absolute_damping ? "gammat_abs" : "gammat", 0.0, false, ">= 0");

      kn_max = kt_max = gamma_over_sqrt_kn = 0.0;
      double stretch_max = 0.0;   // largest elastic stretch before a tensile break, per radsum
      int imax = 1, jmax = 1;
      const double rmin = registry.min_radius();
      for (int i = 1; i <= nt; i++)
        for (int j = 1; j <= nt; j++) {
          kn_max = fmax(kn_max, k_n[i][j]);
          gamma_over_sqrt_kn = fmax(gamma_over_sqrt_kn, gamma_n[i][j] / sqrt(k_n[i][j]));
          kt_max = fmax(kt_max, k_t[i][j]);
          const double stretch = rmin > 0.0 ? strength_n[i][j] / k_n[i][j] / (2.0 * rmin) : 0.0;
          if (stretch > stretch_max) { stretch_max = stretch; imax = i; jmax = j; }
        }

      // A bonded pair must get a callback until it breaks: beyond cdf*radsum the pair
      // is not visited and its history is dropped. Breaking happens at most at a
      // separation (1 + bondGap + stretch) * radsum; add 2 % of radsum, far more than
      // a pair moves in one step.
      if (opt.strength_weibull > 0.0) stretch_max *= weibull_max_factor(opt.strength_weibull);
      // a crept bond may be up to (1 + max stretch) times its formed length before it breaks:
      // the ghost cut-off and the first neighbour lists of a run are sized for that (reach.full);
      // with creep on, the contact distance then follows the longest bond (adapt_reach)
      const double crept = opt.creep_time > 0.0 ? (1.0 + opt.bond_gap) * opt.creep_max_stretch : 0.0;
      reach.stretch = stretch_max + 0.02;
      reach.formed = 1.0 + opt.bond_gap + reach.stretch;
      reach.full = reach.formed + crept;
      reach.floor = neighbor->contactDistanceFactor;   // neigh_modify's or another model's, before ours
      reach.adaptive = opt.creep_time > 0.0;
      neighbor->register_contact_dist_factor(reach.full);
      if (stretch_max > 1.0 && comm->me == 0) {
        // e.g. a wall type softened (K_N x f) with its R_NB left at 30 C: the wall never bonds,
        // but its pairs would size every neighbour list ("Neighbor list overflow")
        char buf[512];
        snprintf(buf, sizeof(buf), "model hooke/bond: types %d-%d: bondNormalStrength / kn = %g m lets a bond stretch "
                 "%g (r_i + r_j) before it breaks, so the neighbour cut-off grows to %g (r_i + r_j); for types that never "
                 "bond (walls) give strengths scaled like their stiffness", imax, jmax, strength_n[imax][jmax] / k_n[imax][jmax],
                 stretch_max, reach.full);
        error->warning(FLERR, buf);
      }

      if (factor_var >= 0) {
        factor_var = input->variable->find(factor_name);
        if (factor_var >= 0 && input->variable->atomstyle(factor_var)) {
          field.from_variable(lmp, factor_var, factor_name);   // a factor per sub-particle
          factor_var = -1;
        } else if (factor_var < 0 || !input->variable->equalstyle(factor_var)) {
          char buf[256];
          snprintf(buf, sizeof(buf), "model hooke/bond: temperatureFactor v_%s is not an equal-style or atom-style variable",
                   factor_name);
          error->all(FLERR, buf);
        }
      }
      if (factor_property) field.from_property(lmp, factor_name);

      fix_agglomerate = static_cast<FixPropertyAtom*>(modify->find_fix_property("agglomerateID", "property/atom", "scalar", 0, 0, caller, false));
      if (!fix_agglomerate)
        fix_agglomerate = static_cast<FixPropertyAtom*>(modify->find_fix_property("bond_random_id", "property/atom", "scalar", 0, 0, caller, false));
      if (!fix_agglomerate && bond_form_until >= update->ntimestep)
        error->all(FLERR, "model hooke/bond: no agglomerate identity; define 'fix agglomerateID all property/atom "
                          "agglomerateID scalar yes yes no 0' (communicated to ghosts) or insert with "
                          "'fix particletemplate/multiplespheres ... bonded yes'");
      if (fix_agglomerate && fix_agglomerate->comm_forward == 0)
        error->all(FLERR, "model hooke/bond: the agglomerate id property must be communicated to ghost atoms "
                          "(fix property/atom ... scalar yes yes no ...)");
    }

    inline double stressStrainExponent() { return 1.; }

    // Once per force evaluation: temperature factor, counters, time-step check, ghost ids.
    void beginPass(SurfacesIntersectData & sidata, ForceData&, ForceData&)
    {
      if (factor_var >= 0) {
        factor = input->variable->compute_equal(factor_var);
        if (!(factor > 0.0) || !std::isfinite(factor)) {
          char buf[256];
          snprintf(buf, sizeof(buf), "model hooke/bond: temperatureFactor v_%s = %g at step " BIGINT_FORMAT "; it must be > 0",
                   factor_name, factor, update->ntimestep);
          error->all(FLERR, buf);
        }
      }
      if (field.on) {
        field.update(lmp);
        factor = field.fmax;   // the stiffest sub-particles set the time-step check (also fmin, see dt_limit)
      }
      damping_scale = opt.damping_follows_temperature ? sqrt(factor) : 1.0;
      if (!field.on) type_coefficients();
      if (opt.creep_time > 0.0) pass.creep = creep_step(factor);
      // arrays and numbers the pair loop reads, fetched once per pass
      pass.omega = atom->omega; pass.rmass = atom->rmass; pass.mass = atom->mass;
      pass.nlocal = atom->nlocal; pass.dt = update->dt;
      effective_mass_rules();
      pass.intact = fix_intact->vector_atom;
      reach.seen = reach.formed;
      if (!sidata.computeflag) return;
      // a restart is read before the model exists: its first computing pass visits every bond
      pass.adopt = adopting && (h_strength >= 0 || h_length0 >= 0);
      adopting = false;
      forming = bond_form_until >= update->ntimestep;
      if (forming && neighbor->ago == 0 && fix_agglomerate) fix_agglomerate->do_forward_comm();
      if (update->setupflag || (dt_crit_base == 0.0 && neighbor->ago == 0)) setup_timestep_check();
      check_timestep();
      double *intact = fix_intact->vector_atom;
      const int nlocal = atom->nlocal;
      for (int i = 0; i < nlocal; i++) intact[i] = 0.0;
    }
    void endPass(SurfacesIntersectData&, ForceData&, ForceData&) { if (reach.adaptive) adapt_reach(); }

    // Touching pair: LIGGGHTS' pair loop and surface model have computed the
    // geometry and relative velocities already; use them.
    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      Geometry g;
      g.r = sidata.r; g.rinv = sidata.rinv;
      g.en[0] = sidata.en[0]; g.en[1] = sidata.en[1]; g.en[2] = sidata.en[2];
      g.meff = sidata.meff; g.vn = sidata.vn; g.deltan = sidata.deltan;
      g.cri = sidata.cri; g.crj = sidata.crj;
      g.vt[0] = sidata.vtr1; g.vt[1] = sidata.vtr2; g.vt[2] = sidata.vtr3;
      pair_force(sidata, g, true, i_forces, j_forces);
    }

    inline void surfacesClose(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces)
    {
      if (!scdata.contact_history) return;
      const int state = static_cast<int>(scdata.contact_history[h_state]);
      if (state == BONDED || (forming && state == UNBONDED)) {
        Geometry g;
        separated_geometry(scdata, g);
        pair_force(scdata, g, false, i_forces, j_forces);
      } else if (state == UNBONDED || opt.healing) {
        // an unbonded pair apart: no force, forget it
        if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_NORMAL_MODEL;
        double *hist = scdata.contact_history;
        hist[h_shear] = hist[h_shear + 1] = hist[h_shear + 2] = 0.0;
        if (h_age >= 0) hist[h_age] = 0.0;
      } else if (scdata.contact_flags) {
        if (h_age >= 0) scdata.contact_history[h_age] = 0.0;   // apart: a new contact starts its age again
        // broken pair apart: keep the record while it stays in range, so it cannot re-bond
        *scdata.contact_flags |= CONTACT_NORMAL_MODEL;
      }
    }

  private:
    // ------------------------------------------------------------------ the pair law
    struct Geometry {
      double r, rinv, en[3], meff, vn, deltan, cri, crj, vt[3];
    };

    // Coefficients of one pair at the current temperature factor f (K_N, K_T, R_NB, R_TB,
    // mu times f; the dashpots times sqrt(f) with dampingFollowsTemperature).
    // kr_a2, kw_a2: the rolling and twisting spring constants per a^2 (bond_moments).
    struct Coefficients {
      double f, kn, kt, mu, gamman, gammat, strength_n, strength_t, kr_a2, kw_a2;
    };

    // The force on i (on j: minus it): normal magnitude along en and tangential vector.
    struct PairForce {
      double normal, tangential[3];
    };

    // The pair law, for touching (surfacesIntersect) and separated (surfacesClose) pairs
    // alike: bond formation, the bonded law (eq. 2-5 and the bond moments) or the unbonded
    // law, then the force and torque on both sub-particles.
    void pair_force(SurfacesCloseData & d, const Geometry & g, const bool touching, ForceData & fi, ForceData & fj)
    {
      double * const hist = d.contact_history;
      const bool update_state = d.computeflag;
      const bool update_springs = d.computeflag && d.shearupdate;

      int state = static_cast<int>(hist[h_state]);
      if (state != BONDED && update_state && may_form(state, g.r, d))
        state = form_bond(hist, g.r, d);
      if (state != BONDED && h_age >= 0 && touching && update_state && adheres(hist, d))
        state = adhere(hist, d);
      if (state != BONDED && !touching) {
        // formation window open but no bond made: a separated unbonded pair
        if (d.contact_flags && state == UNBONDED) *d.contact_flags &= ~CONTACT_NORMAL_MODEL;
        return;
      }
      if (d.contact_flags) *d.contact_flags |= CONTACT_NORMAL_MODEL;
      d.has_force_update = true;

      const Coefficients & c = coefficients(d.i, d.j, d.itype, d.jtype, g.meff);
      const double rmin = d.radi < d.radj ? d.radi : d.radj;
      if (touching && g.deltan > opt.max_overlap * rmin)
        blow_up(d, "overlap/min radius", g.deltan / rmin);

      double * const shear = &hist[h_shear];
      if (update_springs) advance_in_plane(shear, g.vt, g.en, pass.dt);

      PairForce f;
      if (state == BONDED) {
        if (pass.adopt && update_state) adopt_appended(hist, d);
        if (h_length0 >= 0 && update_springs) creep(hist, g.r, c);
        state = bonded_law(hist, g, c, update_springs, f);
        if (state == BONDED) {
          if (h_length0 >= 0) see_reach(hist[h_length] / d.radsum);
          if (update_state) count_intact(d.i, d.j);
          bond_moments(hist, g.en, pass.omega[d.i], pass.omega[d.j], c, rmin, update_springs, fi, fj);
        } else {
          if (update_state) record_break(hist, state, d.i, d.j);
          if (!touching) {   // apart: the broken pair carries nothing
            if (update_springs) shear[0] = shear[1] = shear[2] = 0.0;
            d.has_force_update = false;
            return;
          }
        }
      }
      if (state != BONDED) unbonded_law(shear, g, c, update_springs, f);
      apply(f, g, fi, fj);
    }

    // Bond formation: only while formation is on, between sub-particles of one
    // agglomerate within the gap, never for a broken pair (unless bondHealing).
    HOOKE_BOND_HOT inline bool may_form(int state, double r, const SurfacesCloseData & d) const
    {
      return forming && (state == UNBONDED || opt.healing)
             && r <= (1.0 + opt.bond_gap) * d.radsum && same_agglomerate(d.i, d.j);
    }

    // A new bond: rest length r_i + r_j or the distance at formation, springs unloaded,
    // and (scatter on) its strength factor, drawn from the two atom ids.
    HOOKE_BOND_HOT inline int form_bond(double *hist, double r, const SurfacesCloseData & d) const
    {
      const double radsum = d.radsum;
      hist[h_state] = BONDED;
      if (h_strength >= 0) hist[h_strength] = drawn_strength(d);
      hist[h_length] = opt.reference_formation ? r : radsum;
      if (h_length0 >= 0) hist[h_length0] = hist[h_length];
      for (int k = 0; k < 3; k++) hist[h_shear + k] = hist[h_roll + k] = 0.0;
      hist[h_twist] = 0.0;
      return BONDED;
    }

    // The bond's strength factor: 1, or (scatter on) drawn from the two atom ids and the seed.
    inline double drawn_strength(const SurfacesCloseData & d) const
    {
      return opt.strength_weibull > 0.0 ?
        HookeBond::bond_strength_factor(atom->tag[d.i], atom->tag[d.j], opt.strength_weibull,
                                        static_cast<uint64_t>(opt.strength_seed)) : 1.0;
    }

    // A bond of a restart made with a law off, read with it on: LIGGGHTS (patch 0004) sets
    // the values the law appended to 0 (a value no bond has); give them what the bond's
    // formation would have: its strength factor and, its rest length not having crept, that
    // length as the formed one. Only in the model's first computing pass (pass.adopt): the
    // restart is read before the model exists, and no later bond carries such a zero.
    HOOKE_BOND_HOT inline void adopt_appended(double *hist, const SurfacesCloseData & d) const
    {
      if (h_strength >= 0 && hist[h_strength] == 0.0) hist[h_strength] = drawn_strength(d);
      if (h_length0 >= 0 && hist[h_length0] == 0.0) hist[h_length0] = hist[h_length];
    }

    // The pair's coefficients: its type pair's at the pass's factor (type_coefficients), or,
    // with a field, at the pair's own factor; the mass-scaled dashpots times meff. The type
    // pair's own entry when nothing is per pair (no field, absolute damping: no copy), else
    // the pair's in pass.pair.
    HOOKE_BOND_HOT inline const Coefficients & coefficients(int i, int j, int itype, int jtype, double meff)
    {
      Coefficients & c = pass.pair;
      if (field.on) return c = coefficients_at(field.at(i, j), itype, jtype, meff);
      const Coefficients & t = type_table[itype * type_row + jtype];
      if (opt.absolute_damping) return t;
      c = t;
      c.gamman = damping_scale * (meff * t.gamman);
      c.gammat = opt.tangential_damping ? damping_scale * (meff * t.gammat) : 0.0;
      return c;
    }

    // Coefficients at factor f (K_N, K_T, R_NB, R_TB, mu times f; the dashpots times sqrt(f)
    // with dampingFollowsTemperature); meff < 0: the mass-scaled dashpots left per unit mass.
    HOOKE_BOND_HOT inline Coefficients coefficients_at(double f, int itype, int jtype, double meff) const
    {
      Coefficients c;
      const double damping_scale = field.on ? (opt.damping_follows_temperature ? sqrt(f) : 1.0) : this->damping_scale;
      c.f = f;
      c.kn = f * k_n[itype][jtype];
      c.kt = f * k_t[itype][jtype];
      c.mu = f * coeff_frict[itype][jtype];
      if (opt.absolute_damping) {
        c.gamman = damping_scale * gamma_n[itype][jtype];
        c.gammat = opt.tangential_damping ? damping_scale * gamma_t[itype][jtype] : 0.0;
      } else if (meff < 0.0) {
        c.gamman = gamma_n[itype][jtype];
        c.gammat = gamma_t[itype][jtype];
      } else {
        c.gamman = damping_scale * (meff * gamma_n[itype][jtype]);
        c.gammat = opt.tangential_damping ? damping_scale * (meff * gamma_t[itype][jtype]) : 0.0;
      }
      c.strength_n = f * strength_n[itype][jtype];
      c.strength_t = f * strength_t[itype][jtype];
      c.kr_a2 = opt.rolling_factor * c.kn;
      c.kw_a2 = opt.twisting_factor * c.kt;
      return c;
    }

    // Once per pass: every type pair's coefficients at the pass's factor, over the properties'
    // types (which may be fewer than the box's). With a field the law takes each pair's own.
    void type_coefficients()
    {
      const int n1 = type_row;
      type_table.resize(static_cast<size_t>(n1) * n1);
      for (int it = 1; it < n1; it++)
        for (int jt = 1; jt < n1; jt++) type_table[it * n1 + jt] = coefficients_at(factor, it, jt, -1.0);
    }

    // Bonded pair (eq. 2-5): the normal spring carries tension up to R_NB (eq. 4); the
    // tangential spring up to mu F_N + R_TB (eq. 5), beyond which the bond breaks or, with
    // bondShearYield, slips back to mu F_N and holds. Returns the new state; the force
    // is set only for a bond that holds.
    HOOKE_BOND_HOT inline int bonded_law(double *hist, const Geometry & g, const Coefficients & c,
                          bool update_springs, PairForce & f) const
    {
      double * const shear = &hist[h_shear];
      const double Ft_el = c.kt * norm3(shear);
      const double Fn_el = c.kn * (hist[h_length] - g.r);   // > 0 compression, < 0 tension
      const double w = h_strength >= 0 ? hist[h_strength] : 1.0;   // this bond's strength factor
      if (-Fn_el > w * c.strength_n) return BROKEN_TENSION;      // eq. 4: tension beyond R_NB
      if (h_length0 >= 0 && hist[h_length] > (1.0 + opt.creep_max_stretch) * hist[h_length0])
        return BROKEN_TENSION;                                   // crept beyond its largest stretch
      const bool slip = Ft_el > c.mu * Fn_el + w * c.strength_t; // eq. 5: beyond mu F_N + R_TB
      if (slip && !opt.shear_yield) return BROKEN_SHEAR;
      f.normal = Fn_el - c.gamman * g.vn;
      elastic_tangential(c.kt, shear, f.tangential);
      if (slip)   // eq. 5 read literally: the bond slips back to F_T = mu F_N (none in tension)
        slide_to(Fn_el > 0.0 ? c.mu * Fn_el : 0.0, Ft_el, c.kt, update_springs, shear, f.tangential);
      else
        add_dashpot(c.gammat, g.vt, f.tangential);
      return BONDED;
    }

    // ------------------------------------------------------------------ creep
    // Bingham-Maxwell rest-length flow (bondCreepTime tau0 > 0): the part X = F - F_y of a
    // bond's elastic force beyond its yield force F_y flows with the Maxwell time tau = tau0 f^q,
    //   d(d0)/dt = -(X/eta) (X/F_s)^(n-1)  for F > F_y (compression; tension alike), eta = tau K_N,
    // F_s = w R_NB the bond's strength, n = bondCreepStressExponent (1: a linear dashpot; > 1: a
    // Norton power law). Integrated exactly over a step with the separation held:
    //   X -> X e^(-dt/tau)                                   (n = 1)
    //   X -> X (1 + (n - 1) (dt/tau) (X/F_s)^(n-1))^(-1/(n-1))  (n > 1).
    // The same for the shear spring with K_T and R_TB (eta_t = tau K_T). A rest length never
    // creeps below bondCreepMinLength times the bond's formed length (default 1: tension and
    // shear creep, compression does not; below 1 the agglomerate may densify, so far).
    // Linear hardening (bondCreepHardening h >= 0): the normal yield force rises with the crept
    // length, F_y = c_y F_s + h K_N |d0 - d0_formed|, so a bond pulled slowly (tau short against
    // the loading) follows the tangent stiffness K_N h / (1 + h) beyond its yield up to its
    // strength (elasto-plastic with linear hardening); under a constant force F it creeps until
    // F_y = F. The shear spring has no hardening.
    // creep: the part of a bond's elastic force beyond its yield force decays by exp(-dt/tau) over
    // one step (exact for a separation held over the step), tau = tau0 f^q at the pair's factor f
    struct CreepStep {
      double tau, decay, dt_tau;
    };

    inline CreepStep creep_step(double f) const
    {
      CreepStep s;
      s.tau = opt.creep_time * pow(f, opt.creep_exponent);
      s.decay = exp(-update->dt / s.tau);
      s.dt_tau = update->dt / s.tau;
      return s;
    }

    inline double relaxed(double X, double Fs, const CreepStep & s) const
    {
      if (opt.creep_stress_exponent == 1.0) return X * s.decay;
      if (opt.creep_stress_exponent == 2.0) return X / (1.0 + s.dt_tau * X / Fs);   // the same at m = 1, without pow
      if (opt.creep_stress_exponent == 3.0) {                                       // the same at m = 2, without pow
        const double y = X / Fs;
        return X / sqrt(1.0 + 2.0 * s.dt_tau * y * y);
      }
      const double m = opt.creep_stress_exponent - 1.0;
      return X * pow(1.0 + m * s.dt_tau * pow(X / Fs, m), -1.0 / m);
    }

    inline double hardened(const double *hist, const Coefficients & c) const
    {
      return opt.creep_hardening > 0.0 ? opt.creep_hardening * c.kn * fabs(hist[h_length] - hist[h_length0]) : 0.0;
    }

    __attribute__((noinline)) void creep(double *hist, double r, const Coefficients & c) const
    {
      const CreepStep s = field.on ? creep_step(c.f) : pass.creep;
      const double w = h_strength >= 0 ? hist[h_strength] : 1.0;
      const double Fs = w * c.strength_n;
      const double Fy = opt.creep_yield * Fs + hardened(hist, c);
      const double F = c.kn * (hist[h_length] - r);        // > 0 compression
      if (F > Fy)       hist[h_length] = r + (Fy + relaxed(F - Fy, Fs, s)) / c.kn;
      else if (F < -Fy) hist[h_length] = r + (-Fy - relaxed(-F - Fy, Fs, s)) / c.kn;
      const double floor_length = opt.creep_min_length * hist[h_length0];
      if (hist[h_length] < floor_length) hist[h_length] = floor_length;
      double * const shear = &hist[h_shear];
      const double Fst = w * c.strength_t;
      const double Ft = c.kt * norm3(shear), Fyt = opt.creep_shear_yield * Fst;
      if (Ft > Fyt) {
        const double scale = (Fyt + relaxed(Ft - Fyt, Fst, s)) / Ft;
        shear[0] *= scale; shear[1] *= scale; shear[2] *= scale;
      }
    }

    // ------------------------------------------------------------------ reach (creep on)
    // A crept bond of rest length L breaks at most at L + stretch (r_i + r_j): it needs the
    // contact distance factor cdf >= L/(r_i + r_j) + stretch + 0.02 (the 0.02: a step's motion).
    // Instead of the longest a bond may ever creep to, (1 + bondGap)(1 + bondCreepMaxStretch),
    // which puts every pair within 3 (r_i + r_j) in the lists at a max stretch of 2, cdf follows
    // the longest bond there is: after each pass it is set to that bond's need (reach.seen) plus
    // a margin for the next step's creep (a step creeps a bond by less than 0.02 r_sum unless
    // dt ~ tau), never below neigh_modify's value or above reach.full, and made the same on every
    // rank (an atom that changes rank keeps its bonds). Each run starts from reach.full
    // (register_contact_dist_factor in connectToProperties), so a restart's crept bonds are in
    // the first lists. Pairs that are neither bonded nor touching carry no force, so the
    // results do not depend on the lists' reach (tests/test_bond_creep_reach.py).
    static double reach_margin() { return 0.05; }

    HOOKE_BOND_HOT inline void see_reach(double length_ratio)
    {
      const double need = length_ratio + reach.stretch;
      if (need > reach.seen) reach.seen = need;
    }

    void adapt_reach()
    {
      double cdf = fmax(reach.floor, fmin(reach.full, reach.seen + reach_margin()));
      if (comm->nprocs > 1) {
        double local = cdf;
        MPI_Allreduce(&local, &cdf, 1, MPI_DOUBLE, MPI_MAX, world);
      }
      neighbor->contactDistanceFactor = cdf;
    }

    // ------------------------------------------------------------------ adhesion
    // Adhesion of new contacts (bondAdhesion on): two sub-particles of one agglomerate that
    // touch, unbonded or after their bond broke, for adhesionAge seconds bond again, with the
    // rest length r_i + r_j (never the compressed distance: no ratchet) and adhesionStrength
    // times R_NB and R_TB (times the scatter factor).
    __attribute__((noinline)) bool adheres(double *hist, const SurfacesCloseData & d) const
    {
      if (!same_agglomerate(d.i, d.j)) return false;
      if (d.shearupdate) hist[h_age] += pass.dt;
      return hist[h_age] >= opt.adhesion_age;
    }

    __attribute__((noinline)) int adhere(double *hist, const SurfacesCloseData & d)
    {
      hist[h_state] = BONDED;
      hist[h_length] = d.radsum;
      if (h_length0 >= 0) hist[h_length0] = d.radsum;
      for (int k = 0; k < 3; k++) hist[h_shear + k] = hist[h_roll + k] = 0.0;
      hist[h_twist] = 0.0;
      hist[h_strength] = opt.adhesion_strength * drawn_strength(d);
      hist[h_age] = 0.0;
      count(fix_adhered, d.i, d.j);
      return BONDED;
    }

    // Unbonded contact: Hooke without tension, Coulomb friction mu F_N.
    HOOKE_BOND_HOT inline void unbonded_law(double *shear, const Geometry & g, const Coefficients & c,
                             bool update_springs, PairForce & f) const
    {
      const double Ft_el = c.kt * norm3(shear);
      elastic_tangential(c.kt, shear, f.tangential);
      f.normal = c.kn * g.deltan - c.gamman * g.vn;
      if (f.normal < 0.0) f.normal = 0.0;
      const double limit = c.mu * f.normal;
      if (Ft_el > limit)
        slide_to(limit, Ft_el, c.kt, update_springs, shear, f.tangential);
      else
        add_dashpot(c.gammat, g.vt, f.tangential);
    }

    // Force on i (j: the opposite) and the torques of the tangential force.
    static HOOKE_BOND_HOT inline void apply(const PairForce & f, const Geometry & g, ForceData & fi, ForceData & fj)
    {
      const double *en = g.en, *ft = f.tangential;
      const double F0 = f.normal * en[0] + ft[0], F1 = f.normal * en[1] + ft[1], F2 = f.normal * en[2] + ft[2];
      fi.delta_F[0] += F0; fi.delta_F[1] += F1; fi.delta_F[2] += F2;
      fj.delta_F[0] -= F0; fj.delta_F[1] -= F1; fj.delta_F[2] -= F2;
      const double t0 = en[1] * ft[2] - en[2] * ft[1];
      const double t1 = en[2] * ft[0] - en[0] * ft[2];
      const double t2 = en[0] * ft[1] - en[1] * ft[0];
      fi.delta_torque[0] -= g.cri * t0; fi.delta_torque[1] -= g.cri * t1; fi.delta_torque[2] -= g.cri * t2;
      fj.delta_torque[0] -= g.crj * t0; fj.delta_torque[1] -= g.crj * t1; fj.delta_torque[2] -= g.crj * t2;
    }

    // Bond resistance to relative rotation: rolling (tangent plane) and twisting
    // (about the normal) springs with dashpots, k_roll = rollingStiffnessFactor*kn*a^2,
    // k_twist = twistingStiffnessFactor*kt*a^2, a = the smaller radius (a beam of the
    // sphere's cross-section: kn a^2/4 in bending, kt a^2/2 in torsion by default).
    HOOKE_BOND_HOT inline void bond_moments(double *hist, const double *en, const double *wi, const double *wj,
                             const Coefficients & c, double a, bool update_springs,
                             ForceData & fi, ForceData & fj) const
    {
      const double a2 = a * a;
      const double kr = c.kr_a2 * a2, gr = opt.rolling_factor * c.gamman * a2;
      const double kw = c.kw_a2 * a2, gw = opt.twisting_factor * c.gammat * a2;
      const double w[3] = { wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2] };
      const double wn = w[0] * en[0] + w[1] * en[1] + w[2] * en[2];
      const double wr[3] = { w[0] - wn * en[0], w[1] - wn * en[1], w[2] - wn * en[2] };
      double * const roll = &hist[h_roll];
      if (update_springs) {
        advance_in_plane(roll, wr, en, pass.dt);
        hist[h_twist] += wn * pass.dt;
      }
      const double mt = -(kw * hist[h_twist] + gw * wn);
      const double M0 = -(kr * roll[0] + gr * wr[0]) + mt * en[0];
      const double M1 = -(kr * roll[1] + gr * wr[1]) + mt * en[1];
      const double M2 = -(kr * roll[2] + gr * wr[2]) + mt * en[2];
      fi.delta_torque[0] += M0; fi.delta_torque[1] += M1; fi.delta_torque[2] += M2;
      fj.delta_torque[0] -= M0; fj.delta_torque[1] -= M1; fj.delta_torque[2] -= M2;
    }

    // ------------------------------------------------------------------ spring helpers
    // A spring kept in the tangent plane (Cundall-Strack): s += rate dt, then the part
    // along the normal en removed. For the shear spring (rate: tangential velocity) and
    // the rolling spring (rate: rolling part of the relative angular velocity).
    static HOOKE_BOND_HOT inline void advance_in_plane(double *s, const double *rate, const double *en, double dt)
    {
      s[0] += rate[0] * dt; s[1] += rate[1] * dt; s[2] += rate[2] * dt;
      const double sn = s[0] * en[0] + s[1] * en[1] + s[2] * en[2];
      s[0] -= sn * en[0]; s[1] -= sn * en[1]; s[2] -= sn * en[2];
    }

    static HOOKE_BOND_HOT inline double norm3(const double *s) { return sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]); }

    static HOOKE_BOND_HOT inline void elastic_tangential(double kt, const double *shear, double *ft)
    {
      ft[0] = -kt * shear[0]; ft[1] = -kt * shear[1]; ft[2] = -kt * shear[2];
    }

    static HOOKE_BOND_HOT inline void add_dashpot(double gammat, const double *vt, double *ft)
    {
      ft[0] -= gammat * vt[0]; ft[1] -= gammat * vt[1]; ft[2] -= gammat * vt[2];
    }

    // Sliding: the elastic tangential force (magnitude Ft_el) scaled back to `limit` and
    // the spring reset to match (Coulomb for unbonded pairs, eq. 5's slip for bonds).
    static HOOKE_BOND_HOT inline void slide_to(double limit, double Ft_el, double kt, bool update_springs,
                                               double *shear, double *ft)
    {
      const double ratio = Ft_el > 0.0 ? limit / Ft_el : 0.0;
      ft[0] *= ratio; ft[1] *= ratio; ft[2] *= ratio;
      if (update_springs && kt > 0.0) { shear[0] = -ft[0] / kt; shear[1] = -ft[1] / kt; shear[2] = -ft[2] / kt; }
    }

    // ------------------------------------------------------------------ bookkeeping
    HOOKE_BOND_HOT inline void count_intact(int i, int j)
    {
      pass.intact[i] += 1.0;
      if (j < pass.nlocal) pass.intact[j] += 1.0;
    }

    HOOKE_BOND_HOT inline void record_break(double *hist, int state, int i, int j)
    {
      hist[h_state] = state;
      count(fix_broken, i, j);
      count(state == BROKEN_TENSION ? fix_broken_tension : fix_broken_shear, i, j);
    }

    HOOKE_BOND_HOT inline void count(FixPropertyAtom *fix, int i, int j)
    {
      fix->vector_atom[i] += 1.0;
      if (j < pass.nlocal) fix->vector_atom[j] += 1.0;
    }

    HOOKE_BOND_HOT inline bool same_agglomerate(int i, int j) const
    {
      if (!fix_agglomerate) return false;
      const double ai = fix_agglomerate->vector_atom[i];
      return ai > 0.0 && ai == fix_agglomerate->vector_atom[j];
    }

    FixPropertyAtom *per_atom_counter(const char *name)
    {
      FixPropertyAtom *fix = static_cast<FixPropertyAtom*>(modify->find_fix_property(name, "property/atom", "scalar", 0, 0, "model hooke/bond", false));
      if (fix) return fix;
      const char *fixarg[] = { name, "all", "property/atom", name, "scalar", "yes", "no", "no", "0." };
      return modify->add_fix_property_atom(9, const_cast<char**>(fixarg), "model hooke/bond");
    }

    // The pair's effective mass by LIGGGHTS' own rule for touching pairs (pair_gran_base.h):
    // m_i m_j / (m_i + m_j) with a multisphere body's mass for its atoms, and the partner's mass
    // when one atom is frozen (fix freeze). A bond's mass-scaled dashpots are then the same
    // whether its sub-particles touch or are apart.
    void effective_mass_rules()
    {
      PairGran *pg = static_cast<PairGran *>(force->pair_match("gran", 0));
      pass.mask = atom->mask;
      pass.freeze_bit = pg ? pg->freeze_group_bit() : 0;
      pass.mass_rigid = (pg && pg->fr_pair()) ? pg->mr_pair() : NULL;
    }

    inline double effective_mass(int i, int j, int itype, int jtype) const
    {
      double mi = pass.rmass ? pass.rmass[i] : pass.mass[itype];
      double mj = pass.rmass ? pass.rmass[j] : pass.mass[jtype];
      if (pass.mass_rigid) {
        if (pass.mass_rigid[i] > 0.0) mi = pass.mass_rigid[i];
        if (pass.mass_rigid[j] > 0.0) mj = pass.mass_rigid[j];
      }
      if (pass.mask[j] & pass.freeze_bit) return mi;
      if (pass.mask[i] & pass.freeze_bit) return mj;
      return mi * mj / (mi + mj);
    }

    // Geometry of a separated pair (surfacesClose): the geometric fields of the data
    // structure belong to another pair there, so recompute from positions, velocities.
    inline void separated_geometry(const SurfacesCloseData & d, Geometry & g) const
    {
      if (!(d.rsq < 1.0e300)) const_cast<NormalModel*>(this)->blow_up(d, "squared distance", d.rsq);
      const int i = d.i, j = d.j;
      g.r = sqrt(d.rsq);
      g.rinv = 1.0 / g.r;
      g.en[0] = d.delta[0] * g.rinv; g.en[1] = d.delta[1] * g.rinv; g.en[2] = d.delta[2] * g.rinv;
      g.meff = effective_mass(i, j, d.itype, d.jtype);
      const double *vi = d.v_i, *vj = d.v_j, *wi = pass.omega[i], *wj = pass.omega[j];
      const double vr0 = vi[0] - vj[0], vr1 = vi[1] - vj[1], vr2 = vi[2] - vj[2];
      g.vn = vr0 * g.en[0] + vr1 * g.en[1] + vr2 * g.en[2];
      g.deltan = d.radsum - g.r;
      g.cri = d.radi - 0.5 * g.deltan;
      g.crj = d.radj - 0.5 * g.deltan;
      const double wr0 = (g.cri * wi[0] + g.crj * wj[0]) * g.rinv;
      const double wr1 = (g.cri * wi[1] + g.crj * wj[1]) * g.rinv;
      const double wr2 = (g.cri * wi[2] + g.crj * wj[2]) * g.rinv;
      const double *dx = d.delta;
      // same expression as LIGGGHTS' default surface model uses for touching pairs
      g.vt[0] = vr0 - g.vn * g.en[0] - (dx[2] * wr1 - dx[1] * wr2);
      g.vt[1] = vr1 - g.vn * g.en[1] - (dx[0] * wr2 - dx[2] * wr0);
      g.vt[2] = vr2 - g.vn * g.en[2] - (dx[1] * wr0 - dx[0] * wr1);
    }

    // ------------------------------------------------------------------ stability
    // Smallest mass (global), for the stability limit. Collective: called in setup.
    void setup_timestep_check()
    {
      double mloc = 1.0e300;
      const int nlocal = atom->nlocal;
      for (int i = 0; i < nlocal; i++)
        mloc = fmin(mloc, atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]]);
      MPI_Allreduce(&mloc, &m_min, 1, MPI_DOUBLE, MPI_MIN, world);
      // stiffest spring: normal, or tangential acting on the rotation of a sphere
      // (lever r, I = 2/5 m r^2: stiffness 2.5 kt on the mass scale). The factor 0.3
      // is the measured limit of velocity Verlet in a dense bonded packing (a sphere
      // with ~6 bonded neighbours, rolling springs and damping zeta 0.2 blows up at
      // 0.5 sqrt(m/k) and runs at 0.36; see plugin/doc/hooke_bond.md).
      const double k = fmax(kn_max, 2.5 * kt_max);
      dt_crit_base = (m_min < 1.0e300 && k > 0.0) ? dt_crit_coeff() * sqrt(m_min / k) : 0.0;
      // Damping lowers the limit: a free bonded agglomerate (63 sub-particles, 40,000 steps)
      // kept every bond up to 0.29 sqrt(m/k) undamped, up to 0.18 with zeta 0.215 and 0.12
      // with zeta 0.358; exp(-2.6 zeta) stays below all three. zeta of the lightest pair
      // (m_eff = m_min/2) at temperatureFactor 1, largest over the type pairs.
      zeta_base = 0.0;
      if (m_min < 1.0e300) {
        const double meff = 0.5 * m_min;   // C_N = gamman meff (mass-scaled) or gamman_abs
        zeta_base = opt.absolute_damping ? gamma_over_sqrt_kn / (2.0 * sqrt(meff))
                                         : 0.5 * gamma_over_sqrt_kn * sqrt(meff);
      }
      if (comm->me == 0 && dt_crit_base > 0.0) {
        char buf[320];
        snprintf(buf, sizeof(buf), "model hooke/bond: stability limit dt_crit = %g exp(-%g zeta) sqrt(m_min/k_max) = %g s "
                 "(zeta %.3g) at temperatureFactor %g; time step %g s = %.3g dt_crit\n",
                 dt_crit_coeff(), damping_stability(), dt_crit(), zeta(), factor, update->dt, update->dt / dt_crit());
        if (screen) fputs(buf, screen);
        if (logfile) fputs(buf, logfile);
        if (reach.adaptive) {
          snprintf(buf, sizeof(buf), "model hooke/bond: contact distance factor %g (r_i + r_j) for this run's first lists; "
                   "creep on: then it follows the longest bond, between %g and %g\n", neighbor->contactDistanceFactor,
                   fmax(reach.floor, reach.formed + reach_margin()), reach.full);
          if (screen) fputs(buf, screen);
          if (logfile) fputs(buf, logfile);
        }
      }
    }

    // normal damping ratio at the current factor: kn scales with the factor, the damping
    // with damping_scale (sqrt(factor) with dampingFollowsTemperature: zeta unchanged)
    inline double zeta() const { return zeta_base * damping_scale / sqrt(factor); }
    inline double dt_crit() const
    {
      const double limit = dt_crit_base / sqrt(factor) * exp(-damping_stability() * zeta());
      if (!field.on || opt.damping_follows_temperature) return limit;
      // a field whose dashpots keep their size: zeta grows as 1/sqrt(f), and the limit
      // f^-1/2 exp(-D zeta_base f^-1/2) is smallest at one end of [fmin, fmax]
      const double soft = dt_crit_base / sqrt(field.fmin) * exp(-damping_stability() * zeta_base / sqrt(field.fmin));
      return fmin(limit, soft);
    }

    inline void check_timestep()
    {
      if (dt_crit_base <= 0.0) return;
      const double limit = dt_crit();
      if (update->dt > limit) {
        char buf[640];
        snprintf(buf, sizeof(buf), "model hooke/bond: time step %g s exceeds the stability limit dt_crit = %g exp(-%g zeta) sqrt(m_min/k_max) = %g s "
                 "(m_min %g kg, k_max %g N/m incl. temperatureFactor %g, damping ratio zeta %.3g) at step " BIGINT_FORMAT
                 "; use timestep <= %g (for accuracy about 0.3 dt_crit = %g)",
                 update->dt, dt_crit_coeff(), damping_stability(), limit, m_min,
                 fmax(kn_max, 2.5 * kt_max) * factor, factor, zeta(),
                 update->ntimestep, limit, 0.3 * limit);
        error->all(FLERR, buf);
      }
    }

    void blow_up(const SurfacesCloseData &d, const char *what, double value)
    {
      char buf[512];
      snprintf(buf, sizeof(buf), "model hooke/bond: unstable at step " BIGINT_FORMAT ": %s = %g between atoms %d and %d "
               "(radii %g %g m). The time step (%g s) is too large for the stiffness or the load is too high; "
               "reduce the time step or raise maxOverlap (now %g)",
               update->ntimestep, what, value, atom->tag[d.i], atom->tag[d.j], d.radi, d.radj, update->dt,
               opt.max_overlap);
      error->one(FLERR, buf);
    }

    // ------------------------------------------------------------------ members
    // coefficients (per type pair)
    double **k_n, **k_t, **gamma_n, **gamma_t, **coeff_frict, **strength_n, **strength_t;
    // the pair_style keywords as given (HookeBond::Keywords: the table of names, defaults, ranges)
    HookeBond::Keywords keywords;
    // ... and as the pair law reads them (creep_shear_yield resolved: -1 is creep_yield's value)
    HookeBond::Options opt;
    // temperature factor: a number, or an equal-style variable evaluated every step (factor),
    // or a field (one per sub-particle; factor is then the largest, for the time-step check)
    double factor;
    int factor_var;
    bool factor_property;   // temperatureFactor f_name (until connectToProperties)
    char factor_name[128];
    HookeBond::TemperatureField field;
    bigint bond_form_until;
    bool forming;
    bool adopting;          // until the first computing pass: bonds may carry a restart's appended zeros
    struct Pass {
      double **omega, *rmass, *mass, *intact;
      int *mask;                // for the frozen group (fix freeze)
      int freeze_bit;           // its group bit, 0 without fix freeze
      const double *mass_rigid; // a multisphere body's mass per atom (> 0 in a body), or NULL
      int nlocal;
      double dt;
      CreepStep creep;      // tau0 f^q and exp(-dt/tau) at the factor (creep on, no field)
      bool adopt;           // this pass gives appended history values their formation's (adopt_appended)
      Coefficients pair;    // the pair's own, where they are per pair (coefficients())
    } pass;                 // set in beginPass for the pair loop
    double damping_scale;   // sqrt(factor) with dampingFollowsTemperature, else 1
    std::vector<Coefficients> type_table;   // per type pair at the pass's factor (type_coefficients)
    int type_row;           // its row length: the properties' types + 1 (connectToProperties)
    // history offsets
    int h_state, h_shear, h_roll, h_twist, h_length;
    int h_strength;         // bond strength factor, -1 without scatter and adhesion
    int h_length0;          // rest length at formation, -1 without creep
    int h_age;              // how long an unbonded pair has touched, -1 without adhesion
    // per-atom properties
    FixPropertyAtom *fix_agglomerate, *fix_broken, *fix_intact, *fix_broken_tension, *fix_broken_shear;
    FixPropertyAtom *fix_adhered;   // bonds formed by adhesion (bondAdhesion on)
    // contact distance factor: the longest a bond may creep to and the one in use (creep on)
    struct Reach {
      double stretch;   // largest elastic stretch before a break + 0.02, per (r_i + r_j)
      double formed;    // 1 + bondGap + stretch: a bond as formed
      double full;      // formed + (1 + bondGap) bondCreepMaxStretch: registered at each run's start
      double floor;     // the factor before ours was registered (neigh_modify, other models)
      double seen;      // this pass: the largest need of a bond, L/(r_i + r_j) + stretch
      bool adaptive;    // creep on: the factor follows the longest bond
    } reach;
    // stability limit
    double m_min, kn_max, kt_max, gamma_over_sqrt_kn, zeta_base, dt_crit_base;
  };
}
}
#endif // NORMAL_MODEL_HOOKE_BOND_H_
#endif
