#include "fiberdem/io/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/contact_engine.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/version.hpp"
#include "io/run_folder.hpp"
#include "model/resample.hpp"

namespace fiberdem {

namespace {

constexpr char kMagic[8] = {'F', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  return fiberdem::fnv1a(std::string_view(p, n));
}

class Out {
 public:
  template <class T>
  void pod(const T& v) {
    buf_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void vec3s(const std::vector<Vec3>& v) {
    pod<std::uint64_t>(v.size());
    for (const auto& x : v) pod(x);
  }
  std::string& str() { return buf_; }

 private:
  std::string buf_;
};

class In {
 public:
  In(const std::string& b, std::string file) : b_(b), file_(std::move(file)) {}
  template <class T>
  T pod() {
    if (pos_ + sizeof(T) > b_.size()) fail("truncated");
    T v;
    std::memcpy(static_cast<void*>(&v), b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  // expect == 0: any count (a packing to resample holds its own).
  std::vector<Vec3> vec3s(std::size_t expect) {
    const auto n = pod<std::uint64_t>();
    if (expect != 0 && n != expect) fail(count_mismatch(n, expect));
    if (n > (b_.size() - pos_) / sizeof(Vec3)) fail("truncated");
    std::vector<Vec3> v(n);
    for (auto& x : v) x = pod<Vec3>();
    return v;
  }
  // The message for a node count that differs from the scene's; a packing
  // made at another N_n is named as such (packing.resample restarts it).
  std::string count_mismatch(std::uint64_t n, std::size_t expect) const {
    std::string m = "holds " + std::to_string(n) + " entries where the scene has " + std::to_string(expect);
    if (fibers_ > 0 && n % fibers_ == 0 && n / fibers_ >= 2 && expect % fibers_ == 0)
      m += " (" + std::to_string(n / fibers_) + " nodes per fiber where the scene has " +
           std::to_string(expect / fibers_) + ": set packing.resample = true to restart it at the scene's N_n)";
    return m;
  }
  void set_fibers(std::size_t f) { fibers_ = f; }
  [[noreturn]] void fail(const std::string& why) const {
    throw CheckpointError(file_ + ": checkpoint refused: " + why);
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t fibers_ = 0;
};

// packing.resample: every fiber's chain from the checkpoint's node count to
// the scene's (model/resample.hpp). x and bonds hold the file's chains on
// entry and the scene's on return; the fibers' lengths must agree.
void resample_fibers(const Simulation& sim, std::vector<Vec3>& x, std::vector<BondState>& bonds,
                     const In& r) {
  const auto& fibers = sim.fibers();
  const std::size_t n_old = x.size() / fibers.size();
  std::vector<Vec3> xn(sim.nodes().size());
  std::vector<BondState> bn(sim.bond_states().size());
  for (std::size_t i = 0; i < fibers.size(); ++i) {
    const FiberRange& fr = fibers[i];
    const std::span<const Vec3> xo(x.data() + i * n_old, n_old);
    const std::span<const BondState> bo(bonds.data() + i * (n_old - 1), n_old - 1);
    // The chain's node-to-node length against the scene's, L - 2 r = (N_n - 1) l_b.
    double chain = 0.0;
    for (std::size_t k = 0; k + 1 < n_old; ++k) chain += (xo[k + 1] - xo[k]).norm();
    const double want = fr.rest_length * (fr.nodes - 1);
    if (!(std::abs(chain - want) <= 0.05 * want))
      r.fail("fiber " + std::to_string(i) + " is " + std::to_string(chain) +
             " m from end node to end node where the scene's fiber is " + std::to_string(want) +
             " m (more than 5 % apart): not the scene's fibers, cannot resample");
    try {
      resample_chain(xo, bo, std::span<Vec3>(xn.data() + fr.first_node, fr.nodes),
                     std::span<BondState>(bn.data() + fr.first_bond, fr.nodes - 1));
    } catch (const std::invalid_argument& e) {
      r.fail("fiber " + std::to_string(i) + ": " + e.what());
    }
  }
  x = std::move(xn);
  bonds = std::move(bn);
}

}  // namespace

void save_checkpoint(const Simulation& sim, const std::filesystem::path& file) {
  Out o;
  const auto& nd = sim.nodes();
  o.pod<double>(sim.time());
  o.pod<std::int64_t>(sim.step_count());
  o.pod<double>(sim.dt());
  o.pod<double>(sim.max_unbalanced_force());
  o.vec3s(nd.x);
  o.vec3s(nd.v);
  o.vec3s(nd.w);
  o.vec3s(nd.f);
  o.vec3s(nd.m);
  o.pod<std::uint64_t>(sim.bond_states().size());
  for (const auto& b : sim.bond_states()) {
    o.pod(b.shear_force);
    o.pod(b.twist_moment);
    o.pod(b.bend_moment);
    o.pod(b.axis);
  }
  // The contact stages' state (ContactEngine::export_state), field by field:
  // no padding bytes in the file.
  const ContactEngine* ce = sim.contacts();
  const ContactState cs = ce ? ce->export_state() : ContactState{};
  // Fiber-fiber histories of active contacts, keyed by element pair.
  o.pod<std::uint64_t>(cs.pairs.size());
  for (const auto& p : cs.pairs) {
    o.pod(p.i);
    o.pod(p.j);
    o.pod(p.history.tangential_force);
    o.pod(p.history.stiffness);
    o.pod<std::uint8_t>(p.sticking ? 1 : 0);
    o.pod<std::uint8_t>(static_cast<std::uint8_t>(p.type));
    o.pod(p.delta);
    o.pod(p.fn);
    o.pod(p.ft);
  }
  // Walls: position, motion state, last normal force, histories.
  o.pod<std::uint64_t>(cs.walls.size());
  // Wall histories follow only when there are walls (as load_checkpoint
  // reads them): a fiber-fiber scene without walls wrote a stray count here
  // and its checkpoints were refused ("trailing data").
  if (!cs.walls.empty()) {
    for (const auto& w : cs.walls) {
      o.pod(w.point);
      o.pod<std::uint64_t>(w.segment);
      o.pod<double>(w.segment_time);
      o.pod<double>(w.normal_force);
      o.pod<double>(w.start_position);
    }
    o.pod<std::uint64_t>(cs.wall_histories.size());
    for (const auto& h : cs.wall_histories) {
      o.pod(h.tangential_force);
      o.pod(h.stiffness);
      o.pod(h.anchor_s);
    }
  }
  std::string payload = std::move(o.str());
  Out head;
  head.str().append(kMagic, sizeof kMagic);
  head.pod<std::int32_t>(checkpoint_format_version);
  head.pod<std::uint64_t>(payload.size());
  head.pod<std::uint64_t>(fnv1a(payload.data(), payload.size()));
  write_file_atomic(file, head.str() + payload);
}

void load_checkpoint(Simulation& sim, const std::filesystem::path& file, RestoreMode mode) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(file.string() + ": cannot open checkpoint");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  const std::size_t head = sizeof kMagic + sizeof(std::int32_t) + 2 * sizeof(std::uint64_t);
  if (all.size() < head || std::memcmp(all.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(file.string() + ": checkpoint refused: not a fiberdem checkpoint");
  std::int32_t version;
  std::uint64_t size, sum;
  std::memcpy(&version, all.data() + 8, 4);
  std::memcpy(&size, all.data() + 12, 8);
  std::memcpy(&sum, all.data() + 20, 8);
  if (version != checkpoint_format_version)
    throw CheckpointError(file.string() + ": checkpoint refused: format version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(checkpoint_format_version));
  if (all.size() - head != size)
    throw CheckpointError(file.string() + ": checkpoint refused: truncated (" +
                          std::to_string(all.size() - head) + " of " + std::to_string(size) + " bytes)");
  const std::string payload = all.substr(head);
  if (fnv1a(payload.data(), payload.size()) != sum)
    throw CheckpointError(file.string() + ": checkpoint refused: checksum mismatch (corrupt file)");

  // Parse everything into temporaries first; commit only when all is valid.
  In r(payload, file.string());
  const bool resample = mode == RestoreMode::resample;
  if (mode != RestoreMode::resume) r.set_fibers(sim.fibers().size());
  const std::size_t nn = resample ? 0 : sim.nodes().size();  // 0: the file's own count
  const double t = r.pod<double>();
  const auto steps = r.pod<std::int64_t>();
  const double dt = r.pod<double>();
  const double fmax = r.pod<double>();
  auto x = r.vec3s(nn);
  auto v = r.vec3s(x.size()), w = r.vec3s(x.size()), f = r.vec3s(x.size()), m = r.vec3s(x.size());
  const auto nb = r.pod<std::uint64_t>();
  const std::size_t nf = sim.fibers().size();
  if (resample) {
    if (nf == 0 || x.size() % nf != 0 || x.size() / nf < 2 || nb + nf != x.size())
      r.fail("holds " + std::to_string(x.size()) + " nodes and " + std::to_string(nb) +
             " bonds: not " + std::to_string(nf) +
             " fibers of one node count, as packing.resample needs (the scene has " +
             std::to_string(nf) + " fibers)");
  } else if (nb != sim.bond_states().size()) {
    r.fail("bond count differs from the scene's");
  }
  if (nb > (payload.size() - r.pos()) / (sizeof(Vec3) * 3 + sizeof(double))) r.fail("truncated");
  std::vector<BondState> bonds(nb);
  for (auto& b : bonds) {
    b.shear_force = r.pod<Vec3>();
    b.twist_moment = r.pod<double>();
    b.bend_moment = r.pod<Vec3>();
    b.axis = r.pod<Vec3>();
  }
  ContactEngine* ce = sim.contacts();
  ContactState cs;
  const auto np = r.pod<std::uint64_t>();
  cs.pairs.resize(np);
  for (auto& p : cs.pairs) {
    p.i = r.pod<std::uint32_t>();
    p.j = r.pod<std::uint32_t>();
    p.history.tangential_force = r.pod<Vec3>();
    p.history.stiffness = r.pod<double>();
    p.active = true;
    p.sticking = r.pod<std::uint8_t>() != 0;
    const auto type = r.pod<std::uint8_t>();
    if (type >= contact::contact_type_count) r.fail("invalid contact type");
    p.type = static_cast<contact::ContactType>(type);
    p.delta = r.pod<double>();
    p.fn = r.pod<double>();
    p.ft = r.pod<double>();
  }
  const auto nw = r.pod<std::uint64_t>();
  cs.walls.resize(nw);
  if (nw > 0) {
    for (auto& ws : cs.walls) {
      ws.point = r.pod<Vec3>();
      ws.segment = r.pod<std::uint64_t>();
      ws.segment_time = r.pod<double>();
      ws.normal_force = r.pod<double>();
      ws.start_position = r.pod<double>();
    }
    const auto nh = r.pod<std::uint64_t>();
    cs.wall_histories.resize(nh);
    for (auto& h : cs.wall_histories) {
      h.tangential_force = r.pod<Vec3>();
      h.stiffness = r.pod<double>();
      h.anchor_s = r.pod<double>();
    }
  }
  if (r.pos() != payload.size()) r.fail("trailing data");
  if (mode == RestoreMode::resume) {
    if (dt != sim.dt()) r.fail("time step " + std::to_string(dt) + " differs from the scene's " + std::to_string(sim.dt()));
    if (nw != (ce ? ce->walls().size() : 0)) r.fail("wall count differs from the scene's");
    if (ce && cs.wall_histories.size() != ce->wall_histories().size()) r.fail("wall contact slots differ");
  }
  if (np > 0 && !ce) r.fail("holds fiber contacts but the scene has no contacts");

  if (resample) {
    resample_fibers(sim, x, bonds, r);
    cs.pairs.clear();  // keyed by the old elements: the new ones start without history
    v.assign(x.size(), Vec3::Zero());
    w.assign(x.size(), Vec3::Zero());
  }
  auto& nd = sim.nodes();
  nd.x = std::move(x);
  nd.v = std::move(v);
  nd.w = std::move(w);
  sim.bond_states() = std::move(bonds);
  if (mode == RestoreMode::resume) {
    nd.f = std::move(f);
    nd.m = std::move(m);
    sim.set_time(t, steps);
    sim.set_last_max_force(fmax);
  } else {
    // A packing starts a new run at rest in the new scene's walls.
    for (auto& q : nd.v) q.setZero();
    for (auto& q : nd.w) q.setZero();
    sim.set_time(0.0, 0);
  }
  if (ce) ce->restore_state(std::move(cs), mode == RestoreMode::resume);
  if (mode != RestoreMode::resume) sim.recompute_forces();
}

}  // namespace fiberdem
