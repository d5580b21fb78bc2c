#pragma once
// `fiberdem sweep`: run a set of cases (a parameter grid, explicit cases,
// zipped or one-at-a-time lists, times replicates) of one scene as child
// processes of this executable, one directory per case, and write a combined
// table of metrics (DIR/sweep.csv). The file format is docs/sweep.md.
#include <string>
#include <utility>
#include <vector>

namespace fiberdem::app {

struct SweepOptions {
  std::string file;           // the sweep file (TOML)
  std::string out;            // output folder (default: out/sweeps/<file stem>)
  int jobs = 0;               // cases at a time (0: cores / threads per case)
  bool dry_run = false;       // print the cases and what would be done; write nothing
  bool table_only = false;    // only (re)write DIR/sweep.csv from the case folders
  bool retry_failed = false;  // run failed cases again from the start
};

// Exit code: 0 every case finished with success, 1 some case failed or did
// not run (or the sweep was interrupted), 2 bad sweep file or options.
// Under mpirun (more than one rank) rank 0 does all of that and the other
// ranks run the cases it hands them (docs/sweep.md, "Many hosts: MPI").
int cmd_sweep(const SweepOptions& opt);
// True in a worker rank of `mpirun -np N fiberdem sweep|tradeoff` (N > 1,
// rank > 0): it writes nothing of its own (rank 0 writes the tables).
bool is_sweep_worker();

// The case runs a sweep file defines (pours left out), for tools that read
// the sweep's folders afterwards (fiberdem tradeoff). Validates the file.
struct SweepCase {
  std::string name;       // folder name, e.g. "reference_rep2"
  std::string case_name;  // [[cases]] name ("" for other blocks)
  std::string knob;       // [[cases]] knob ("" if none)
  int replicate = 1;
  std::string dir;    // the case folder
  std::string scene;  // the base scene
  std::vector<std::string> sets;                            // every --set, in order
  std::vector<std::pair<std::string, std::string>> labels;  // the case's own overrides: key, value
};
struct SweepPlan {
  std::string title;
  std::string dir;     // the sweep folder
  std::string piston;  // [metrics] piston
  std::vector<SweepCase> cases;
};
SweepPlan sweep_plan(const std::string& file, const std::string& out);

// A CSV of numbers with a header row (timeseries.csv); a cell that is not a
// number reads as NaN, a row of the wrong width is dropped.
struct TimeSeries {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  int col(const std::string& c) const;  // -1 when absent
};
TimeSeries read_timeseries(const std::string& file);
// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);

}  // namespace fiberdem::app
