// The evidence for the enveloping fit's global stage (not pass/fail): four
// NLopt algorithms and three evaluation budgets on five synthetic step/cleat
// campaigns with different tandem truths, each followed by the same Ceres
// polish. Success: every tandem parameter within 3 standard deviations of
// its truth and p_ls within 1 %. docs/enveloping.md quotes the table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "data/campaign.h"
#include "fit/enveloping.h"
#include "fit/measurements.h"
#include "synth/synth.h"
#include "pipeline/campaign.h"

using namespace mcswift;
using model::Idx;
using model::P;

int main() {
  const double truths[5][4] = {{1.8, 1.0, 1.34, 0.74}, {1.35, 0.7, 2.1, 0.62}, {2.4, 1.4, 1.2, 0.9},
                               {1.0, 1.0, 1.8, 0.8},  {0.8, 0.5, 2.6, 0.5}};
  std::vector<fit::Measurements> campaigns;
  std::vector<model::ParamVector> truth;
  for (int c = 0; c < 5; ++c) {
    synth::Options o;
    for (int k = 0; k < 4; ++k) o.truth[Idx(std::array<P, 4>{P::p_ae, P::p_be, P::c_e, P::p_ls}[k])] = truths[c][k];
    o.seed = 100 + c;
    o.experiments = {"step", "cleat_fixed_axle"};
    const auto dir = std::filesystem::temp_directory_path() / ("mcswift-envsearch-" + std::to_string(c));
    for (const auto& [rel, content] : synth::MakeCampaign(o)) {
      std::filesystem::create_directories((dir / rel).parent_path());
      std::ofstream(dir / rel, std::ios::binary) << content;
    }
    campaigns.push_back(pipeline::FromCampaign(data::LoadCampaign((dir / "campaign.yaml").string(), {})));
    truth.push_back(o.truth);
    std::filesystem::remove_all(dir);
  }
  std::printf("%-7s %6s | %9s %9s %8s %9s | per campaign: global s, success, global point's worst error\n",
              "search", "budget", "median s", "success", "evals", "global ok");
  std::printf("(none: the polish alone; budget column = start: 0 car values, 1 low corner, 2 high corner)\n");
  // Starts: the car values (0), and for the polish alone also the domain's
  // low and high corners (1, 2), to see whether the global stage earns its time.
  const double starts[3][4] = {{1.0, 1.0, 1.8, 0.8}, {0.5, 0.3, 1.0, 0.3}, {3.0, 2.0, 3.0, 1.2}};
  for (const char* algorithm : {"none", "crs2", "direct", "isres", "esch"})
    for (int budget : {0, 1, 2, 250, 500, 1000, 2000}) {
      const bool none = std::string(algorithm) == "none";
      if (none != (budget < 3)) continue;
      const int start = none ? budget : 0;
      std::vector<double> seconds;
      int ok = 0, evals = 0, global_ok = 0;
      std::string detail;
      for (std::size_t c = 0; c < campaigns.size(); ++c) {
        fit::EnvelopingOptions o;
        o.search.algorithm = algorithm;
        o.search.max_evaluations = budget;
        fit::ParameterState r;
        r.model = model::ExtensionSet::All();
        r.value = model::DefaultParams();
        // Every search starts from the car values, not from a truth.
        r.value[Idx(P::p_ae)] = starts[start][0];
        r.value[Idx(P::p_be)] = starts[start][1];
        r.value[Idx(P::c_e)] = starts[start][2];
        r.value[Idx(P::p_ls)] = starts[start][3];
        r.std.fill(NAN);
        r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, NAN);
        const fit::EnvelopingFit f = fit::FitEnveloping(campaigns[c], o, r);
        fit::Write(f.params, f.correlations, r);
        bool good = std::abs(r.value[Idx(P::p_ls)] / truth[c][Idx(P::p_ls)] - 1) < 0.01;
        for (P p : {P::p_ae, P::p_be, P::c_e, P::p_ls})
          good = good && r.identified[Idx(p)] && std::abs(r.value[Idx(p)] - truth[c][Idx(p)]) < 3 * r.std[Idx(p)];
        ok += good;
        // The global point alone: each parameter within 5 % of its truth.
        double worst = 0;
        for (int k = 0; k < 4; ++k) {
          const P p = std::array<P, 4>{P::p_ae, P::p_be, P::c_e, P::p_ls}[k];
          worst = std::max(worst, std::abs(f.report.global_point[k] / truth[c][Idx(p)] - 1));
        }
        global_ok += worst < 0.05;
        evals += f.report.evaluations;
        seconds.push_back(f.report.seconds);
        char buf[48];
        std::snprintf(buf, sizeof buf, " %.2f%s%.0f%%", f.report.seconds, good ? "+" : "-", 100 * worst);
        detail += buf;
      }
      std::sort(seconds.begin(), seconds.end());
      std::printf("%-7s %6d | %9.3f %6d/%zu %8d %6d/%zu |%s\n", algorithm, budget, seconds[seconds.size() / 2], ok,
                  campaigns.size(), evals / static_cast<int>(campaigns.size()), global_ok, campaigns.size(),
                  detail.c_str());
    }
  return 0;
}
