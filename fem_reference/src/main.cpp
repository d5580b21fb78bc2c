// fiberdem-fem: deal.II reference solutions for the DEM fiber model.
//   fiberdem-fem cantilever|crossed-cylinders|parallel-cylinders|multi-contact-beam
//                [--prm FILE] [--refine N] [--out DIR] [--verbose]
//   mpirun -np N fiberdem-fem crossed-cylinders [--solver distributed] ...
// MPI is initialised always (a run without mpirun is one rank); only the
// crossed-cylinder distributed solver uses more than one rank, and only rank
// 0 writes files and prints.
// Writes the reference curve (CSV, '#' preamble with every parameter) and
// summary.json into DIR. Exit codes: 0 ok, 1 solver failure, 2 bad input.
#include <deal.II/base/mpi.h>
#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "fiberdem_fem/cantilever.hpp"
#include "fiberdem_fem/crossed_cylinders.hpp"
#include "fiberdem_fem/multi_contact_beam.hpp"
#include "fiberdem_fem/parallel_cylinders.hpp"

namespace {
using namespace fiberdem::fem;

struct Cli {
  std::string prm;
  unsigned refine = 0;
  std::string out = ".";
  bool print_prm = false;
  std::optional<double> angle;
  std::optional<double> span_mm;
  bool verbose = false;
  std::string solver = "auto";  // crossed-cylinders: auto | dense | distributed
};

unsigned n_ranks() { return dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD); }
bool is_root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

// The programs other than the distributed crossed cylinders are serial.
void require_one_rank(const char* program) {
  if (n_ranks() > 1)
    throw ParameterError(std::string(program) + " runs on one MPI rank (got " +
                         std::to_string(n_ranks()) +
                         "); only crossed-cylinders --solver distributed is distributed");
}

void add_common(CLI::App* sub, Cli& cli) {
  sub->add_option("--prm", cli.prm, "Parameter file (defaults: built-in, see --print-prm)")
      ->check(CLI::ExistingFile);
  sub->add_option("--refine", cli.refine, "Mesh refinement level")->check(CLI::Range(0u, 6u));
  sub->add_option("--out", cli.out, "Output directory (created if missing)");
  sub->add_flag("--print-prm", cli.print_prm, "Print the documented default parameters");
}

// --print-prm: prints the program's documented defaults; true when asked.
bool print_defaults(const Cli& cli, std::string (*defaults)()) {
  if (cli.print_prm) std::cout << defaults();
  return cli.print_prm;
}

// The parameters of a run: the --prm file's, or the built-in defaults.
template <class P>
P parameters_of(const Cli& cli, P (*read)(const std::string&)) {
  return cli.prm.empty() ? P{} : read(cli.prm);
}

int run_cantilever_cmd(const Cli& cli) {
  if (print_defaults(cli, default_cantilever_prm)) return 0;
  require_one_rank("cantilever");
  CantileverParameters p = parameters_of(cli, read_cantilever_parameters);
  p.verbose = cli.verbose;
  std::filesystem::create_directories(cli.out);
  const auto r = run_cantilever(p, cli.refine, cli.out);
  // cantilever_refine<N>.csv (3D) or cantilever_2d_refine<N>.csv (plane stress).
  const std::string csv = cli.out + "/" + cantilever_stem(p, cli.refine) + ".csv";
  write_csv(csv, cantilever_table(p, r));
  write_text(cli.out + "/summary.json", cantilever_summary_json(p, r));
  std::cout << "cantilever " << (p.plane_stress() ? "2D plane stress " : "") << "refine "
            << cli.refine << ": " << r.n_cells << " cells, " << r.n_dofs << " DoFs, "
            << r.wall_time_s << " s: " << r.message << "\n";
  for (const auto& pt : r.points)
    std::cout << "  alpha " << pt.alpha << "  y0/L " << pt.y0_over_L << "  shortening/L "
              << pt.shortening_over_L << "\n";
  return r.success ? 0 : 1;
}

int run_crossed_cmd(const Cli& cli) {
  if (is_root() && print_defaults(cli, default_crossed_cylinders_prm)) return 0;
  if (cli.print_prm) return 0;
  CrossedCylindersParameters p = parameters_of(cli, read_crossed_cylinders_parameters);
  p.verbose = cli.verbose;
  if (cli.angle) {
    p.crossing_angle_deg = *cli.angle;
    if (const auto msg = p.validate(); !msg.empty()) throw ParameterError("--angle: " + msg);
  }
  // auto: the distributed solver when started on more than one rank.
  p.distributed = cli.solver == "distributed" || (cli.solver == "auto" && n_ranks() > 1);
  if (!p.distributed) require_one_rank("crossed-cylinders --solver dense");
  if (is_root()) std::filesystem::create_directories(cli.out);
  const auto r = p.distributed ? run_crossed_cylinders_distributed(p, cli.refine)
                               : run_crossed_cylinders(p, cli.refine, cli.out);
  if (!is_root()) return r.success ? 0 : 1;
  const std::string stem = cli.out + "/crossed_cylinders_" + format_double(p.crossing_angle_deg) +
                           "deg_refine" + std::to_string(cli.refine);
  write_csv(stem + ".csv", crossed_cylinders_table(p, r));
  write_text(cli.out + "/summary.json", crossed_cylinders_summary_json(p, r));
  std::cout << "crossed cylinders " << p.crossing_angle_deg << " deg refine " << cli.refine << ": "
            << r.n_cells << " cells, " << r.n_dofs << " DoFs, " << r.wall_time_s
            << " s: " << r.message << "\n";
  for (const auto& pt : r.points)
    std::cout << "  delta " << pt.overlap << " m  F " << pt.force << " N  Hertz "
              << hertz_crossed_cylinders(p.radius, p.youngs_modulus, p.poisson_ratio, pt.overlap)
              << " N  patch area " << pt.patch_area << " m^2\n";
  return r.success ? 0 : 1;
}

int run_parallel_cmd(const Cli& cli) {
  if (print_defaults(cli, default_parallel_cylinders_prm)) return 0;
  require_one_rank("parallel-cylinders");
  const ParallelCylindersParameters p = parameters_of(cli, read_parallel_cylinders_parameters);
  std::filesystem::create_directories(cli.out);
  const auto r = run_parallel_cylinders(p, cli.refine);
  write_csv(cli.out + "/parallel_cylinders_refine" + std::to_string(cli.refine) + ".csv",
            parallel_cylinders_table(p, r));
  write_text(cli.out + "/summary.json", parallel_cylinders_summary_json(p, r));
  std::cout << "parallel cylinders (plane strain) refine " << cli.refine << ": " << r.n_cells
            << " cells, " << r.n_dofs << " DoFs, " << r.n_candidates << " candidates, "
            << r.wall_time_s << " s: " << r.message << "\n";
  for (const auto& pt : r.points)
    std::cout << "  delta " << pt.overlap << " m  F' " << pt.force_per_length << " N/m  half-width "
              << pt.half_width << " m  Hertz "
              << hertz_2d_half_width(p.radius, p.youngs_modulus, p.poisson_ratio,
                                     pt.force_per_length)
              << " m\n";
  return r.success ? 0 : 1;
}
int run_multi_contact_cmd(const Cli& cli) {
  if (print_defaults(cli, default_multi_contact_beam_prm)) return 0;
  require_one_rank("multi-contact-beam");
  MultiContactBeamParameters p = parameters_of(cli, read_multi_contact_beam_parameters);
  if (cli.span_mm) {
    p.span = *cli.span_mm * 1e-3;
    if (const auto msg = p.validate(); !msg.empty()) throw ParameterError("--span: " + msg);
  }
  std::filesystem::create_directories(cli.out);
  const auto r = run_multi_contact_beam(p, cli.refine, cli.out);
  write_csv(cli.out + "/" + multi_contact_beam_stem(p, cli.refine) + ".csv",
            multi_contact_beam_table(p, r));
  write_text(cli.out + "/summary.json", multi_contact_beam_summary_json(p, r));
  std::cout << "multi-contact beam lambda " << p.span * 1e3 << " mm refine " << cli.refine << ": "
            << r.n_cells << " cells, " << r.n_dofs << " DoFs, " << r.n_candidates << " candidates, "
            << r.wall_time_s << " s: " << r.message << "\n";
  const double i = p.second_moment_of_area();
  const double a_rect = (5.0 / 6.0) * p.width() * 2 * p.radius;
  for (const auto& pt : r.points)
    std::cout << "  w " << pt.travel << " m  F " << pt.force << " N  axis " << pt.axis_deflection
              << " m  F/Timoshenko(rect) "
              << pt.force / three_point_bending_force(p.span, p.youngs_modulus, p.poisson_ratio, i,
                                                      a_rect, pt.travel)
              << "  patch " << pt.indenter_half_width << " / " << pt.support_half_width << " m\n";
  return r.success ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  // One thread per rank under mpirun; a run without mpirun keeps deal.II's
  // threads (the dense compliance uses them; DEAL_II_NUM_THREADS limits them).
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  CLI::App app{"fiberdem-fem: deal.II FEM reference curves for fiberdem"};
  app.require_subcommand(1);
  Cli cli;
  auto* cant = app.add_subcommand("cantilever", "Large-deflection cantilever, tip load");
  add_common(cant, cli);
  cant->add_flag("--verbose", cli.verbose,
                 "Newton history on stderr (diagnostics; results unchanged)");
  auto* crossed = app.add_subcommand("crossed-cylinders", "Frictionless crossed-cylinder contact");
  add_common(crossed, cli);
  crossed->add_option("--angle", cli.angle, "Crossing angle [deg], overrides the .prm");
  crossed->add_flag("--verbose", cli.verbose,
                    "Image-weight check (dense) or phase and active-set progress (distributed) on "
                    "stderr (diagnostics; results unchanged)");
  crossed
      ->add_option("--solver", cli.solver,
                   "dense: compliance matrix + LCP (one rank); distributed: p4est/Trilinos "
                   "active set (any number of ranks); auto: distributed when started on > 1 rank")
      ->check(CLI::IsMember({"auto", "dense", "distributed"}));
  auto* parallel = app.add_subcommand(
      "parallel-cylinders", "Frictionless parallel-cylinder contact, plane strain (Eq. 18)");
  add_common(parallel, cli);
  auto* multi = app.add_subcommand(
      "multi-contact-beam", "Fiber between two support rods and an indenter rod, plane stress");
  add_common(multi, cli);
  multi->add_option("--span", cli.span_mm, "Support span lambda [mm], overrides the .prm");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (cant->parsed()) return run_cantilever_cmd(cli);
    if (multi->parsed()) return run_multi_contact_cmd(cli);
    return parallel->parsed() ? run_parallel_cmd(cli) : run_crossed_cmd(cli);
  } catch (const ParameterError& e) {
    std::cerr << "fiberdem-fem: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fiberdem-fem: error: " << e.what() << "\n";
    return 1;
  }
}
