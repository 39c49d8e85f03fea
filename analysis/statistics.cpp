#include "analysis/statistics.h"

#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>
#include <complex>
#include <cstdio>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace silo::analysis {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double mean_of(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

bool is_constant(std::span<const double> x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return *lo == *hi;
}

// In-place iterative radix-2 FFT (size a power of two); inverse without the 1/n factor.
void fft(std::vector<std::complex<double>>& a, bool inverse) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = 2 * std::numbers::pi / static_cast<double>(len) * (inverse ? 1 : -1);
    const std::complex<double> w_len(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= w_len;
      }
    }
  }
}

// Upper tail of the Kolmogorov distribution, P(sup |Brownian bridge| > x).
double kolmogorov_q(double x) {
  if (!(x > 0)) return 1;
  if (x == inf) return 0;
  if (x < 1.18) {  // the theta-function form converges fast for small x
    double s = 0;
    for (int k = 1; k <= 20; ++k) {
      const double j = 2 * k - 1;
      s += std::exp(-j * j * std::numbers::pi * std::numbers::pi / (8 * x * x));
    }
    return 1 - std::sqrt(2 * std::numbers::pi) / x * s;
  }
  double s = 0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * x * x);
    s += (k % 2 == 1 ? term : -term);
    if (term < 1e-18) break;
  }
  return std::clamp(2 * s, 0.0, 1.0);
}

// Degrees of freedom of a long-run variance estimated by summing `lags` autocorrelations
// of n values: a flat window of 2L + 1 lags has Var(estimate) / value^2 ~ 2 (2L + 1) / n
// (Priestley 1981, 6.2), the variance of chi^2_nu / nu with nu = n / (2L + 1); never more
// than the n - `means` of the variance itself.
double long_run_dof(const Inefficiency& ie, std::size_t n, std::size_t means) {
  const double nu = static_cast<double>(n) / static_cast<double>(2 * ie.lags + 1);
  return std::max(1.0, std::min(nu, static_cast<double>(n) - static_cast<double>(means)));
}

// g and variance of the residuals of x about piecewise-constant means (segments cut at
// `cuts`, ascending, inside (0, n)): the long-run variance a change would otherwise inflate.
struct Residual_spread {
  double variance = 0, g = 1;
  double dof = 0;  // degrees of freedom of the long-run variance g * variance
};
Residual_spread residual_spread(std::span<const double> x, const std::vector<std::size_t>& cuts) {
  std::vector<double> r(x.begin(), x.end());
  std::size_t a = 0;
  std::vector<std::size_t> ends = cuts;
  ends.push_back(x.size());
  for (std::size_t b : ends) {
    const double m = mean_of(x.subspan(a, b - a));
    for (std::size_t i = a; i < b; ++i) r[i] -= m;
    a = b;
  }
  double ss = 0;
  for (double v : r) ss += v * v;
  Residual_spread s;
  const auto dof = static_cast<double>(x.size() - ends.size());
  s.variance = ss / dof;
  s.dof = dof;
  if (s.variance > 0) {
    const Inefficiency ie = statistical_inefficiency(r);
    s.g = ie.g;
    s.dof = long_run_dof(ie, x.size(), ends.size());
  }
  return s;
}

// Studentised Kolmogorov tail: P(K > x sqrt(w)) averaged over w ~ chi^2_dof / dof, the
// uncertainty of the estimated long-run variance (midpoint rule in probability).
double studentised_kolmogorov_q(double x, double dof) {
  if (!(dof > 0) || !std::isfinite(dof) || dof > 1e6) return kolmogorov_q(x);
  constexpr int points = 64;
  double s = 0;
  for (int i = 0; i < points; ++i) {
    const double p = (i + 0.5) / points;
    const double w = 2 * boost::math::gamma_p_inv(dof / 2, p) / dof;
    s += kolmogorov_q(x * std::sqrt(w));
  }
  return s / points;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Decimals that show a difference `d` of values: at least 3, one more than its first digit.
int decimals_for(double d) {
  if (!(d > 0) || !std::isfinite(d)) return 3;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(d))) + 1, 3, 8);
}

std::string general(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace

Mean_sem mean_sem(std::span<const double> v) {
  Mean_sem m;
  m.n = v.size();
  if (v.empty()) return m;
  m.mean = mean_of(v);
  if (v.size() < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.sem = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return m;
}

std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  const std::size_t lags = std::min(max_lag, n - 1) + 1;
  if (is_constant(x)) {
    std::vector<double> rho(lags, NAN);
    rho[0] = 1;
    return rho;
  }
  std::size_t size = 1;
  while (size < 2 * n) size <<= 1;  // zero padding: the circular correlation is the linear one
  const double m = mean_of(x);
  std::vector<std::complex<double>> a(size);
  for (std::size_t i = 0; i < n; ++i) a[i] = x[i] - m;
  fft(a, false);
  for (auto& c : a) c = std::norm(c);
  fft(a, true);
  std::vector<double> rho(lags);
  const double c0 = a[0].real();
  for (std::size_t k = 0; k < lags; ++k) rho[k] = a[k].real() / c0;
  return rho;
}

Inefficiency statistical_inefficiency(std::span<const double> x) {
  Inefficiency r;
  const std::size_t n = x.size();
  if (n < 2) return r;
  if (is_constant(x)) {
    r.g = static_cast<double>(n);
    r.constant = true;
    return r;
  }
  // Short correlations (the common case) are summed directly, lag by lag, which stops as
  // soon as the sequence does; past `direct_lags` the whole function comes from the FFT.
  constexpr std::size_t direct_lags = 64;
  const double m = mean_of(x);
  std::vector<double> centered(n);
  for (std::size_t i = 0; i < n; ++i) centered[i] = x[i] - m;
  std::vector<double> fft_rho;
  double c0 = 0;
  for (double v : centered) c0 += v * v;
  const auto rho = [&](std::size_t lag) {
    if (lag == 0) return 1.0;
    if (lag < direct_lags) {
      double c = 0;
      for (std::size_t i = 0; i + lag < n; ++i) c += centered[i] * centered[i + lag];
      return c / c0;
    }
    if (fft_rho.empty()) fft_rho = autocorrelation(x, n - 1);
    return fft_rho[lag];
  };
  double sum = 0, previous = inf;
  std::size_t k = 0;
  for (; 2 * k + 1 < n; ++k) {
    double pair = rho(2 * k) + rho(2 * k + 1);
    if (!(pair > 0)) break;           // initial positive sequence
    pair = std::min(pair, previous);  // initial monotone sequence
    sum += pair;
    previous = pair;
  }
  r.lags = 2 * k;
  r.g = std::max(1.0, -1 + 2 * sum);
  return r;
}

Series_summary summarise_series(std::span<const double> x) {
  Series_summary s;
  const Mean_sem m = mean_sem(x);
  s.n = m.n;
  s.mean = m.mean;
  s.sem = m.sem;
  if (x.size() < 2) return s;
  const Inefficiency ie = statistical_inefficiency(x);
  s.g = ie.g;
  s.n_eff = static_cast<double>(x.size()) / ie.g;
  s.sem_corrected = ie.constant ? NAN : m.sem * std::sqrt(ie.g);
  return s;
}

Equilibration detect_equilibration(std::span<const double> x, std::size_t max_candidates) {
  const std::size_t n = x.size();
  Equilibration best;
  if (n < 20) {
    if (n >= 2) {
      best.g = statistical_inefficiency(x).g;
      best.n_eff = static_cast<double>(n) / best.g;
    }
    return best;
  }
  const std::size_t step = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_candidates));
  const std::size_t min_tail = std::max<std::size_t>(10, n / 10);
  // Geyer's estimator of every candidate region [c, n) at once, lag by lag: the
  // autocovariance of a region about its own mean mu is
  //   sum_{i=c}^{n-1-k} y_i y_{i+k} - mu (A + B) + (n - c - k) mu^2
  // with A, B sums of y from prefix sums, and the products summed in one backward pass per
  // lag (y = x minus the overall mean, against cancellation). The lags stop when every
  // candidate's initial monotone sequence has. Same rule as statistical_inefficiency.
  struct Candidate {
    std::size_t start = 0, length = 0;
    double mu = 0, c0 = 0, rho_even = 1, sum = 0, previous = inf, g = NAN;
    bool done = false;
  };
  std::vector<Candidate> candidates;
  std::vector<double> suffix_min(n + 1, inf), suffix_max(n + 1, -inf);
  for (std::size_t i = n; i-- > 0;) {
    suffix_min[i] = std::min(suffix_min[i + 1], x[i]);
    suffix_max[i] = std::max(suffix_max[i + 1], x[i]);
  }
  const double overall = mean_of(x);
  std::vector<double> y(n), prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = x[i] - overall;
    prefix[i + 1] = prefix[i] + y[i];
  }
  for (std::size_t c = 0; c + min_tail <= n; c += step) {
    Candidate k;
    k.start = c;
    k.length = n - c;
    k.mu = (prefix[n] - prefix[c]) / static_cast<double>(k.length);
    if (suffix_min[c] == suffix_max[c]) {  // constant: one independent value
      k.g = static_cast<double>(k.length);
      k.done = true;
    }
    candidates.push_back(k);
  }
  const auto finish = [](Candidate& k) {
    k.g = std::max(1.0, -1 + 2 * k.sum);
    k.done = true;
  };
  std::vector<std::size_t> active;
  for (std::size_t lag = 0;; ++lag) {
    active.clear();
    for (std::size_t j = 0; j < candidates.size(); ++j)
      if (!candidates[j].done) active.push_back(j);
    if (active.empty()) break;
    // Products y_i y_{i+lag} summed from the top down to each active candidate's start.
    std::vector<double> products(active.size());
    double running = 0;
    std::size_t hi = n - lag;
    for (std::size_t a = active.size(); a-- > 0;) {
      const std::size_t lo = candidates[active[a]].start;
      for (std::size_t i = lo; i < hi; ++i) running += y[i] * y[i + lag];
      products[a] = running;
      hi = lo;
    }
    for (std::size_t a = 0; a < active.size(); ++a) {
      Candidate& k = candidates[active[a]];
      const std::size_t terms = k.length - lag;
      const double sum_lo = prefix[n - lag] - prefix[k.start], sum_hi = prefix[n] - prefix[k.start + lag];
      const double gamma = products[a] - k.mu * (sum_lo + sum_hi) + static_cast<double>(terms) * k.mu * k.mu;
      if (lag == 0) {
        k.c0 = gamma;
        if (lag + 1 >= k.length) finish(k);
        continue;
      }
      const double rho = gamma / k.c0;
      if (lag % 2 == 0) {
        if (lag + 1 >= k.length) {
          finish(k);
          continue;
        }
        k.rho_even = rho;
        continue;
      }
      double pair = k.rho_even + rho;
      if (!(pair > 0)) {  // initial positive sequence
        finish(k);
        continue;
      }
      pair = std::min(pair, k.previous);  // initial monotone sequence
      k.sum += pair;
      k.previous = pair;
    }
  }
  best.n_eff = -1;
  for (const Candidate& k : candidates) {
    const double n_eff = static_cast<double>(k.length) / k.g;
    if (n_eff > best.n_eff) best = {k.start, k.g, n_eff};
  }
  return best;
}

Thirds_test thirds_test(std::span<const double> x) {
  Thirds_test t;
  const std::size_t n = x.size();
  if (n < 30) return t;
  t.tested = true;
  const std::size_t b[4] = {0, n / 3, 2 * n / 3, n};
  for (int j = 0; j < 3; ++j) t.means[j] = mean_of(x.subspan(b[j], b[j + 1] - b[j]));
  const Residual_spread spread = residual_spread(x, {b[1], b[2]});
  double weighted = 0;
  for (int j = 0; j < 3; ++j) weighted += t.means[j] * static_cast<double>(b[j + 1] - b[j]);
  weighted /= static_cast<double>(n);
  t.chi2 = 0;
  for (int j = 0; j < 3; ++j) {
    const auto nj = static_cast<double>(b[j + 1] - b[j]);
    const double var = spread.g * spread.variance / nj;
    const double d = t.means[j] - weighted;
    t.chi2 += var > 0 ? d * d / var : (d == 0 ? 0 : inf);
  }
  t.sem = std::sqrt(spread.g * spread.variance / static_cast<double>(n / 3));
  // chi2 / 2 is F(2, nu) distributed with the estimated variance: P = (1 + chi2 / nu)^(-nu / 2).
  t.p_value = std::isfinite(t.chi2) ? std::pow(1 + t.chi2 / spread.dof, -spread.dof / 2) : 0;
  return t;
}

namespace {

// Least-squares split of x[a, b): the k maximising the drop of the sum of squares,
// (k - a)(b - k) / (b - a) (mean_left - mean_right)^2, with min_segment values each side.
struct Split {
  std::size_t index = 0;
  double gain = -1;
};
Split best_split(const std::vector<double>& prefix, std::size_t a, std::size_t b, std::size_t min_segment) {
  Split best;
  if (b - a < 2 * min_segment) return best;
  const double total = prefix[b] - prefix[a];
  for (std::size_t k = a + min_segment; k + min_segment <= b; ++k) {
    const auto nl = static_cast<double>(k - a), nr = static_cast<double>(b - k);
    const double left = prefix[k] - prefix[a], d = left / nl - (total - left) / nr;
    const double gain = nl * nr / (nl + nr) * d * d;
    if (gain > best.gain) best = {k, gain};
  }
  return best;
}

// max |CUSUM| of x[a, b) about its own mean.
double max_cusum(std::span<const double> x, std::size_t a, std::size_t b) {
  const double m = mean_of(x.subspan(a, b - a));
  double s = 0, best = 0;
  for (std::size_t i = a; i + 1 < b; ++i) {
    s += x[i] - m;
    best = std::max(best, std::abs(s));
  }
  return best;
}

}  // namespace

std::vector<Change_point> change_points(std::span<const double> x, double alpha, std::size_t max_points,
                                        std::size_t min_segment) {
  const std::size_t n = x.size();
  min_segment = std::max<std::size_t>(min_segment, 10);
  if (n < 2 * min_segment || max_points == 0) return {};
  const double overall = mean_of(x);
  std::vector<double> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + (x[i] - overall);
  // Greedy segmentation: split the segment whose best split lowers the squares most.
  std::vector<std::size_t> splits;
  while (splits.size() < max_points) {
    Split best;
    std::size_t a = 0;
    for (std::size_t i = 0; i <= splits.size(); ++i) {
      const std::size_t b = i < splits.size() ? splits[i] : n;
      const Split s = best_split(prefix, a, b, min_segment);
      if (s.gain > best.gain) best = s;
      a = b;
    }
    if (!(best.gain > 0)) break;
    splits.insert(std::upper_bound(splits.begin(), splits.end(), best.index), best.index);
  }
  // Backward elimination: drop the least significant split until all are significant.
  std::vector<Change_point> found;
  while (!splits.empty()) {
    const Residual_spread spread = residual_spread(x, splits);
    const double sigma = std::sqrt(spread.g * spread.variance);
    found.clear();
    std::size_t weakest = 0;
    for (std::size_t i = 0; i < splits.size(); ++i) {
      const std::size_t a = i == 0 ? 0 : splits[i - 1], b = i + 1 == splits.size() ? n : splits[i + 1];
      Change_point c;
      c.index = splits[i];
      c.mean_before = mean_of(x.subspan(a, splits[i] - a));
      c.mean_after = mean_of(x.subspan(splits[i], b - splits[i]));
      const double cusum = max_cusum(x, a, b);
      if (sigma > 0)
        c.statistic = cusum / (sigma * std::sqrt(static_cast<double>(b - a)));
      else
        c.statistic = c.mean_before == c.mean_after ? 0 : inf;
      c.p_value = studentised_kolmogorov_q(c.statistic, spread.dof);
      found.push_back(c);
      if (!(found[i].p_value <= found[weakest].p_value)) weakest = i;
    }
    // Bonferroni over the splits kept: a segmentation with more splits fits noise better.
    if (found[weakest].p_value < alpha / static_cast<double>(splits.size())) break;
    splits.erase(splits.begin() + static_cast<std::ptrdiff_t>(weakest));
    found.clear();
  }
  return found;
}

double repeat_fraction(std::span<const double> x, double tolerance) {
  if (x.size() < 2) return 0;
  std::size_t repeats = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double scale = std::max({std::abs(x[i]), std::abs(x[i - 1]), 1e-300});
    if (std::abs(x[i] - x[i - 1]) <= tolerance * scale) ++repeats;
  }
  return static_cast<double>(repeats) / static_cast<double>(x.size() - 1);
}

void Cage_tracker::add(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("Cage_tracker: x and y differ in length");
  if (deposits_ == 0) {
    x0_.assign(x.begin(), x.end());
    y0_.assign(y.begin(), y.end());
    deposits_ = 1;
    return;
  }
  if (x.size() != x0_.size())
    throw std::invalid_argument("Cage_tracker: a deposit has " + std::to_string(x.size()) + " disks, the first " +
                                std::to_string(x0_.size()));
  std::size_t escaped = 0;
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = std::hypot(x[i] - x0_[i], y[i] - y0_[i]);
    sum += d;
    escaped += d > cage_;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, x.size()));
  const double fraction = static_cast<double>(escaped) / n;
  max_fraction_ = deposits_ == 1 ? fraction : std::max(max_fraction_, fraction);
  last_mean_ = sum / n;
  ++deposits_;
}

double split_rhat(const std::vector<std::span<const double>>& chains) {
  if (chains.empty()) return NAN;
  std::size_t shortest = chains.front().size();
  for (const auto& c : chains) shortest = std::min(shortest, c.size());
  const std::size_t half = shortest / 2;
  if (half < 2) return NAN;
  std::vector<double> means, variances;
  for (const auto& c : chains) {
    const auto tail = c.last(2 * half);  // the latest values: the most equilibrated
    for (int h = 0; h < 2; ++h) {
      const Mean_sem m = mean_sem(tail.subspan(static_cast<std::size_t>(h) * half, half));
      means.push_back(m.mean);
      variances.push_back(m.sem * m.sem * static_cast<double>(half));
    }
  }
  const auto nh = static_cast<double>(half);
  const double w = mean_of(variances);
  const Mean_sem between = mean_sem(means);
  const double b = nh * between.sem * between.sem * static_cast<double>(means.size());  // n * var(means)
  if (!(w > 0)) return b > 0 ? inf : NAN;
  const double var_plus = (nh - 1) / nh * w + b / nh;
  return std::sqrt(var_plus / w);
}

Heterogeneity replica_heterogeneity(std::span<const double> means, std::span<const double> sems) {
  Heterogeneity h;
  double sw = 0, swm = 0;
  std::vector<std::pair<double, double>> used;  // mean, weight
  for (std::size_t i = 0; i < std::min(means.size(), sems.size()); ++i) {
    if (!std::isfinite(means[i]) || !(sems[i] > 0) || !std::isfinite(sems[i])) continue;
    const double w = 1 / (sems[i] * sems[i]);
    used.emplace_back(means[i], w);
    sw += w;
    swm += w * means[i];
  }
  h.k = used.size();
  if (h.k == 0) return h;
  h.mean = swm / sw;
  if (h.k < 2) return h;
  h.q = 0;
  for (const auto& [m, w] : used) h.q += w * (m - h.mean) * (m - h.mean);
  const double dof = static_cast<double>(h.k - 1);
  h.p_value = boost::math::gamma_q(dof / 2, h.q / 2);
  h.i2 = h.q > 0 ? std::max(0.0, (h.q - dof) / h.q) : 0;
  return h;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::stationary: return "stationary";
    case Verdict::drifting: return "drifting";
    case Verdict::frozen: return "frozen";
  }
  return "?";
}

Series_analysis analyse_series(std::span<const double> x, const Series_options& o) {
  Series_analysis a;
  a.n = x.size();
  a.equilibration = detect_equilibration(x);
  a.region_start = o.region_start.value_or(a.equilibration.t0);
  if (a.region_start + 2 > a.n)
    throw std::invalid_argument("analyse_series: the region from index " + std::to_string(a.region_start) + " of " +
                                std::to_string(a.n) + " values has fewer than 2 values");
  const auto region = x.subspan(a.region_start);
  a.region = summarise_series(region);
  a.thirds = thirds_test(region);
  a.changes = change_points(region, o.alpha);
  for (auto& c : a.changes) c.index += a.region_start;
  a.repeats = repeat_fraction(region, o.repeat_tolerance);
  a.frozen_values = is_constant(region) || a.repeats >= o.frozen_repeats;
  a.drifting = !a.changes.empty() || (a.thirds.tested && a.thirds.p_value < o.alpha);
  a.verdict = a.frozen_values ? Verdict::frozen : a.drifting ? Verdict::drifting : Verdict::stationary;
  return a;
}

Verdict combined_verdict(const Series_analysis& a, const Cage_tracker* positions) {
  if (positions && positions->is_frozen()) return Verdict::frozen;
  return a.verdict;
}

Replica_analysis analyse_replicas(const std::vector<std::span<const double>>& chains,
                                  const std::vector<Series_options>& options,
                                  const std::vector<const Cage_tracker*>& positions) {
  Replica_analysis r;
  if (chains.empty()) return r;
  if (options.size() > 1 && options.size() != chains.size())
    throw std::invalid_argument("analyse_replicas: " + std::to_string(options.size()) + " options for " +
                                std::to_string(chains.size()) + " chains");
  const auto options_of = [&](std::size_t k) {
    return options.empty() ? Series_options{} : options[std::min(k, options.size() - 1)];
  };
  std::vector<std::span<const double>> regions;
  std::vector<double> pooled, means, sems;
  double var_sum = 0, n_eff = 0;
  bool frozen = false, drifting = false;
  for (std::size_t k = 0; k < chains.size(); ++k) {
    r.replicas.push_back(analyse_series(chains[k], options_of(k)));
    const Series_analysis& a = r.replicas.back();
    const auto region = chains[k].subspan(a.region_start);
    regions.push_back(region);
    pooled.insert(pooled.end(), region.begin(), region.end());
    means.push_back(a.region.mean);
    sems.push_back(a.region.sem_corrected);
    n_eff += a.region.n_eff;
    const Verdict v = combined_verdict(a, k < positions.size() ? positions[k] : nullptr);
    frozen = frozen || v == Verdict::frozen;
    drifting = drifting || v == Verdict::drifting;
  }
  const Mean_sem m = mean_sem(pooled);
  r.n = pooled.size();
  r.mean = m.mean;
  r.sem = m.sem;
  r.n_eff = n_eff;
  r.g = static_cast<double>(r.n) / n_eff;
  for (const Series_analysis& a : r.replicas) {
    const double w = static_cast<double>(a.region.n) / static_cast<double>(r.n);
    var_sum += w * w * a.region.sem_corrected * a.region.sem_corrected;
  }
  r.sem_corrected = std::sqrt(var_sum);
  if (chains.size() >= 2) {
    r.sem_between = mean_sem(means).sem;
    r.rhat = split_rhat(regions);
    r.heterogeneity = replica_heterogeneity(means, sems);
    r.replicas_agree = !(r.heterogeneity.p_value < options_of(0).alpha);
    if (!r.replicas_agree) r.sem_corrected = std::max(r.sem_corrected, r.sem_between);
  }
  r.verdict = frozen ? Verdict::frozen : drifting ? Verdict::drifting : Verdict::stationary;
  return r;
}

std::vector<std::string> replica_warnings(const Replica_analysis& a, const std::string& label,
                                          const std::string& quantity, const std::vector<std::span<const double>>& taps,
                                          const std::vector<const Cage_tracker*>& positions) {
  std::vector<std::string> out;
  const bool several = a.replicas.size() > 1;
  for (std::size_t k = 0; k < a.replicas.size(); ++k) {
    const std::string name = several ? label + ", replica " + std::to_string(k) : label;
    const auto w = series_warnings(a.replicas[k], name, quantity, k < taps.size() ? taps[k] : std::span<const double>{},
                                   k < positions.size() ? positions[k] : nullptr);
    out.insert(out.end(), w.begin(), w.end());
  }
  if (several && !a.replicas_agree) {
    std::string list;
    double lo = inf, hi = -inf;
    for (const auto& r : a.replicas) {
      lo = std::min(lo, r.region.mean);
      hi = std::max(hi, r.region.mean);
    }
    const int dec = decimals_for(hi - lo);
    for (std::size_t k = 0; k < a.replicas.size(); ++k) list += (k ? ", " : "") + fixed(a.replicas[k].region.mean, dec);
    out.push_back(label + ": the replicas disagree on " + quantity + " (means " + list +
                  "; Cochran's Q = " + general(a.heterogeneity.q, 3) + " for " + std::to_string(a.replicas.size() - 1) +
                  " degrees of freedom, p = " + general(a.heterogeneity.p_value, 2) +
                  "); the chains sit in different states and the error of the mean comes from their spread");
  }
  return out;
}

Equilibration_check check_equilibration(std::span<const double> history, double min_n_eff) {
  Equilibration_check c;
  if (history.size() < 20) return c;
  const Series_analysis a = analyse_series(history);
  c.t0 = a.equilibration.t0;
  c.n_eff = a.region.n_eff;
  c.verdict = a.verdict;
  c.equilibrated = a.verdict == Verdict::frozen || (a.verdict == Verdict::stationary && a.region.n_eff >= min_n_eff);
  return c;
}

bool is_target_sem_reached(std::span<const double> production, double target, double min_n_eff) {
  if (production.size() < 2) return false;
  const Series_summary s = summarise_series(production);
  return s.sem_corrected <= target && s.n_eff >= min_n_eff;
}

std::int64_t decorrelated_spacing(std::span<const double> values, std::int64_t floor) {
  if (values.size() < 2) return floor;
  const double g = statistical_inefficiency(values).g;
  if (!std::isfinite(g)) return floor;
  return std::max<std::int64_t>(floor, static_cast<std::int64_t>(std::ceil(g)));
}

std::string approximate_position(double tap) {
  if (!std::isfinite(tap)) return "?";
  const double magnitude = std::abs(tap);
  if (magnitude < 100) return fixed(std::round(tap), 0);
  const double unit = std::pow(10.0, std::floor(std::log10(magnitude)) - 1);
  return fixed(std::round(tap / unit) * unit, 0);
}

std::vector<std::string> series_warnings(const Series_analysis& a, const std::string& label,
                                         const std::string& quantity, std::span<const double> taps,
                                         const Cage_tracker* positions) {
  std::vector<std::string> out;
  const auto tap_of = [&](std::size_t i) { return i < taps.size() ? taps[i] : static_cast<double>(i); };
  const std::string where = taps.empty() ? "index" : "tap";
  const std::size_t region_n = a.n - a.region_start;
  if (positions && positions->is_frozen()) {
    out.push_back(label + ": the bed is frozen: over " + std::to_string(positions->deposits()) +
                  " stored deposits at most " + general(100 * positions->max_escaped_fraction(), 2) +
                  "% of the disks moved more than " + general(positions->cage(), 2) +
                  " d from their first positions; every deposit is essentially the same bed, so the chain "
                  "gives one sample, not " +
                  std::to_string(positions->deposits()));
  }
  if (a.frozen_values) {
    out.push_back(label + ": " + quantity + " repeats itself in " + fixed(100 * a.repeats, 0) +
                  "% of consecutive values of the production region; the chain is frozen and its error bar "
                  "means nothing");
  }
  if (!a.frozen_values && !a.changes.empty()) {
    const auto& c = a.changes;
    auto level_change = [&](const Change_point& p) {
      const int dec = decimals_for(std::abs(p.mean_after - p.mean_before));
      return fixed(p.mean_before, dec) + " to " + fixed(p.mean_after, dec) + " at " + where + " ~" +
             approximate_position(tap_of(p.index));
    };
    if (c.size() == 1) {
      out.push_back(label + ": " + quantity + (c[0].mean_after > c[0].mean_before ? " jumps" : " drops") + " from " +
                    level_change(c[0]) + "; the production region is not stationary; results mix two states");
    } else {
      std::string list;
      for (std::size_t i = 0; i < c.size(); ++i) list += (i ? ", " : "") + level_change(c[i]);
      out.push_back(label + ": " + quantity + " changes level " + std::to_string(c.size()) +
                    " times in the production region (" + list +
                    "); the production region is not stationary; results mix several states");
    }
  } else if (!a.frozen_values && a.drifting) {
    const int dec = decimals_for(std::abs(a.thirds.means[2] - a.thirds.means[0]));
    out.push_back(label + ": " + quantity + " drifts across the production region (means of its thirds " +
                  fixed(a.thirds.means[0], dec) + ", " + fixed(a.thirds.means[1], dec) + ", " +
                  fixed(a.thirds.means[2], dec) + ", each +- " + general(a.thirds.sem, 2) +
                  "); the production region is not stationary");
  }
  if (!a.frozen_values && !a.drifting && !(positions && positions->is_frozen()) && a.region.n_eff < 10 &&
      region_n >= 2) {
    out.push_back(label + ": " + quantity + " has only " + general(a.region.n_eff, 2) +
                  " effective samples in the production region (g = " + general(a.region.g, 3) + " over " +
                  std::to_string(region_n) + " values); its corrected error is itself uncertain");
  }
  return out;
}

}  // namespace silo::analysis
