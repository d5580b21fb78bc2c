#pragma once
// The validated description of a simulation: what the scene file says, in SI
// units, after defaults. Built by io/scene_parser (from TOML) or directly in
// code (tests, verification cases, calibration). Nothing here runs.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/contact/types.hpp"

namespace fiberdem {

// Bad user input (a scene, an override, a data file): the message names the
// file, line, key, value and broken rule where they exist. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One broken rule of Scene::validate(): the key path as written in scene files
// ("fibers[2].radius", "walls[0].motion[1].duration"), the value as the scene
// holds it (empty when the key is not one value) and the rule
// ("must be > 0 (m)"). The TOML layer adds file:line (io/scene_parser.cpp).
struct SceneIssue {
  std::string key;
  std::string value;
  std::string rule;
  std::string text() const { return key + (value.empty() ? "" : " = " + value) + ": " + rule; }
};

struct Material {
  std::string name;
  double density = 1157.5;           // kg/m^3
  double youngs = 6.35e6;            // E_c, contact modulus (Pa)
  double bond_youngs = 6.35e6;       // E_b, bond modulus (Pa); defaults to youngs in files
  double poisson = 0.3;              // nu (also nu_b of the bonds)
  double bond_damping = 0.0;         // beta_b, Eqs. 7-10
  double contact_damping = 0.0;      // beta_c, Eqs. 27-28
  // Damping that does not depend on N_n (issue 17, docs/model.md "Damping
  // and the mesh"). 0: the paper's, Eqs. 7-10 and 27 with the element's own
  // length and mass (so a fiber's decay and restitution change with N_n).
  // > 0 (m): the damping the paper's formulas give at element length
  // damping_length, carried to any element length as a Kelvin-Voigt bond
  // (c = tau k) and, in contacts, the mass of damping_length of fiber for
  // point laws and of the contact length for line laws.
  double damping_length = 0.0;
  // kappa_s of the bond's shear spring: K_t = kappa_s G_b A / l_b. 1: the
  // paper's Eq. 4 (the whole section, A = pi r^2). A Timoshenko beam of round
  // section has kappa_s = 6 (1 + nu) / (7 + 6 nu) (Cowper; 0.886 at nu 0.3);
  // docs/model.md "The shear area".
  double shear_coefficient = 1.0;
};

// How a node's rotational inertia is chosen (docs/model.md).
enum class NodeInertia : std::uint8_t { rod, sphere };

struct FixedNode {
  int fiber = 0;
  int node = 0;
  bool translation = true;
  bool rotation = true;
};

struct NodeLoad {
  int fiber = 0;
  int node = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N, dead load (global frame)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // N m
  double ramp_time = 0.0;  // s; linear ramp from 0 to full over this time
};

struct FiberSpec {
  int material = 0;                     // index into Scene::materials
  Eigen::Vector3d start = Eigen::Vector3d::Zero();      // tip (hemisphere pole) at start
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // unit
  double length = 0.06;                 // L, tip to tip (m)
  double radius = 1.2e-3;               // r (m)
  int nodes = 11;                       // N_n
  // Optional explicit node positions (packings); when set, start/direction/
  // length only describe the rest state: rest bond lengths come from length.
  std::vector<Eigen::Vector3d> positions;
  // Initial motion at t = 0 (docs/scene-format.md): rigid-body velocity of
  // the fiber, node velocity v + w x (x_i - x_cm) and node spin w (x_cm the
  // lumped centre of mass), plus optional per-node additions (empty, or one
  // entry per node). Applied once by the Simulation constructor; a resumed
  // run takes its velocities from the checkpoint.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
  std::vector<Eigen::Vector3d> node_velocities;                // m/s, added
  std::vector<Eigen::Vector3d> node_angular_velocities;        // rad/s, added
  bool has_initial_motion() const {
    return !velocity.isZero(0.0) || !angular_velocity.isZero(0.0) || !node_velocities.empty() ||
           !node_angular_velocities.empty();
  }
};

struct StopCriteria {
  double kinetic_energy_below = 0.0;  // J; 0 disables
  double max_force_below = 0.0;       // N, largest unbalanced node force; 0 disables
  double min_time = 0.0;              // s, do not stop before this time
  int check_interval = 1000;          // steps
};

// VTK snapshot encoding (output.vtk_format): inline ASCII, or raw appended
// binary (VTK XML 1.0, UInt64 block headers, little endian).
enum class VtkFormat { ascii, binary };
inline constexpr std::array<std::string_view, 2> vtk_format_names = {"ascii", "binary"};

struct OutputOptions {
  double interval = 0.0;             // s between time-series rows; 0: only the end
  double vtk_interval = 0.0;         // s between VTK snapshots; 0: only the end
  double checkpoint_interval = 0.0;  // s between checkpoints; 0: only the end
  bool vtk = true;
  double force_sample_interval = 0.0;  // s between contact-force samples; 0: none
  double force_sample_phi_min = 0.2;   // sample only inside this solid-fraction window
  double force_sample_phi_max = 0.55;
  VtkFormat vtk_format = VtkFormat::ascii;
  bool vtk_contacts = false;  // contacts_*.vtp: every active contact as a point with its force
  // The output folder when `fiberdem run` is given no --out (relative: to
  // the working directory); empty: out/<scene file stem>.
  std::string dir;
};

// Fiber-fiber contact and the laws shared with walls (paper Section 3).
struct ContactOptions {
  bool fiber_fiber = false;  // search fiber-fiber contacts (incl. self-contact)
  contact::NormalLawParams normal;  // kappa, alpha, geometry-dependent | simplified
  contact::TangentialModel tangential = contact::TangentialModel::mindlin;
  double mu_ff = 1.4;  // fiber-fiber friction
  double mu_fw = 0.6;  // default fiber-wall friction (a wall may override)
  double skin = 0.0;   // Verlet skin (m); 0 = automatic (0.25 r)
  double max_overlap_ratio = 0.5;  // blow-up guard: overlap > ratio * r stops the run
  // A fiber-fiber contact whose point slides over a joint onto the next
  // element of the same fiber keeps its stored tangential force (true), or
  // starts afresh as in the paper (false). docs/contact.md.
  bool history_across_joints = true;
  // Mindlin: scale the stored tangential force by K_t(new)/K_t(old) when the
  // overlap shrinks (true), or keep it as Eq. 25 prints (false, the paper).
  bool tangential_unload_scaling = true;
  // Fiber-fiber contacts on curved elements (issue 17, docs/model.md
  // "Curved elements"): the element's centreline is the arc of constant
  // curvature that its bond's bending rotation gives (Eq. 6), and the contact
  // force goes to the nodes by virtual work (the lever rule of Eqs. 11-14
  // plus a bending couple). false: straight elements (the paper).
  bool curved_elements = false;
  // Curved elements: a contact inside an element also bends the element
  // between its nodes (the clamped-clamped beam's compliance at the contact,
  // in series with the law). Key contact.local_compliance.
  bool local_compliance = true;
  // Nearly parallel fiber pairs from one energy (contact/fiber_line.hpp,
  // issue 16): Eq. 18 at stations blended with the point laws. Off by
  // default until a quick compression runs through with it (2026-12-22: the
  // demo's compression went non-finite at t = 1.365 s with it on).
  bool parallel_line_energy = false;
};

// One segment of a prescribed wall motion along the wall's travel axis.
struct MotionSegment {
  double velocity = 0.0;          // m/s along the travel axis (0 = hold)
  double duration = 0.0;          // s; 0 = no time limit
  std::optional<double> until_position;  // stop when the position passes this (m)
  std::optional<double> until_force;     // stop when the wall's normal force exceeds (N)
};

struct Wall {
  std::string name;
  enum class Kind { plane, cylinder } kind = Kind::plane;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // plane: a point; cylinder: on the axis
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // plane: into the fibers; cylinder: axis
  double radius = 0.0;                                // cylinder inner radius
  double youngs = 3.2e9;
  double poisson = 0.3;
  std::optional<double> friction;  // default ContactOptions::mu_fw
  Eigen::Vector3d travel_axis = Eigen::Vector3d::UnitZ();  // motion direction (+velocity)
  std::vector<MotionSegment> motion;  // planes only; position = point . travel_axis
  // Planes: at the start of a run, place the wall this gap (m) above the
  // highest fiber surface along travel_axis (a piston resting on the bed).
  std::optional<double> start_gap;
  bool cycles_return_to_start = false;  // cycles without `upper`: go back to the start position
};

// Random loose placement of fibers in a vertical cylinder ("rain"), poured
// under gravity: the paper's packing procedure (5 fibers dropped at a time)
// as batches stacked in a column (docs/model.md, "Packing").
struct PackingSpec {
  bool enabled = false;
  int count = 550;
  int batch = 5;
  int material = 0;
  double length = 0.06, radius = 1.2e-3;
  int nodes = 11;
  double column_fraction = 0.05;  // solid fraction of the loose column
  double max_tilt_deg = 90.0;     // max angle of a fiber from the horizontal
  double gap = 0.2e-3;            // min surface gap between placed fibers (m)
  double bottom = 0.0;            // container bottom height (m)
  double container_radius = 0.04; // inner radius (m)
  std::string from;               // a checkpoint to start from (a settled packing)
  bool resample = false;          // from's fibers resampled to `nodes` (model/resample.hpp)
};

struct Scene {
  std::string source;  // file the scene came from (for messages)
  std::vector<Material> materials;
  std::vector<FiberSpec> fibers;
  std::vector<FixedNode> fixed;
  std::vector<NodeLoad> loads;

  double dt = 6e-6;        // s
  double duration = 0.0;   // s; the run ends at this time (or a stop criterion)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  double global_damping = 0.0;  // 1/s, numerical viscous damping -c m v (off by default)
  bool allow_unstable_dt = false;
  NodeInertia node_inertia = NodeInertia::rod;
  StopCriteria stop;
  OutputOptions output;
  ContactOptions contact;
  std::vector<Wall> walls;
  PackingSpec packing;
  int threads = 1;
  bool threads_adaptive = true;  // with threads > 1, run on the faster of 1 and threads (measured)
  std::uint64_t seed = 1;
  std::string quality;  // simulation.quality preset ("" none; model/quality.hpp)
  bool dt_from_quality = false;  // dt came from the preset (for messages)
  bool has_contacts() const { return contact.fiber_fiber || !walls.empty(); }

  // Every rule a scene must satisfy, for scenes read from files and built in
  // code alike (docs/scene-format.md, "Validation"): finite numbers, ranges,
  // indices, step counts and output intervals, sizes against the memory of
  // the machine. Returns the first broken rule, or nothing. Cheap (linear in
  // fibers and nodes); the Simulation constructor runs it.
  std::optional<SceneIssue> validate() const;
  // The state at t = 0 (explicit fibers and placed packings): no two fibers
  // of a scene with fiber-fiber contact overlap by more than
  // kInitialOverlapTolerance times the smaller radius, no fiber crosses a wall
  // (a floor below it, a container around it) by more than that. Run by
  // `fiberdem check` and `fiberdem run` before step 1 (io/scene_parser.cpp).
  std::optional<SceneIssue> check_initial_state() const;
};

// Largest step count of a run and of an output interval (duration / dt,
// interval / dt): far inside int64 (9.2e18), and 1e15 steps are 30 years at
// 1 us per step. Code-built scenes use durations like 1e9 s as "until a stop
// criterion" (3.5e13 steps), which stays allowed.
inline constexpr double kMaxSteps = 1e15;
// Initial overlap allowed between two fibers or a fiber and a wall, as a
// fraction of the (smaller) radius: 5 % of r is the order of a settled
// contact's overlap in the poured beds (docs/scene-format.md).
inline constexpr double kInitialOverlapTolerance = 0.05;
// Upper bounds of counts whose work is not linear (docs/scene-format.md).
inline constexpr std::int64_t kMaxPackingCount = 20000;  // placement is quadratic: 3.7 s for 20000
inline constexpr std::int64_t kMaxCycles = 1000000;       // 3 motion segments each
// Memory estimate of a simulation of this many nodes and bonds (bytes): the
// node and bond state of the engine plus ~200 B per contact candidate pair at
// about 2 pairs per element (what `fiberdem check` prints).
double memory_estimate_bytes(double nodes, double bonds);
// Physical memory of this machine (bytes), the limit of memory_estimate_bytes.
double physical_memory_bytes();

}  // namespace fiberdem
