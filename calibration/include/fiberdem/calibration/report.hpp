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

void print_bond_damping_result(std::ostream& out, const DecayData& d,
                               const BondDampingFitOptions& o, const BondDampingFitResult& r);

// The result.json object of a fit (the text write_fit_files writes), for
// the Python module and anyone who wants it without files.
std::string kappa_result_json(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                              const KappaFitResult& r, const std::string& command);
std::string damping_result_json(const RestitutionData& d, const DampingFitOptions& o,
                                const DampingFitResult& r, const std::string& command);

// What one fit writes into its folder: result.json, fit.csv (data, fit,
// residual per point), model.csv (the dense model curve), and the kind
// (plot_fit.py --kind) and title of fit.png.
struct FitFiles {
  std::string result_json, fit_csv, model_csv;
  std::string plot_kind, plot_title;
};

FitFiles kappa_fit_files(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                         const KappaFitResult& r, const std::string& command);
FitFiles damping_fit_files(const RestitutionData& d, const DampingFitOptions& o,
                           const DampingFitResult& r, const std::string& command);
FitFiles bond_damping_fit_files(const DecayData& d, const BondDampingFitOptions& o,
                                const BondDampingFitResult& r, const std::string& command);

// Writes the files into dir (created if needed), then fit.png when plot. A
// missing python/matplotlib only warns on `warn` and skips the plot. Returns
// false (with the message in error) on I/O failure.
bool write_fit_files(const std::string& dir, const FitFiles& f, bool plot, std::ostream& warn,
                     std::string& error);

}  // namespace fiberdem::calibration
