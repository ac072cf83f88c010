// The enveloping fit on synthetic step and cleat campaigns: the seed's
// motorcycle tandem (table 6.3) recovered from a start elsewhere in the
// domain; another truth the defaults do not know; the seed's finding that a
// car-domain search cannot fit motorcycle data; bad runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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
