// The contact-patch laws from footprints, end to end: prints rendered here
// (a style synth does not use: 0.1 mm/px, colour and inverted sheets, TIFF
// and PNG, wider grooves) go through a campaign file, the image analysis and
// the Ceres fit; the seed's tables give its contact length; a camber effect
// planted in the prints is found by camber_contact_length.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "data/campaign.h"
#include "fit/contact_fit.h"
#include "fit/measurements.h"
#include "footprints/footprint.h"
#include "footprints/render.h"
#include "model/contact_patch.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::fit {
namespace {

using model::Idx;
using model::P;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const double kRootQuarterPi = std::sqrt(3.14159265358979323846 / 4);

// The default parameters under ext, nothing identified: what the contact
// laws start from.
ParameterState DefaultState(const model::ExtensionSet& ext) {
  ParameterState s;
  s.model = ext;
  s.value = model::DefaultParams();
  s.std.fill(NAN);
  s.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, NAN);
  return s;
}

struct Print {
  double fz, camber_deg, length_m, width_m;
};

// Renders the prints in this file's own style and writes a campaign of
// footprint experiments around them.
std::string WriteCampaign(const std::vector<Print>& prints, const std::string& name, std::uint32_t seed) {
  const auto dir = testing::ScratchDir(name);
  std::ostringstream y;
  y << "tire:\n  name: rendered prints\n  unloaded_radius: 0.299 m\n  width: 0.12 m\n"
       "  nominal_load: 1300 N\nexperiments:\n";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int i = 0;
  for (const Print& p : prints) {
    footprints::PrintStyle s;
    s.length_m = p.length_m;
    s.width_m = p.width_m;
    s.scale_m_per_px = 1e-4;
    s.groove_width_m = 4e-3;
    s.groove_angle_deg = 55;
    s.void_ratio = 0.2 + 0.2 * u(rng);
    s.heading_deg = -15 + 30 * u(rng);
    s.colour = i % 3 == 1;
    s.inverted = i % 3 == 2;
    s.noise = 0.05;
    s.lighting = 0.35;
    s.seed = static_cast<std::uint32_t>(rng());
    const std::string file = "prints/p" + std::to_string(i) + (i % 2 ? ".tif" : ".png");
    std::filesystem::create_directories(dir / "prints");
    if (!cv::imwrite((dir / file).string(), footprints::RenderPrint(s).image))
      throw std::runtime_error("cannot write " + file);
    y << "  - id: p" << i << "\n    type: footprint\n    image: " << file << "\n    load: " << p.fz
      << " N\n    camber: " << p.camber_deg << " deg\n    dpi: 254\n";
    ++i;
  }
  testing::WriteFile(dir / "campaign.yaml", y.str());
  return (dir / "campaign.yaml").string();
}

// Seed tables 3.7 and 3.8 (camber 0 and 10 degrees), as prints of those
// dimensions: the fitted law gives 2a = 104 +- 2 mm at 1300 N.
TEST(ContactLaws, SeedTablesGiveTheSeedsContactLength) {
  const double fz[] = {700, 1300, 2000, 2600};
  const double length[] = {86, 117, 144, 169};
  const double width0[] = {31, 44, 56, 66}, width10[] = {32, 44, 55, 66};
  std::vector<Print> prints;
  for (int i = 0; i < 4; ++i) {
    prints.push_back({fz[i], 0, length[i] * 1e-3, width0[i] * 1e-3});
    prints.push_back({fz[i], 10, length[i] * 1e-3, width10[i] * 1e-3});
  }
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(WriteCampaign(prints, "seed", 1), {}));
  for (const ExperimentData& e : m.experiments) {
    ASSERT_EQ(e.footprint_samples.size(), 1u);
    const footprints::PrintMeasures& f = e.footprint_samples[0].print;
    for (const Print& p : prints)
      if (p.fz == e.footprint_samples[0].fz && std::abs(p.camber_deg * kDeg - e.camber) < 1e-9) {
        EXPECT_NEAR(f.length_m, p.length_m, 0.5e-3) << e.id;
        EXPECT_NEAR(f.width_m, p.width_m, 0.5e-3) << e.id;
      }
  }
  ParameterState r = DefaultState(model::ExtensionSet::Baseline());
  const ContactLawFit f = FitContactLaws(m, ContactOptions{}, r);
  Write(f.params, f.correlations, r);
  const model::TireParams<double> p = model::Unpack(r.value.data());
  const double two_a = 2 * model::ContactHalfLength(p, model::Switches{}, 1300.0, 0.0);
  EXPECT_NEAR(two_a, 0.104, 0.002);
  for (P q : {P::q_a1, P::q_a2, P::q_b1, P::q_b2}) EXPECT_TRUE(r.identified[Idx(q)]);
  for (P q : {P::q_ag1, P::q_ag2}) EXPECT_FALSE(r.identified[Idx(q)]);  // baseline: no camber law
  // The width at 1300 N: 44 mm in both tables -> 2b = 44 sqrt(pi/4) = 39.0 mm.
  EXPECT_NEAR(2 * model::ContactHalfWidth(p, 1300.0), 0.044 * kRootQuarterPi, 1.5e-3);
}

// The done-when: prints of an unseen style with a planted camber effect
// (+20 % at 30 degrees) give back the laws, and only the model with
// camber_contact_length explains them.
TEST(ContactLaws, PlantedCamberEffectIsFound) {
  model::ParamVector truth = model::DefaultParams();
  truth[Idx(P::q_ag1)] = 0.1;
  truth[Idx(P::q_ag2)] = 0.54;
  const model::TireParams<double> t = model::Unpack(truth.data());
  model::Switches on;
  on.camber_contact_length = true;
  std::vector<Print> prints;
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  for (double fz : {700.0, 1300.0, 2000.0, 2600.0})
    for (double c : {0.0, 20.0, 40.0}) {
      // 1 % print-to-print scatter, as repeated paint prints show.
      const double a = model::ContactHalfLength(t, on, fz, c * kDeg) * (1 + 0.01 * g(rng));
      const double b = model::ContactHalfWidth(t, fz) * (1 + 0.01 * g(rng));
      prints.push_back({fz, c, 2 * a / kRootQuarterPi, 2 * b / kRootQuarterPi});
    }
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(WriteCampaign(prints, "camber", 2), {}));
  pipeline::CampaignOptions with;
  with.static_fit.model = model::ExtensionSet::Baseline().With(model::Extension::camber_contact_length);
  const pipeline::CampaignFit full = pipeline::FitCampaign(m, with);
  pipeline::CampaignOptions without;
  without.static_fit.model = model::ExtensionSet::Baseline();
  const pipeline::CampaignFit base = pipeline::FitCampaign(m, without);
  for (P q : {P::q_a1, P::q_a2, P::q_b1, P::q_b2, P::q_ag1, P::q_ag2}) {
    ASSERT_TRUE(full.identified[Idx(q)]) << model::Spec(q).name;
    EXPECT_LT(std::abs(full.value[Idx(q)] - truth[Idx(q)]), 3.5 * full.std[Idx(q)])
        << model::Spec(q).name << ": " << full.value[Idx(q)] << " +- " << full.std[Idx(q)] << " truth "
        << truth[Idx(q)];
  }
  // The camber growth of 2a at 30 degrees within 3 points of the planted 20 %.
  const model::TireParams<double> p = model::Unpack(full.value.data());
  const double growth = model::ContactHalfLength(p, on, 1300.0, 30 * kDeg) /
                            model::ContactHalfLength(p, on, 1300.0, 0.0) - 1;
  EXPECT_NEAR(growth, 0.10 * 30 * kDeg + 0.54 * std::pow(30 * kDeg, 2), 0.03);
  // Without the extension the length residuals are several times larger.
  const auto a_rms = [](const pipeline::CampaignFit& r) {
    double acc = 0;
    int n = 0;
    for (const ExperimentScore& e : r.experiments)
      for (const ChannelScore& c : e.channels)
        if (c.channel == "a") acc += c.rms * c.rms, ++n;
    return std::sqrt(acc / n);
  };
  EXPECT_GT(a_rms(base), 5 * a_rms(full)) << a_rms(base) << " vs " << a_rms(full);
  EXPECT_LT(a_rms(full), 1.5e-3);
}

TEST(ContactLaws, OneLoadHoldsTheLaws) {
  std::vector<Print> prints{{1300, 0, 0.117, 0.044}, {1300, 0, 0.118, 0.044}};
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(WriteCampaign(prints, "one", 3), {}));
  ParameterState r = DefaultState(model::ExtensionSet::All());
  const ContactLawFit f = FitContactLaws(m, ContactOptions{}, r);
  Write(f.params, f.correlations, r);
  for (P q : {P::q_a1, P::q_a2, P::q_b1, P::q_b2, P::q_ag1, P::q_ag2})
    EXPECT_FALSE(r.identified[Idx(q)]) << model::Spec(q).name;
  EXPECT_EQ(r.value[Idx(P::q_a2)], model::Spec(P::q_a2).default_value);
  // Two prints of one condition: a repeatability figure.
  EXPECT_EQ(f.repeatability.conditions, 1);
  EXPECT_EQ(f.repeatability.prints, 2);
  EXPECT_GT(f.repeatability.a, 0.0);
  EXPECT_LT(f.repeatability.a, 1.5e-3);
}

// Pressure maps in a campaign: a CSV grid (kPa) and a 16-bit TIFF (counts of
// 100 Pa); sum(p A) is checked against the rig's load and a mismatch noted.
TEST(ContactLaws, PressureMapsInACampaign) {
  const auto dir = testing::ScratchDir("pmap");
  footprints::PressureStyle ps;
  ps.load_n = 1300;
  ps.length_m = 0.117;
  ps.width_m = 0.044;
  const footprints::RenderedPressure r = footprints::RenderPressure(ps, 0.5);
  std::string csv;
  for (int y = 0; y < r.pressure_pa.rows; ++y) {
    for (int x = 0; x < r.pressure_pa.cols; ++x) csv += (x ? ";" : "") + std::to_string(r.pressure_pa.at<double>(y, x) / 1e3);
    csv += "\n";
  }
  testing::WriteFile(dir / "map.csv", csv);
  cv::Mat counts;
  r.pressure_pa.convertTo(counts, CV_16U, 0.01);
  ASSERT_TRUE(cv::imwrite((dir / "map.tif").string(), counts));
  testing::WriteFile(dir / "campaign.yaml",
                     "tire:\n  name: mat\n  nominal_load: 1300 N\nexperiments:\n"
                     "  - id: csv\n    type: footprint\n    image: map.csv\n    load: 1300 N\n    camber: 0 deg\n"
                     "    pitch: 2.54 mm\n    pressure_scale: 1 kPa\n"
                     "  - id: tif\n    type: footprint\n    image: map.tif\n    load: 1300 N\n    camber: 0 deg\n"
                     "    pitch: 2.54 mm\n    pressure_scale: 100 Pa\n"
                     "  - id: wrong\n    type: footprint\n    image: map.tif\n    load: 1300 N\n    camber: 0 deg\n"
                     "    pitch: 2.54 mm\n    pressure_scale: 200 Pa\n");
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign((dir / "campaign.yaml").string(), {}));
  const ContactLawFit res = FitContactLaws(m, ContactOptions{}, DefaultState(model::ExtensionSet::All()));
  ASSERT_EQ(res.experiments.size(), 3u);
  for (const ExperimentFinding& e : res.experiments) {
    const std::string& id = m.experiments[e.index].id;
    double length = 0, load = 0;
    for (const Estimate& est : e.estimates) {
      if (est.name == "length") length = est.value;
      if (est.name == "pressure_load") load = est.value;
    }
    EXPECT_NEAR(length, r.length_m, ps.pitch_m / 2) << id;
    EXPECT_NEAR(load, id == "wrong" ? 2600 : 1300, id == "wrong" ? 30 : 15) << id;
    EXPECT_EQ(e.note.find("sum(p A)") != std::string::npos, id == "wrong") << id << ": " << e.note;
  }
}

}  // namespace
}  // namespace mcswift::fit
