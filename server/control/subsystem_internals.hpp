#pragma once
/// A read-only snapshot of one subsystem's insides at one control step (issue 14): what the
/// law computed, with the numbers behind it. Fixed size, no allocation: a controller fills it on
/// request (Controller::internals) from what it kept of its last step, without touching its
/// state, so taking it changes no bit of the run.
///
/// For the fuzzy laws (it2_adaptive, t1_adaptive) it holds, per FLS input, the membership
/// grades of the seven sets, the 49 firing intervals as the true products of those grades
/// (not the controller's normalised firing, which differs by a common factor that changes
/// neither y nor ξ, §5 "Numerics"), the consequents θ the step used, the four type-reduced ends
/// with their switch points, the hitting term and the projection state. The baselines fill the
/// common part and their named terms.

#include <array>
#include <cstddef>

#include "control/controller.hpp"
#include "control/controller_config.hpp"
#include "control/fuzzy/fuzzy_types.hpp"

namespace octosim::control {

enum class InternalsKind { none, fuzzy, smc, pid };

/// One FLS input: its value, the nominal Gaussians and the grades of value in each set.
struct FuzzyInputInternals {
  static constexpr std::size_t kSets = 7;
  double value = 0.0;
  std::array<double, kSets> centre{};
  double sigma = 0.0;  ///< nominal width, the same for the seven sets
  std::array<double, kSets> lower{};
  std::array<double, kSets> upper{};
};

/// One type-reduced interval [y_l, y_r] of (24)-(27) and its switch points k_l, k_r: the number
/// of rules, in the ascending order of θ_L (θ_R), that take their upper (lower) firing.
struct TypeReducedInternals {
  double yl = 0.0, yr = 0.0;
  int kl = 0, kr = 0;
  double value = 0.0;  ///< ½(y_l + y_r): F̂ or ĝ, (28)-(30)
};

/// A named term of a baseline law (smc, pid). The name is a string literal.
struct NamedTerm {
  const char* name = "";
  double value = 0.0;
};

struct SubsystemInternals {
  static constexpr std::size_t kRules = 49;
  static constexpr std::size_t kMaxTerms = 8;

  InternalsKind kind = InternalsKind::none;
  Axis axis = Axis::x;
  double e = 0.0;      ///< y − y_d (ψ wrapped)
  double e_dot = 0.0;  ///< ẏ − ẏ_d
  bool has_s = false;  ///< smc and the fuzzy laws have a sliding variable; pid has none
  double s = 0.0;      ///< ė + c e
  double c = 0.0;      ///< the surface slope
  double u = 0.0;      ///< the subsystem's control as computed this step

  // --- fuzzy (kind == fuzzy)
  bool type1 = false;  ///< t1_adaptive: lower == upper everywhere
  Fou fou = Fou::scaled;
  double fou_delta = 0.0;
  std::array<FuzzyInputInternals, 2> inputs{};
  RuleVector firing_lower{}, firing_upper{};  ///< rule 7 i + j, the true products of grades
  RuleVector theta_fl{}, theta_fr{}, theta_gl{}, theta_gr{};
  TypeReducedInternals f{}, g{};
  double eta = 0.0, beta = 0.0;
  double t1flc = 0.0;         ///< T1FLC(s) = sat(s/β), (8)-(13)
  double hitting_term = 0.0;  ///< η · T1FLC(s)
  bool g_frozen = false;      ///< the g-laws were frozen this step (clamp, saturation, non-finite)
  int theta_g_at_bound = 0;   ///< components of θ_gL and θ_gR (of 98) at g_min or g_max
  int theta_f_at_bound = 0;   ///< components of θ_FL and θ_FR (of 98) at ±M_F

  // --- smc, pid (kind == smc or pid)
  std::array<NamedTerm, kMaxTerms> terms{};
  std::size_t n_terms = 0;
  void add_term(const char* name, double value) {
    if (n_terms < kMaxTerms) terms[n_terms++] = {name, value};
  }
};

}  // namespace octosim::control
