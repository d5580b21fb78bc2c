#pragma once
// `fiberdem tradeoff`: run a speed-accuracy study (a sweep file whose
// [[cases]] carry a `knob` label, one of them the reference) and tabulate
// each case's cost and its error against the reference (docs/tradeoffs.md).
#include <string>

namespace fiberdem::app {

struct TradeoffOptions {
  std::string file;           // the study file (a sweep file with a [tradeoff] table)
  std::string out;            // output folder (default: out/tradeoff/<file stem>)
  int jobs = 0;               // runs at a time (0: cores / threads per run)
  bool analyze_only = false;  // run nothing; tabulate the runs present
};

// Exit code: 0 every run finished and was tabulated, 1 some run failed or is
// missing, 2 bad study file or options.
int cmd_tradeoff(const TradeoffOptions& opt);

}  // namespace fiberdem::app
