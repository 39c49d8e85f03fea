// Clogging statistics of avalanche sequences (docs/clogging.md): the geometry of
// the arch that blocks the outlet, the statistics of the avalanches of one
// aperture, and the fits of the mean avalanche against the aperture.
//
// Guarantees: read-only, no I/O; results depend only on the input (and on the
// seed given for the bootstrap p-value, drawn from its own Rng stream).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "analysis/arches.h"
#include "analysis/statistics.h"
#include "core/packing.h"

namespace silo::analysis {

// ---- The blocking arch ----------------------------------------------------------------

// Angle (degrees, in [0, 360)) at every disk of `arch`, left to right: at disk i,
// between the segments from its center to its left and right neighbours, measured
// on the side facing the outlet (below the arch): phi_i = (atan2(b) - atan2(a))
// mod 360 with a = left neighbour - c_i, b = right neighbour - c_i. A straight
// horizontal chain gives 180, the crown of an arch bent upward less than 180, a
// disk lower than both neighbours (a "defect", Lozano et al., PRL 109, 068001,
// 2012) more than 180. The neighbours of the end disks outside the arch are the
// supports they rest on: a disk's center, or the contact point on a wall.
std::vector<double> arch_angles(const Packing& packing, const Arch& arch);

struct Arch_geometry {
  std::size_t disks = 0;  // 0: no blocking arch
  double span = NAN;      // horizontal extent of the centers
  double height = NAN;    // vertical extent of the centers
  double max_angle = NAN;  // the largest of arch_angles (degrees)
};

// The blocking arch of a packing over its aperture (analyse_arches), or disks = 0.
Arch_geometry blocking_arch_geometry(const Packing& packing);
Arch_geometry arch_geometry(const Packing& packing, const Arch& arch);

// ---- One aperture ----------------------------------------------------------------

// The avalanches of a sequence (or of several at one aperture, in order) that the
// statistics use: the complete ones, after an unclogging and ended by a clog
// (the opening of the outlet under the deposit starts from another bed and is left
// out), and the disks of a last avalanche that emptied the silo (censored: the
// silo ran out, not the avalanche).
struct Sequence_sample {
  std::vector<double> sizes;  // complete avalanches, in order
  double censored = 0;        // disks of the censored avalanches (0: none)
};

struct Sequence_statistics {
  std::size_t clogs = 0;           // complete avalanches
  double mean_size = NAN;          // mean of the complete avalanches
  double sem = NAN;                // its error, corrected for the correlation of successive avalanches
  double sem_naive = NAN;          // s / sqrt(n)
  double g = NAN, n_eff = NAN;     // statistical inefficiency (Geyer) and n / g
  // Exponential tail: the sizes s >= tail_from (the median) give the excesses s -
  // tail_from, geometric with ratio q = m / (1 + m) for their mean m; exp_rate = -ln q
  // per disk, its error (1 - q) / sqrt(tail_n q) times sqrt(g).
  double tail_from = NAN;
  std::size_t tail_n = 0;
  double exp_rate = NAN, exp_rate_error = NAN;
  // Standard deviation over mean of the excesses: 1 / sqrt(q) ~ 1 for an exponential
  // (geometric) tail, above 1 for a broader one.
  double tail_cv = NAN;
  // Kolmogorov-Smirnov distance to the geometric law P(s) = p (1 - p)^(s - 1), s >= 1,
  // of the same mean (p = 1 / mean), and its p-value by a parametric bootstrap
  // (ks_bootstrap samples of the same size from that law, p refitted to each, Rng(seed,
  // ks_stream)): p = (1 + #{D* >= D}) / (1 + B).
  double ks_d = NAN, ks_p = NAN;
  std::size_t ks_bootstrap = 0;
  // Clogging probability per disk passing the outlet: the maximum-likelihood p of the
  // geometric law with the censored avalanche, clogs / (disks out of the complete and
  // censored avalanches), and its error p sqrt((1 - p) g / clogs).
  double clog_probability_per_disk = NAN, clog_probability_error = NAN;
  // The mean of that geometric law, 1 / p, with error sigma_p / p^2: the mean avalanche
  // with the censored ones counted (the mean of the complete ones is biased low when the
  // avalanches are not small against the silo's content).
  double mean_size_censored = NAN, mean_size_censored_error = NAN;
};

inline constexpr std::uint64_t ks_stream = 0x6b5b0075ull;

// Needs no minimum: fields that need more avalanches stay NaN (2 for the errors, 1
// for the rest).
Sequence_statistics sequence_statistics(const Sequence_sample& sample, std::uint64_t seed,
                                        std::size_t bootstrap = 999);

// The Kolmogorov-Smirnov distance sup_s |F_n(s) - F(s)| between the sizes' empirical
// law and the geometric law of ratio 1 - p on s >= 1 (both step functions jump at the
// integers only, so the supremum is over integers).
double ks_distance_geometric(std::span<const double> sizes, double p);

// ---- Over apertures --------------------------------------------------------------

struct Fit_parameter {
  std::string name;
  double value = NAN, error = NAN;  // error from the covariance (J^T W J)^-1, not rescaled
};

struct Model_fit {
  std::string model;  // "power_law" or "exponential"
  bool converged = false;
  std::vector<Fit_parameter> parameters;
  double chi2 = NAN;
  std::size_t points = 0;
  int dof = 0;
  double aic = NAN;  // chi2 + 2 k (Gaussian errors of known size)
  // Power law only: the fit did not converge because Dc ran off (beyond max D + 10
  // (max D - min D)), lowering chi2 all the way: no finite divergence fits better than
  // the limit Dc -> infinity, gamma / Dc -> c, which is exponential growth A' exp(c D).
  bool runaway = false;
  // runaway: gamma / (Dc - mean D) where it stopped, the slope d ln<s> / dD at the mean
  // aperture (the c of the limit)
  double limit_rate = NAN;
};

// Weighted nonlinear least squares (Levenberg-Marquardt) of mean(D) with errors sem:
//  - power_law: mean = A (Dc - D)^-gamma, Dc > max D (parameters A, Dc, gamma);
//  - exponential: mean = A exp(B D^2) (parameters A, B).
// Needs at least 3 points with finite positive means and errors (the power law then
// has 0 degrees of freedom and fits them exactly); otherwise converged = false.
Model_fit fit_power_law(std::span<const double> apertures, std::span<const double> means,
                        std::span<const double> sems);
Model_fit fit_exponential(std::span<const double> apertures, std::span<const double> means,
                          std::span<const double> sems);

struct Clogging_fit {
  Model_fit power_law, exponential;
  // The model of the lower AIC; "none" when the power law ran away (no finite Dc: the
  // divergence is not supported, and its limit is exponential growth); "" when a fit failed.
  std::string preferred;
  double delta_aic = NAN;      // AIC(other) - AIC(preferred) >= 0
  double relative_likelihood = NAN;  // exp(-delta_aic / 2): how probable the other is relative to it
};
Clogging_fit fit_clogging(std::span<const double> apertures, std::span<const double> means,
                          std::span<const double> sems);

// ---- Arch geometry ---------------------------------------------------------------

// One clog: the arch that ended an avalanche, and what followed it.
struct Clog_record {
  Arch_geometry arch;
  double next_size = NAN;   // the avalanche after its unclogging (NaN: none, or censored)
  int next_attempts = 0;    // unclogging attempts it took (0: none followed)
};

struct Bin_histogram {
  double bin_width = 1, from = 0;  // bin k is [from + k w, from + (k + 1) w)
  std::vector<std::size_t> counts;
};

struct Angle_bin {
  double lo = 0, hi = 0;  // [lo, hi) degrees
  std::size_t arches = 0;
  Mean_sem next_size;      // the avalanches after these arches (complete ones)
  Mean_sem next_attempts;  // the unclogging attempts they took
};

struct Arch_distributions {
  std::size_t clogs = 0;         // clogs given
  std::size_t without_arch = 0;  // of which with no arch spanning the outlet
  std::vector<std::size_t> size_counts;  // size_counts[s]: blocking arches of s disks
  Bin_histogram span;                        // bins of 0.25 d from 0
  Bin_histogram max_angle;                   // bins of 5 degrees from 90
  std::vector<Angle_bin> by_angle;       // bins of 10 degrees from 90 to 180 (the last closed)
  // Pearson correlation of the max angle with the next avalanche (NaN below 3 pairs).
  double angle_next_size_correlation = NAN;
};
Arch_distributions arch_distributions(std::span<const Clog_record> clogs);

}  // namespace silo::analysis
