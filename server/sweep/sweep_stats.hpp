#pragma once
/// The statistics of a sweep's results, as pure functions of plain numbers (no store, no JSON):
/// summaries with quantiles, the Wilson interval of a success rate, and Student-t intervals of
/// paired differences. Empty inputs give NaN, never an exception.

#include <cstddef>
#include <span>
#include <vector>

namespace octosim::sweep {

/// n, mean, sample standard deviation (n − 1), min, p5, p25, p50, p75, p95, max of a set of
/// values (p25 and p75 bound a box plot's box).
/// NaN for what n does not define (everything at n = 0, sd at n = 1).
struct Summary {
  std::size_t n = 0;
  double mean, sd, min, p5, p25, p50, p75, p95, max;
};

/// The p-quantile (0 ≤ p ≤ 1) of ascending values by linear interpolation between order
/// statistics, Hyndman & Fan (1996) type 7 (R's default, NumPy's "linear"):
/// h = (n − 1) p, Q = x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋ + 1] − x[⌊h⌋]) (0-based).
double quantile_sorted(std::span<const double> sorted, double p);

/// Mean and sd in two passes (the mean first, then the squared deviations from it), summed in
/// the order given, so the same values in the same order give the same bits.
Summary summarize(std::span<const double> values);

struct Interval {
  double lo, hi;
};

/// The two-sided 97.5 % point of the standard normal, for 95 % intervals.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson's score interval for a binomial proportion, Wilson (1927):
/// (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), with p̂ = successes / n.
Interval wilson_interval(std::size_t successes, std::size_t n, double z = kZ95);

/// The p-quantile of Student's t distribution with df > 0 degrees of freedom, found by
/// bisection on its CDF, F(t) = 1 − ½ I_{df/(df+t²)}(df/2, ½) for t ≥ 0 (I the regularised
/// incomplete beta function, evaluated by its continued fraction, Numerical Recipes §6.4).
double student_t_quantile(double p, double df);
/// Student's t CDF at t with df degrees of freedom.
double student_t_cdf(double t, double df);

/// Differences a[i] − b[i] over the pairs: their mean, sd and the 95 % t interval
/// mean ± t(0.975, n − 1) · sd / √n. NaN bounds for n < 2.
struct PairedDifference {
  std::size_t n = 0;
  double mean, sd;
  Interval ci;
};
/// a and b must be the same length (the values two controllers had on the same cases).
PairedDifference paired_difference(std::span<const double> a, std::span<const double> b);

}  // namespace octosim::sweep
