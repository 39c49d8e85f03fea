// `silo stats --in SERIES.csv --column NAME`: the statistics of one time series (one row
// per tap or per stored deposit) as one JSON object on stdout (docs/formats.md): n, t0, g,
// n_eff, mean, sem (naive), sem_corrected, verdict ("stationary", "drifting", "frozen"),
// with the tests behind the verdict; each warning is also one line on stderr.
// Options: --tap-column (default "tap" when the file has one) gives t0 and change points
// in taps; --from TAP fixes the production region instead of starting it at t0;
// --select COL=VALUE keeps the rows of one amplitude or chain of a multi-chain file;
// --replica-column COL analyses each chain and combines them (R-hat, agreement of the
// means); --deposits adds the positions test of the stored deposits (a frozen bed).
// Estimators: docs/statistics.md.
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "study/csv_series_stats.h"

namespace silo::app {

namespace {

void run_stats(const study::Csv_series_options& o) {
  const study::Csv_series_stats r = study::csv_series_stats(o);
  for (const auto& w : r.warnings) std::cerr << w << "\n";
  std::cout << r.json << "\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<study::Csv_series_options>();
  app.add_option("--in", o->input, "CSV file: a header row, then one row per tap or stored deposit")->required();
  app.add_option("--column", o->column, "Column to analyse (e.g. phi_bulk)")->required();
  app.add_option("--tap-column", o->tap_column,
                 "Column of tap numbers for t0 and change points (default: 'tap' if present, else the row index)");
  app.add_option("--from", o->from,
                 "Production region: the rows from this tap on (default: from the detected equilibration point t0)");
  app.add_option("--select", o->selections, "Keep only rows with COLUMN=NUMBER (repeatable), e.g. amplitude=1.1");
  app.add_option("--replica-column", o->replica_column,
                 "Column naming the chain of each row (e.g. replica): each chain is analysed, then combined with "
                 "R-hat and a test that the chains agree");
  app.add_option("--deposits", o->deposits,
                 "Stored deposits of the chain, in order: adds the positions test of a frozen bed")
      ->check(CLI::ExistingFile);
  app.add_option("--acf", o->acf_lags, "Also print the autocorrelation function of the region up to this lag");
  app.callback([o] { run_stats(*o); });
}

Command_registration registration{
    "stats", "Equilibration, correlation-corrected error and stationarity of one time series (JSON)", 75, setup};

}  // namespace

}  // namespace silo::app
