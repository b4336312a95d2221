#pragma once
/// One subsystem of the paper's adaptive controller, (29)-(35), (56)-(87)
/// (docs/model.md §7):
///   F̂ = ½(θ_FLᵀ ξ_FL + θ_FRᵀ ξ_FR),  ĝ = ½(θ_gLᵀ ξ_gL + θ_gRᵀ ξ_gR)           (29), (30)
///   s = ė + c e,  u = (−c ė − F̂ + ÿ_d − η · T1FLC(s)) / ĝ                      (31), (59)
///   θ̇_FL = γ1 s ξ_FL,  θ̇_FR = γ2 s ξ_FR,  θ̇_gL = γ3 s ξ_gL u,  θ̇_gR = γ4 s ξ_gR u   (32)-(35)
/// F̂ and ĝ share the antecedents (one It2TskFls over (y, ẏ)), but each of the four consequent
/// vectors has its own type reduction and so its own switch point: four a step. The laws are
/// integrated by forward Euler at dt_control and projected onto |θ_F| ≤ M_F and
/// θ_g ∈ [g_min, g_max] (the paper's Ω_F, Ω_g): ĝ, a convex combination of θ_g, never reaches 0.

#include <array>
#include <memory>

#include "control/controller_config.hpp"
#include "control/fuzzy/fixed_point_reducer.hpp"
#include "control/fuzzy/fuzzy_types.hpp"
#include "control/fuzzy/it2_tsk_fls.hpp"
#include "control/fuzzy/rule_passes.hpp"
#include "control/fuzzy/t1_hitting_flc.hpp"
#include "control/fuzzy/type_reducer.hpp"
#include "control/subsystem_law.hpp"

namespace octosim::control {

/// The adapted consequents of one subsystem: all that changes as it learns.
struct AdaptiveState {
  RuleVector theta_fl{};
  RuleVector theta_fr{};
  RuleVector theta_gl{};
  RuleVector theta_gr{};
};

class AdaptiveSubsystem final : public SubsystemLaw {
 public:
  /// Every θ_F starts at theta_f_init and every θ_g at theta_g_init.
  /// @throws std::invalid_argument on c ≤ 0, η < 0, β ≤ 0, a negative γ, bounds with
  /// g_min ≤ 0 or g_min > g_max, M_F < 0, initial values outside the projection sets,
  /// dt ≤ 0, or an invalid range/footprint (It2TskFls).
  AdaptiveSubsystem(const AdaptiveAxisConfig& config, const Footprint& footprint, TypeReduction method,
                    double theta_f_init, double theta_g_init, double dt);

  SubsystemOutput compute(const SubsystemInput& in) override;
  void adapt(double u_applied, bool limited) override;
  bool has_estimates() const override { return true; }
  /// The last step's insides (after compute() and adapt()); recomputes the true grades and
  /// firings from the inputs it kept, reads θ as the step used it, and the type-reduced ends it
  /// computed. Does not allocate, changes nothing.
  bool internals(SubsystemInternals& out) const override;

  /// The consequents, with the last adapt()'s step (which the next compute() applies) included.
  AdaptiveState state() const;
  /// Restores consequents (a snapshot, or a test's starting point). Not projected: the caller
  /// supplies values inside the sets.
  void set_state(const AdaptiveState& state) {
    state_ = state;
    step_pending_ = false;
  }

 private:
  enum Expansion { kFl = 0, kFr = 1, kGl = 2, kGr = 3 };

  AdaptiveAxisConfig config_;
  double dt_;
  It2TskFls fls_;
  T1HittingFlc hitting_;
  TypeReduction method_;
  std::array<FixedPointReducer, 4> fixed_point_;          // method `fast`: the four in one pass
  std::array<std::unique_ptr<TypeReducer>, 4> reducers_;  // any other method: one at a time
  AdaptiveState state_;
  // From the last compute(), for adapt(): ξ_k = xi_scale_[k] · xi_[k].
  FiringIntervals firing_;
  std::array<RuleVector, 4> xi_{};
  std::array<double, 4> xi_scale_{};
  // adapt() only records the laws' steps, (32)-(35): a rate and a box per consequent vector;
  // the next compute() takes them in the same passes over the rules as its type reductions
  // (rule_passes::step_then_partition).
  struct PendingStep {
    double rate, low, high;
  };
  std::array<PendingStep, 4> step_{};
  bool step_pending_ = false;
  /// The pending steps on these four θ (in expansion order) and this subsystem's weights.
  std::array<rule_passes::LawSlot, 4> laws(const std::array<RuleVector*, 4>& theta) const;
  double s_ = 0.0;
  bool pending_ = false;
  // Kept for internals() only: plain stores, a few a step.
  Footprint footprint_;
  SubsystemInput last_in_{};
  std::array<double, 4> last_y_{};
  double last_u_ = 0.0;
  bool g_frozen_ = false;
};

}  // namespace octosim::control
