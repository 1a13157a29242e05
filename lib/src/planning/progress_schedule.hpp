#pragma once
// When a planner records a progress sample (/progress of the result file): every 50 ms for the
// first 2 s, so that a run of half a second still draws how its tree grew, then once a second;
// the on_progress callback (the log line of `dcgplan run`) once a second throughout. Shared by
// every planner behind the Planner interface, so their files sample alike.

namespace dcgplan::planning {

class ProgressSchedule {
 public:
  static constexpr double kDenseUntil = 2.0, kDenseInterval = 0.05, kInterval = 1.0;

  // Whether a sample is due at `now` (seconds since the start); if so, `report` says whether the
  // callback is due as well.
  bool due(double now, bool& report) {
    if (now < next_sample_) return false;
    next_sample_ = now + (now < kDenseUntil ? kDenseInterval : kInterval);
    report = now >= next_report_;
    if (report) next_report_ = now + kInterval;
    return true;
  }

 private:
  double next_sample_ = kDenseInterval, next_report_ = kInterval;
};

}  // namespace dcgplan::planning
