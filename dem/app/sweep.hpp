#pragma once
// `fiberdem sweep`: run a set of cases (a parameter grid, explicit cases,
// zipped or one-at-a-time lists, times replicates) of one scene as child
// processes of this executable, one directory per case, and write a combined
// table of metrics (DIR/sweep.csv). The file format is docs/sweep.md.
#include <string>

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
int cmd_sweep(const SweepOptions& opt);

}  // namespace fiberdem::app
