// Footprint analysis of a full scan (not part of pass/fail): a 4000 x 3000 px
// sheet at 0.1 mm/px with a 169 x 66 mm print (the seed's 2600 N print),
// rendered once, analysed repeatedly on one core. docs/performance.md has the
// figure and the command.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "footprints/footprint.h"
#include "footprints/render.h"

namespace {

using namespace mcswift::footprints;

cv::Mat Scan(int cols, int rows) {
  PrintStyle s;
  s.length_m = 0.169;
  s.width_m = 0.066;
  s.heading_deg = 6;
  s.seed = 2;
  // A margin that makes the sheet at least cols x rows, then the centre crop.
  s.margin_m = std::max(0.5 * cols * s.scale_m_per_px - 0.087, 0.5 * rows * s.scale_m_per_px - 0.033);
  const cv::Mat img = RenderPrint(s).image;
  return img(cv::Rect((img.cols - cols) / 2, (img.rows - rows) / 2, cols, rows)).clone();
}

void BM_AnalyseScan(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat scan = Scan(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  AnalysisOptions o;
  o.scale_m_per_px = 1e-4;
  for (auto _ : state) {
    const Footprint f = AnalysePrint(scan, o);
    benchmark::DoNotOptimize(f.length_m);
  }
  state.counters["Mpx"] = static_cast<double>(scan.total()) * 1e-6;
}
BENCHMARK(BM_AnalyseScan)->Args({4000, 3000})->Args({2000, 1500})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
