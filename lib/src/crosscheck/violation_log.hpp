#pragma once
// Violations as they are found, merged into runs: consecutive samples with the same kind and
// subject make one Violation, told at its worst sample.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "dcgplan/crosscheck/crosscheck.hpp"

namespace dcgplan::crosscheck {

class ViolationLog {
 public:
  ViolationLog(const Eigen::VectorXd& t, std::size_t max_runs_per_kind) : t_(t), max_runs_(max_runs_per_kind) {}

  // A violation at `sample` (-1: of the file, not of a sample) by `excess` beyond its tolerance;
  // `message` is only called when this sample is the worst of its run.
  template <class Message>
  void add(ViolationKind kind, const std::string& subject, long sample, double excess, Message&& message) {
    const int k = static_cast<int>(kind);
    ++counts_[k];
    const double t = sample >= 0 && sample < t_.size() ? t_[sample] : 0.0;
    const auto open = last_run_.find({k, subject});
    if (open != last_run_.end() && sample >= 0) {
      Violation& run = runs_[k][open->second];
      if (sample == run.last_sample || sample == run.last_sample + 1) {
        if (sample != run.last_sample) ++run.samples;
        run.last_sample = sample;
        run.t_last = t;
        if (excess > run.worst_excess) {
          run.worst_excess = excess;
          run.worst_t = t;
          run.message = message();
        }
        return;
      }
    }
    if (runs_[k].size() >= max_runs_) return;
    Violation run;
    run.kind = kind;
    run.subject = subject;
    run.first_sample = run.last_sample = sample;
    run.t_first = run.t_last = run.worst_t = t;
    run.samples = sample >= 0 ? 1 : 0;
    run.worst_excess = excess;
    run.message = message();
    runs_[k].push_back(std::move(run));
    last_run_[{k, subject}] = runs_[k].size() - 1;
  }

  void moveInto(Report& report) {
    for (int k = 0; k < kNumViolationKinds; ++k) {
      report.counts[k] = counts_[k];
      for (Violation& v : runs_[k]) report.violations.push_back(std::move(v));
    }
  }

 private:
  const Eigen::VectorXd& t_;
  std::size_t max_runs_;
  std::vector<Violation> runs_[kNumViolationKinds];
  std::size_t counts_[kNumViolationKinds] = {};
  std::map<std::pair<int, std::string>, std::size_t> last_run_;
};

}  // namespace dcgplan::crosscheck
