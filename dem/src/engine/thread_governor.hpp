#pragma once
// Adaptive thread count for a run (issue "Many-fiber engine", section 4).
//
// The engine's results are bitwise identical for any thread count (fixed
// summation order, tested), so a run may change its thread count between
// any two steps for free. On a shared machine a second thread that the host
// deschedules stalls every barrier of the step: measured on this 2-core
// host with a compile on the other core, the bench bed ran 27x slower on 2
// threads than on 1 (10,260 vs 381 ns per element-step). The governor keeps
// a run on the faster of 1 and N threads:
//   probe:   `probe_steps` steps at 1 thread, then as many at N (each after
//            one untimed step, so a fresh team or cold cache is not counted);
//   exploit: the faster count for an interval long enough that the next
//            probe of the slower one costs at most `budget` of it:
//            interval = max(min_interval, probe_steps * (slow/fast) / budget);
//   then probe again (the host's load changes).
// Pure bookkeeping: the caller times each step and applies threads().
#include <algorithm>
#include <cstdint>

namespace fiberdem {

class ThreadGovernor {
 public:
  struct Options {
    int probe_steps = 10;
    std::int64_t min_interval = 1000;  // steps between probes at least
    double budget = 0.02;              // probe cost of the slower count / interval
  };
  ThreadGovernor(int max_threads, Options o) : max_(std::max(1, max_threads)), o_(o) {
    o_.probe_steps = std::max(1, o_.probe_steps);
    o_.min_interval = std::max<std::int64_t>(1, o_.min_interval);
    begin_probe();
  }
  explicit ThreadGovernor(int max_threads) : ThreadGovernor(max_threads, Options{}) {}

  // Threads for the next step.
  int threads() const { return current_; }

  // The wall time of the step just made with threads().
  void record(double seconds) {
    ++steps_at_[current_ == 1 ? 0 : 1];
    if (max_ == 1) return;
    switch (phase_) {
      case Phase::probe_one:
      case Phase::probe_many: {
        if (warm_) {
          warm_ = false;  // the untimed first step of the probe
          return;
        }
        (phase_ == Phase::probe_one ? t_one_ : t_many_) += seconds;
        if (++counted_ < o_.probe_steps) return;
        counted_ = 0;
        warm_ = true;
        if (phase_ == Phase::probe_one) {
          phase_ = Phase::probe_many;
          current_ = max_;
          return;
        }
        // Both measured: exploit the faster.
        const bool many = t_many_ < t_one_;
        const double fast = std::max(many ? t_many_ : t_one_, 1e-300);
        const double slow = many ? t_one_ : t_many_;
        last_ratio_ = t_one_ / std::max(t_many_, 1e-300);
        current_ = many ? max_ : 1;
        interval_ = std::max<std::int64_t>(
            o_.min_interval,
            static_cast<std::int64_t>(static_cast<double>(o_.probe_steps) * (slow / fast) / o_.budget));
        left_ = interval_;
        phase_ = Phase::exploit;
        ++probes_;
        return;
      }
      case Phase::exploit:
        if (--left_ <= 0) begin_probe();
        return;
    }
  }

  // Completed probes; speed-up N vs 1 thread measured by the last one
  // (t_1 / t_N, 0 before the first); steps made at 1 and at N threads.
  int probes() const { return probes_; }
  double last_speedup() const { return last_ratio_; }
  std::int64_t steps_at_one() const { return steps_at_[0]; }
  std::int64_t steps_at_many() const { return steps_at_[1]; }
  std::int64_t interval() const { return interval_; }
  int max_threads() const { return max_; }

 private:
  enum class Phase { probe_one, probe_many, exploit };
  void begin_probe() {
    phase_ = max_ > 1 ? Phase::probe_one : Phase::exploit;
    current_ = 1;
    t_one_ = t_many_ = 0.0;
    counted_ = 0;
    warm_ = true;
    left_ = 0;
  }
  int max_;
  Options o_;
  Phase phase_ = Phase::probe_one;
  int current_ = 1;
  bool warm_ = true;
  int counted_ = 0;
  double t_one_ = 0.0, t_many_ = 0.0;
  std::int64_t left_ = 0, interval_ = 0;
  int probes_ = 0;
  double last_ratio_ = 0.0;
  std::int64_t steps_at_[2] = {0, 0};
};

}  // namespace fiberdem
