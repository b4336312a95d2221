#pragma once
/// Seeded random inputs for the type-reduction tests: consequents and firing intervals covering
/// the cases docs/model.md §5 names (ties, all-equal θ, zero firing, one rule firing,
/// the paper's 0.64 ratio, inputs far from every centre, type-1, tiny weights).

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "control/fuzzy/fuzzy_types.hpp"
#include "control/fuzzy/it2_tsk_fls.hpp"

namespace octosim::control::testing {

struct ReductionCase {
  std::string kind;
  RuleVector theta_l{};
  RuleVector theta_r{};
  FiringIntervals f;
};

inline constexpr int kCaseKinds = 9;

/// Case `index` of a seeded stream; the kind cycles with the index so every kind is drawn
/// equally often.
inline ReductionCase make_case(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> size(1, static_cast<int>(kMaxRules));
  const std::array<double, 5> scales = {1.0, 1e-3, 10.0, 1e3, 1e5};
  const double scale = scales[std::uniform_int_distribution<std::size_t>(0, scales.size() - 1)(rng)];
  auto symmetric = [&] { return scale * (2.0 * unit(rng) - 1.0); };

  ReductionCase c;
  std::size_t m = static_cast<std::size_t>(size(rng));
  c.f.size = m;
  auto random_intervals = [&] {
    for (std::size_t l = 0; l < m; ++l) {
      c.f.upper[l] = unit(rng);
      c.f.lower[l] = c.f.upper[l] * unit(rng);
    }
  };
  auto random_theta = [&] {
    for (std::size_t l = 0; l < m; ++l) {
      c.theta_l[l] = symmetric();
      c.theta_r[l] = symmetric();
    }
  };

  switch (index % kCaseKinds) {
    case 0:
      c.kind = "generic";
      random_theta();
      random_intervals();
      break;
    case 1: {
      c.kind = "ties";
      const std::array<double, 4> values = {-1.0, 0.0, 0.5, 2.0};
      std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
      for (std::size_t l = 0; l < m; ++l) {
        c.theta_l[l] = scale * values[pick(rng)];
        c.theta_r[l] = scale * values[pick(rng)];
      }
      random_intervals();
      break;
    }
    case 2: {
      c.kind = "all_equal";
      const double v = symmetric(), w = symmetric();
      std::fill(c.theta_l.begin(), c.theta_l.begin() + static_cast<std::ptrdiff_t>(m), v);
      std::fill(c.theta_r.begin(), c.theta_r.begin() + static_cast<std::ptrdiff_t>(m), w);
      random_intervals();
      break;
    }
    case 3: {
      c.kind = "zero_firing";
      random_theta();
      random_intervals();
      bool any = false;
      for (std::size_t l = 0; l < m; ++l) {
        const double u = unit(rng);
        if (u < 0.4)
          c.f.upper[l] = c.f.lower[l] = 0.0;  // rule off
        else if (u < 0.7)
          c.f.lower[l] = 0.0;  // only its upper MF fires
        any = any || c.f.upper[l] > 0.0;
      }
      if (!any) c.f.upper[0] = 0.5;  // keep one rule alive; no firing at all is its own test
      break;
    }
    case 4: {
      c.kind = "one_rule";
      random_theta();
      std::fill(c.f.upper.begin(), c.f.upper.end(), 0.0);
      std::fill(c.f.lower.begin(), c.f.lower.end(), 0.0);
      const std::size_t on = std::uniform_int_distribution<std::size_t>(0, m - 1)(rng);
      c.f.upper[on] = unit(rng) + 1e-3;
      c.f.lower[on] = unit(rng) < 0.5 ? 0.0 : c.f.upper[on] * unit(rng);
      break;
    }
    case 5:
      c.kind = "paper_ratio";
      random_theta();
      for (std::size_t l = 0; l < m; ++l) {
        c.f.upper[l] = unit(rng);
        c.f.lower[l] = 0.64 * c.f.upper[l];
      }
      break;
    case 6: {
      c.kind = "far_input";
      const std::array<Fou, 3> fous = {Fou::scaled, Fou::uncertain_sigma, Fou::uncertain_mean};
      const Fou fou = fous[std::uniform_int_distribution<std::size_t>(0, 2)(rng)];
      const It2TskFls fls({3.0, 2.0}, Footprint{fou, 0.2, false});
      const double reach = std::pow(10.0, 1.0 + 4.0 * unit(rng));  // 10 .. 1e5 times the range
      fls.fire(reach * (2.0 * unit(rng) - 1.0), reach * (2.0 * unit(rng) - 1.0), c.f);
      m = c.f.size;
      random_theta();
      break;
    }
    case 7:
      c.kind = "type1";
      random_theta();
      random_intervals();
      c.f.lower = c.f.upper;
      break;
    case 8:
      c.kind = "tiny_weights";
      random_theta();
      for (std::size_t l = 0; l < m; ++l) {
        c.f.upper[l] = std::exp(-700.0 * unit(rng));
        // Lower factor kept ≥ 1e-3 (or 0) so no weight goes subnormal and loses precision.
        c.f.lower[l] = c.f.upper[l] * (unit(rng) < 0.3 ? 0.0 : std::max(1e-3, unit(rng)));
      }
      break;
  }
  return c;
}

/// 1e-12 · max(1, max|θ|): the agreement every exact method must reach (§5).
inline double agreement_tolerance(const RuleVector& theta, std::size_t m) {
  double largest = 1.0;
  for (std::size_t l = 0; l < m; ++l) largest = std::max(largest, std::fabs(theta[l]));
  return 1e-12 * largest;
}

}  // namespace octosim::control::testing
