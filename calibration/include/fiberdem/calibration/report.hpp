#pragma once
// Output of the fits: a human-readable summary, result.json, fit.csv (data,
// fit, residual per point), model.csv (dense model curve) and fit.png drawn by
// calibration/scripts/plot_fit.py with Debian's python3 + matplotlib.
#include <ostream>
#include <string>
#include <vector>

#include "fiberdem/calibration/cantilever_decay.hpp"
#include "fiberdem/calibration/damping_fit.hpp"
#include "fiberdem/calibration/kappa_fit.hpp"

namespace fiberdem::calibration {

void print_kappa_result(std::ostream& out, const std::vector<ForceCurve>& curves,
                        const KappaFitOptions& o, const KappaFitResult& r);
void print_damping_result(std::ostream& out, const RestitutionData& d, const DampingFitOptions& o,
                          const DampingFitResult& r);

// Write the files into dir (created if needed). A missing python/matplotlib
// only warns on `warn` and skips the plot. Returns false on I/O failure.
// The result.json object of a fit (the text write_*_outputs writes), for
// the Python module and anyone who wants it without files.
std::string kappa_result_json(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                              const KappaFitResult& r, const std::string& command);
std::string damping_result_json(const RestitutionData& d, const DampingFitOptions& o,
                                const DampingFitResult& r, const std::string& command);

bool write_kappa_outputs(const std::string& dir, const std::vector<ForceCurve>& curves,
                         const KappaFitOptions& o, const KappaFitResult& r,
                         const std::string& command, bool plot, std::ostream& warn,
                         std::string& error);
bool write_damping_outputs(const std::string& dir, const RestitutionData& d,
                           const DampingFitOptions& o, const DampingFitResult& r,
                           const std::string& command, bool plot, std::ostream& warn,
                           std::string& error);

void print_bond_damping_result(std::ostream& out, const DecayData& d,
                               const BondDampingFitOptions& o, const BondDampingFitResult& r);
bool write_bond_damping_outputs(const std::string& dir, const DecayData& d,
                                const BondDampingFitOptions& o, const BondDampingFitResult& r,
                                const std::string& command, bool plot, std::ostream& warn,
                                std::string& error);

}  // namespace fiberdem::calibration
