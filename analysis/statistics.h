// Statistics of samples and of correlated time series (docs/statistics.md), the one
// module every report uses for means and error bars:
//  - mean_sem: sample mean and naive standard error (independent samples);
//  - autocorrelation, statistical_inefficiency (Geyer's initial monotone sequence),
//    the effective sample size and the standard error corrected for correlation;
//  - detect_equilibration: the start t0 of the equilibrated region, the candidate that
//    maximises the effective sample size of [t0, n) (Chodera, JCTC 12, 1799, 2016);
//  - stationarity of a region: a test of the means of its thirds and CUSUM tests of
//    step changes, located by segmentation; a frozen-chain test (consecutive
//    values that repeat) and a positions test for stored deposits (Cage_tracker);
//  - across replicas: split R-hat and a heterogeneity test of the replica means;
//  - analyse_series: all of that for one chain, with a verdict stationary / drifting /
//    frozen, and warnings as plain sentences.
// Numeric kernels: spans in, values out, no I/O. Results depend only on the input.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace silo::analysis {

// ---- Independent samples ------------------------------------------------------------

// SEM = sample standard deviation (n - 1) / sqrt(n). The mean is NaN for no values,
// the SEM NaN for fewer than two.
struct Mean_sem {
  double mean = NAN, sem = NAN;
  std::size_t n = 0;
};

Mean_sem mean_sem(std::span<const double> v);

// ---- Correlation ----------------------------------------------------------------------

// Normalised autocorrelation rho(0..max_lag) of x about its own mean, with the biased
// (divide by n) autocovariance estimator, so that the sequence is positive definite;
// rho(0) = 1. Lags past n - 1 are omitted. A constant series (zero variance) gives
// rho(0) = 1 and NaN elsewhere; fewer than two values give an empty vector.
std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag);

struct Inefficiency {
  double g = NAN;         // statistical inefficiency g = 1 + 2 sum_{t>=1} rho(t) = 2 tau_int
  std::size_t lags = 0;   // autocorrelations summed (the truncation of the initial sequence)
  bool constant = false;  // zero variance: g is set to n (one independent value), see below
};

// Geyer's initial monotone sequence estimator (Geyer, Stat. Sci. 7, 473, 1992): the pair
// sums Gamma_k = rho(2k) + rho(2k+1) are summed while positive and made non-increasing;
// g = -1 + 2 sum Gamma_k, floored at 1. Fewer than two values: g = NaN. A constant series:
// g = n, so that n_eff = 1 (a frozen chain is one sample, whatever its length).
Inefficiency statistical_inefficiency(std::span<const double> x);

// Mean, naive SEM, g, effective sample size n / g and corrected SEM = SEM * sqrt(g)
// (NaN for a constant series: its error cannot be estimated from the series).
struct Series_summary {
  std::size_t n = 0;
  double mean = NAN, sem = NAN;
  double g = NAN, n_eff = NAN, sem_corrected = NAN;
};
Series_summary summarise_series(std::span<const double> x);

// ---- Equilibration --------------------------------------------------------------------

struct Equilibration {
  std::size_t t0 = 0;  // index of the first value of the equilibrated region
  double g = NAN;      // statistical inefficiency of [t0, n)
  double n_eff = NAN;  // (n - t0) / g, the maximum over the candidates
};

// Candidates t0 = 0, s, 2s, ... with s = max(1, n / max_candidates), up to the last t0
// that leaves at least max(10, n / 10) values; the first candidate with the largest
// effective sample size wins. A series shorter than 20 values gives t0 = 0.
Equilibration detect_equilibration(std::span<const double> x, std::size_t max_candidates = 200);

// ---- Stationarity ---------------------------------------------------------------------

struct Thirds_test {
  bool tested = false;  // needs at least 30 values
  double means[3] = {NAN, NAN, NAN};
  double sem = NAN;   // corrected SEM of one third (pooled g and residual variance)
  double chi2 = NAN;  // sum over thirds of ((m_j - m) / sem)^2, 2 degrees of freedom
  double p_value = NAN;
};
// Means of the three thirds of x against corrected errors. The variance and g are
// estimated from the residuals about each third's own mean, so that a drift does not
// inflate the error that is meant to detect it.
Thirds_test thirds_test(std::span<const double> x);

struct Change_point {
  std::size_t index = 0;                       // first index of the new level (relative to the span given)
  double mean_before = NAN, mean_after = NAN;  // levels of the neighbouring segments
  double statistic = NAN;  // max |CUSUM| / (sigma_long_run sqrt(m)) over the segment between its neighbours
  double p_value = NAN;    // its (studentised) Kolmogorov tail probability
};

// Step changes of the mean of x (docs/statistics.md). A greedy least-squares segmentation
// proposes up to max_points splits (segments of at least min_segment values); each split
// is tested by the CUSUM of the segment between its neighbouring splits,
//   max_k |S_k| / (sigma_lr sqrt(m)),  S_k = sum_{i<k} (x_i - segment mean),
// with sigma_lr^2 = g s^2 of the residuals about the segment means, which under a
// stationary series tends to the supremum of a Brownian bridge (Kolmogorov); the p-value
// allows for the uncertainty of sigma_lr. The least significant split is dropped and the
// rest re-tested until every one has p < alpha. Sorted by index; empty below 2 min_segment.
std::vector<Change_point> change_points(std::span<const double> x, double alpha = 0.01, std::size_t max_points = 4,
                                        std::size_t min_segment = 20);

// ---- Freezing -------------------------------------------------------------------------

// Fraction of consecutive pairs of x that are equal within a relative tolerance
// |x_{i+1} - x_i| <= tolerance * max(|x_i|, |x_{i+1}|, 1e-300). 0 for fewer than two values.
double repeat_fraction(std::span<const double> x, double tolerance = 1e-10);

// Positions of the disks of stored deposits of one chain against the first one given:
// a disk has escaped its cage when its center is more than `cage` diameters from where it
// was (ids are kept by tapping). The bed is frozen when no deposit has more than
// `frozen_fraction` of its disks out of their cages. Memory: one copy of the first deposit.
class Cage_tracker {
 public:
  explicit Cage_tracker(double cage = 0.5, double frozen_fraction = 0.01) : cage_(cage), frozen_(frozen_fraction) {}
  // x, y: centers by disk id. A deposit with another number of disks is refused
  // (std::invalid_argument): positions can only be compared disk by disk.
  void add(std::span<const double> x, std::span<const double> y);
  std::size_t deposits() const { return deposits_; }
  double max_escaped_fraction() const { return max_fraction_; }  // NaN before the second deposit
  double last_mean_displacement() const { return last_mean_; }   // mean |r - r_first| of the last deposit
  bool is_frozen() const { return deposits_ >= 2 && !(max_fraction_ > frozen_); }
  double cage() const { return cage_; }
  double frozen_fraction() const { return frozen_; }
  // The whole state, to store a tracker and restore it exactly (study/analysis_cache.h).
  struct State {
    double cage = 0.5, frozen = 0.01;
    std::vector<double> x0, y0;
    std::size_t deposits = 0;
    double max_fraction = NAN, last_mean = NAN;
  };
  State state() const { return {cage_, frozen_, x0_, y0_, deposits_, max_fraction_, last_mean_}; }
  static Cage_tracker from_state(State s) {
    Cage_tracker t(s.cage, s.frozen);
    t.x0_ = std::move(s.x0);
    t.y0_ = std::move(s.y0);
    t.deposits_ = s.deposits;
    t.max_fraction_ = s.max_fraction;
    t.last_mean_ = s.last_mean;
    return t;
  }

 private:
  double cage_, frozen_;
  std::vector<double> x0_, y0_;
  std::size_t deposits_ = 0;
  double max_fraction_ = NAN, last_mean_ = NAN;
};

// ---- Replicas -------------------------------------------------------------------------

// Split R-hat (Gelman et al., Bayesian Data Analysis, 3rd ed., 11.4): every chain is cut
// into halves (the shortest chain's length decides), and R-hat = sqrt(var+ / W) over the
// halves. NaN with fewer than 4 values per chain or zero within-chain variance.
double split_rhat(const std::vector<std::span<const double>>& chains);

struct Heterogeneity {
  std::size_t k = 0;     // replicas with a finite mean and corrected SEM
  double mean = NAN;     // inverse-variance weighted mean
  double q = NAN;        // Cochran's Q = sum w_i (m_i - mean)^2, w_i = 1 / sem_i^2
  double p_value = NAN;  // chi^2 with k - 1 degrees of freedom
  double i2 = NAN;       // max(0, (Q - (k - 1)) / Q): the share of the spread not explained by the errors
};
Heterogeneity replica_heterogeneity(std::span<const double> means, std::span<const double> sems);

// ---- One chain, all of it -------------------------------------------------------------

enum class Verdict { stationary, drifting, frozen };
const char* to_string(Verdict v);

struct Series_options {
  // First index of the production region. Unset: the region starts at the detected t0.
  std::optional<std::size_t> region_start;
  double alpha = 0.01;              // level of each stationarity test (and of replica agreement)
  double repeat_tolerance = 1e-10;  // relative, see repeat_fraction
  double frozen_repeats = 0.5;      // frozen when at least this share of consecutive pairs repeat
};

struct Series_analysis {
  std::size_t n = 0;             // values in the whole series
  Equilibration equilibration;   // over the whole series
  std::size_t region_start = 0;  // the region every field below describes: [region_start, n)
  Series_summary region;
  Thirds_test thirds;
  std::vector<Change_point> changes;  // indices into the whole series
  double repeats = 0;                 // repeat_fraction of the region
  bool frozen_values = false;
  bool drifting = false;
  Verdict verdict = Verdict::stationary;
};

// Needs at least 2 values in the region (throws std::invalid_argument otherwise); tests
// that need more values report tested = false and do not count against stationarity.
Series_analysis analyse_series(std::span<const double> x, const Series_options& options = {});

// The verdict with positions: a frozen bed makes the chain frozen whatever its values say.
Verdict combined_verdict(const Series_analysis& a, const Cage_tracker* positions);

// Plain sentences, one per problem (none for a healthy stationary chain), each starting
// with `label` (e.g. "A = 1.1"). `taps` maps indices to tap numbers (empty: the index),
// `quantity` names the observable ("phi").
std::vector<std::string> series_warnings(const Series_analysis& a, const std::string& label,
                                         const std::string& quantity, std::span<const double> taps = {},
                                         const Cage_tracker* positions = nullptr);

// ---- Several replicas of one chain ---------------------------------------------------

// The chains of one amplitude (independent replicas of one protocol), each analysed by
// analyse_series with the same options, and combined:
//  - mean and naive sem over all region values pooled (every value counts once);
//  - n_eff = sum of the replicas' n_eff, g = pooled n / n_eff;
//  - sem_corrected = sqrt(sum_r (n_r / n)^2 sem_corrected_r^2) (independent replicas),
//    raised to the spread of the replica means sd / sqrt(k) when the replicas disagree
//    (Cochran's Q, p < alpha): chains in different states are k samples, not sum n_eff;
//  - verdict: frozen if any replica is, else drifting if any replica drifts, else stationary;
//  - split R-hat over the regions.
struct Replica_analysis {
  std::vector<Series_analysis> replicas;
  std::size_t n = 0;  // pooled region values
  double mean = NAN, sem = NAN, g = NAN, n_eff = NAN, sem_corrected = NAN;
  double sem_between = NAN;  // sd of the replica means / sqrt(k) (k >= 2)
  double rhat = NAN;
  Heterogeneity heterogeneity;
  bool replicas_agree = true;
  Verdict verdict = Verdict::stationary;
};
// `options`: one per chain, or one for every chain (empty: defaults). `positions`: per
// replica a Cage_tracker or nullptr (empty: none), folded into the verdicts.
Replica_analysis analyse_replicas(const std::vector<std::span<const double>>& chains,
                                  const std::vector<Series_options>& options = {},
                                  const std::vector<const Cage_tracker*>& positions = {});

// The sentences of every replica (labelled "<label>, replica <r>" when there are several)
// and one for replicas that disagree.
std::vector<std::string> replica_warnings(const Replica_analysis& a, const std::string& label,
                                          const std::string& quantity,
                                          const std::vector<std::span<const double>>& taps = {},
                                          const std::vector<const Cage_tracker*>& positions = {});

// ---- Decisions of a running chain (the protocol options of docs/statistics.md) --------

// equilibration = "auto": the chain has equilibrated once the t0 detected on its history
// leaves a region [t0, n) that is stationary by analyse_series with at least `min_n_eff`
// effective samples, or that is frozen (more taps would not change it).
struct Equilibration_check {
  bool equilibrated = false;
  std::size_t t0 = 0;
  double n_eff = NAN;
  Verdict verdict = Verdict::stationary;
};
Equilibration_check check_equilibration(std::span<const double> history, double min_n_eff = 50);

// target_sem: the production values have reached `target` when their corrected SEM is at
// most `target` with at least `min_n_eff` effective samples (so that a lucky early
// underestimate of g does not stop the chain).
bool is_target_sem_reached(std::span<const double> production, double target, double min_n_eff = 20);

// store = "decorrelated": taps between stored deposits, max(floor, ceil(g)) with g the
// statistical inefficiency of `values` (per tap); `floor` for fewer than 2 values.
std::int64_t decorrelated_spacing(std::span<const double> values, std::int64_t floor);

// A tap or index rounded for a sentence: two significant digits from 100 on ("~4000").
std::string approximate_position(double tap);

}  // namespace silo::analysis
