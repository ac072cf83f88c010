// The enveloping fit on synthetic step and cleat campaigns: the seed's
// motorcycle tandem (table 6.3) recovered from a start elsewhere in the
// domain; another truth the defaults do not know; the seed's finding that a
// car-domain search cannot fit motorcycle data; bad runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <Eigen/Dense>

#include "data/campaign.h"
#include "data/error.h"
#include "fit/enveloping.h"
#include "fit/measurements.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::fit {
namespace {

using model::Idx;
using model::P;

Measurements Campaign(const model::ParamVector& truth, std::uint32_t seed, const std::string& name) {
  synth::Options o;
  o.truth = truth;
  o.seed = seed;
  o.experiments = {"step", "cleat_fixed_axle"};
  return pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, name), {}));
}

double Rms(const pipeline::CampaignFit& r, const std::string& channel) {
  double acc = 0;
  int n = 0;
  for (const ExperimentScore& e : r.experiments)
    for (const ChannelScore& c : e.channels)
      if (c.channel == channel) acc += c.nrmse * c.nrmse, ++n;
  return std::sqrt(acc / n);
}

void ExpectRecovered(const pipeline::CampaignFit& r, const model::ParamVector& truth) {
  ASSERT_TRUE(r.enveloping.fitted);
  EXPECT_FALSE(r.enveloping.at_bound) << r.enveloping.message;
  // Effective-height curves (the steps' axle rise) within 2 % nrmse.
  EXPECT_LT(Rms(r, "rise"), 0.02);
  EXPECT_LT(std::abs(r.value[Idx(P::p_ls)] / truth[Idx(P::p_ls)] - 1), 0.05);
  for (P p : {P::p_ae, P::p_be, P::c_e, P::p_ls}) {
    ASSERT_TRUE(r.identified[Idx(p)]) << model::Spec(p).name;
    EXPECT_LT(std::abs(r.value[Idx(p)] - truth[Idx(p)]), 3 * r.std[Idx(p)])
        << model::Spec(p).name << ": " << r.value[Idx(p)] << " +- " << r.std[Idx(p)] << " truth " << truth[Idx(p)];
  }
}

TEST(Enveloping, RecoversTheSeedsMotorcycleTandem) {
  const model::ParamVector truth = model::DefaultParams();  // table 6.3: 1.8, 1.0, 1.34, 0.74
  const Measurements m = Campaign(truth, 5, "seed");
  pipeline::CampaignOptions o;
  model::ParamVector start = truth;
  start[Idx(P::p_ae)] = 1.0;  // the car values as the start
  start[Idx(P::p_be)] = 1.0;
  start[Idx(P::c_e)] = 1.8;
  start[Idx(P::p_ls)] = 0.8;
  o.static_fit.start = start;
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, o);
  ExpectRecovered(r, truth);
}

TEST(Enveloping, RecoversAnUnseenTandem) {
  model::ParamVector truth = model::DefaultParams();
  truth[Idx(P::p_ae)] = 1.35;
  truth[Idx(P::p_be)] = 0.7;
  truth[Idx(P::c_e)] = 2.1;
  truth[Idx(P::p_ls)] = 0.62;
  const Measurements m = Campaign(truth, 8, "unseen");
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, pipeline::CampaignOptions{});
  ExpectRecovered(r, truth);
}

// The tandem's stds count what the enveloping fit holds at the earlier
// stages' values (two-step estimation: the radial law, the contact
// length). Checked against refits by hand: the tandem refitted with a held
// parameter moved by +-1 std gives dq per std; the variance the held
// parameter adds to a tandem std is the linearised (Gauss-Newton) one,
// which leaves out the curvature of the cam model's misfit: the refits see
// 1.2-1.5 times it for p_ae, p_be, c_e, and exactly it for p_ls (ls = p_ls
// 2a is algebraic in the contact length). So: between half and all of dq^2
// (where dq^2 is at least a tenth of the fit's own variance), within 5 %
// for p_ls against q_a2. Broken (AddHeldUncertainty left out) nothing is
// added. The calibration benchmark (docs/discovery.md) has the tandem's z
// at an rms of 0.86 with it, 1.34 without.
constexpr P kTandemParams[4] = {P::p_ae, P::p_be, P::c_e, P::p_ls};

TEST(Enveloping, TheTandemsStdsCountTheHeldStiffnessAndContactLength) {
  const model::ParamVector truth = model::DefaultParams();
  const Measurements m = Campaign(truth, 5, "held");
  ParameterState base;
  base.value = truth;
  base.std.fill(std::numeric_limits<double>::quiet_NaN());
  base.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams,
                                               std::numeric_limits<double>::quiet_NaN());
  EnvelopingOptions o;
  o.threads = 2;
  const auto tandem = [&](const ParameterState& s) {
    const EnvelopingFit f = FitEnveloping(m, o, s);
    std::array<std::pair<double, double>, 4> q{};
    for (const ParamEstimate& e : f.params)
      for (std::size_t i = 0; i < 4; ++i)
        if (e.param == kTandemParams[i]) q[i] = {e.value, e.std};
    return q;
  };
  const auto alone = tandem(base);
  int checked = 0;
  // Ten times the stds a default campaign gives them (0.03 % and 1.4 %).
  for (const auto& [held, rel] : {std::pair{P::c_z0, 0.0003}, std::pair{P::q_a2, 0.015}}) {
    const std::size_t k = Idx(held);
    const double sd = rel * truth[k];
    ParameterState with = base;
    with.identified[k] = true;
    with.std[k] = sd;
    with.correlation(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) = 1;
    const auto counted = tandem(with);
    ParameterState up = base, down = base;
    up.value[k] += sd;
    down.value[k] -= sd;
    const auto qu = tandem(up), qd = tandem(down);
    for (std::size_t i = 0; i < 4; ++i) {
      const double dq = (qu[i].first - qd[i].first) / 2;
      const double added = counted[i].second * counted[i].second - alone[i].second * alone[i].second;
      std::printf("%-6s held %-5s: refits dq %.4g (dq^2 %.3g), added variance %.3g, own %.3g\n",
                  model::Spec(kTandemParams[i]).name.data(), model::Spec(held).name.data(),
                  dq, dq * dq, added, alone[i].second * alone[i].second);
      EXPECT_GE(added, 0);
      if (dq * dq < 0.1 * alone[i].second * alone[i].second) continue;
      if (kTandemParams[i] == P::p_ls) {
        EXPECT_NEAR(added, dq * dq, 0.05 * dq * dq);
      } else {
        EXPECT_GT(added, 0.5 * dq * dq) << model::Spec(kTandemParams[i]).name;
        EXPECT_LT(added, 1.1 * dq * dq) << model::Spec(kTandemParams[i]).name;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
}

// Seed section 6.3: the car domain (around 1.0, 1.0, 1.8, 0.8) cannot hold
// the motorcycle tandem: the search ends on its edge, with residuals several
// times those of the motorcycle-domain fit.
TEST(Enveloping, CarDomainFailsVisiblyOnMotorcycleData) {
  const Measurements m = Campaign(model::DefaultParams(), 6, "car");
  const pipeline::CampaignFit wide = pipeline::FitCampaign(m, pipeline::CampaignOptions{});
  pipeline::CampaignOptions car;
  car.enveloping.lower = {0.8, 0.8, 1.5, 0.6};
  car.enveloping.upper = {1.2, 1.2, 2.5, 1.0};
  const pipeline::CampaignFit narrow = pipeline::FitCampaign(m, car);
  EXPECT_TRUE(narrow.enveloping.at_bound);
  EXPECT_FALSE(wide.enveloping.at_bound);
  EXPECT_GT(Rms(narrow, "rise"), 3 * Rms(wide, "rise"));
  std::printf("rise nrmse: car domain %.4f, motorcycle domain %.4f\n", Rms(narrow, "rise"), Rms(wide, "rise"));
}

TEST(Enveloping, NonMonotonicTravelIsAnInputError) {
  const auto dir = testing::ScratchDir("bad");
  testing::WriteFile(dir / "campaign.yaml",
                     "tire:\n  name: t\n  nominal_load: 1300 N\nexperiments:\n"
                     "  - id: s\n    type: step\n    height: 10 mm\n    load: 1300 N\n    camber: 0 deg\n"
                     "    data: s.csv\n");
  testing::WriteFile(dir / "s.csv", "x[m],axle_height[mm],fz[N]\n-0.3,290,1300\n-0.2,290,1300\n-0.25,290,1300\n");
  try {
    pipeline::FromCampaign(data::LoadCampaign((dir / "campaign.yaml").string(), {}));
    FAIL();
  } catch (const data::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.csv:4: key 'x': value '-0.250000': the axle travel must increase "
                                         "monotonically (experiment 's')"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mcswift::fit
