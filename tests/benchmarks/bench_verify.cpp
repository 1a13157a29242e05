// dcgplan verify's checker on a long trajectory: 3000 samples of both arms of benchmark 3 moving.
#include <benchmark/benchmark.h>

#include "dcgplan/verify/verify.hpp"
#include "synthetic_result.hpp"

namespace {

void BM_VerifyLongTwoArmTrajectory(benchmark::State& state) {
  const dcgplan::testing::Synthetic s = dcgplan::testing::benchmark3LongSweep();
  for (auto _ : state) {
    const dcgplan::verify::Report report = dcgplan::verify::verifyResult(s.result);
    if (!report.ok()) state.SkipWithError("the trajectory should pass");
    benchmark::DoNotOptimize(report.distance_evaluations);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 3000);
}

}  // namespace

BENCHMARK(BM_VerifyLongTwoArmTrajectory)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
