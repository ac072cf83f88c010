// The mcswift executable end to end, as a user runs it: exit statuses, the
// files it writes (or does not write on bad input), and the issue's
// acceptance run synth -> fit (mcswift and baseline).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>
#include <nlohmann/json.hpp>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "data/mf_reader.h"
#include "data/text.h"
#include "data/tir.h"
#include "model/extensions.h"
#include "footprints/render.h"
#include "test_util.h"

namespace mcswift {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::WriteFile;

struct CliRun {
  int status;
  std::string out, err;
};

CliRun Mcswift(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(MCSWIFT_BIN) + " " + args + " >" + (dir / "stdout").string() +
                          " 2>" + (dir / "stderr").string();
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::stringstream o, e;
  o << std::ifstream(dir / "stdout").rdbuf();
  e << std::ifstream(dir / "stderr").rdbuf();
  r.out = o.str();
  r.err = e.str();
  return r;
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

double FyRms(const nlohmann::json& fit) {
  double acc = 0;
  int n = 0;
  for (const auto& e : fit["experiments"])
    for (const auto& c : e["channels"])
      if (c["channel"] == "fy") acc += c["rms"].get<double>() * c["rms"].get<double>(), ++n;
  return std::sqrt(acc / n);
}

TEST(Cli, SynthThenFitRecoversAndBaselineIsWorse) {
  const fs::path d = ScratchDir("acc");
  ASSERT_EQ(Mcswift("synth --effect cambered_carcass,elliptic_contour --seed 4 --out " +
                        (d / "camp").string(), d).status, 0);
  ASSERT_TRUE(fs::exists(d / "camp" / "truth.json"));
  const CliRun fit = Mcswift("fit " + (d / "camp" / "campaign.yaml").string() +
                              " --model mcswift --out " + (d / "full").string(), d);
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_NE(fit.out.find("c_y"), std::string::npos);
  const CliRun base = Mcswift("fit " + (d / "camp" / "campaign.yaml").string() +
                               " --model baseline --out " + (d / "base").string(), d);
  ASSERT_EQ(base.status, 0) << base.err;
  const nlohmann::json truth = ReadJson(d / "camp" / "truth.json");
  const nlohmann::json full = ReadJson(d / "full" / "fit.json");
  const nlohmann::json bl = ReadJson(d / "base" / "fit.json");
  for (const char* name : {"c_y", "b_s", "c_s"}) {
    const double v = full["parameters"][name]["value"], s = full["parameters"][name]["std"];
    const double t = truth["parameters"][name]["value"];
    EXPECT_LT(std::abs(v / t - 1), std::string(name) == "c_y" ? 0.03 : 0.10) << name;
    EXPECT_LT(std::abs(v - t), 3 * s) << name;
    EXPECT_TRUE(full["parameters"][name]["identified"].get<bool>());
  }
  EXPECT_FALSE(bl["parameters"]["b_s"]["identified"].get<bool>());
  EXPECT_GT(FyRms(bl), 10 * FyRms(full));
  // "mcswift" is every tyre mechanism and no rig artefact.
  EXPECT_EQ(full["model"].size(), model::ExtensionSet::All().Names().size());
  for (const auto& n : full["model"])
    EXPECT_EQ(model::Spec(*model::ExtensionByName(n.get<std::string>())).kind, model::MechanismKind::tyre_mechanism);
  EXPECT_EQ(bl["model"].size(), 0u);
  // The property file carries the fitted contour as fractions of WIDTH.
  std::stringstream tir;
  tir << std::ifstream(d / "full" / "tire.tir").rdbuf();
  EXPECT_NE(tir.str().find("MC_CONTOUR_A"), std::string::npos);
  EXPECT_NE(tir.str().find("[VERTICAL]"), std::string::npos);
}

// A rig artefact planted with --artefact goes to truth.json apart from the
// tyre's mechanisms; fitted, its parameters are in fit.json and never in the
// property file; an unknown name or a value that is not a number is a user
// error that writes nothing.
TEST(Cli, RigArtefactIsPlantedFittedAndKeptOutOfThePropertyFile) {
  const fs::path d = ScratchDir("artefact");
  const std::string camp = (d / "camp").string();
  const CliRun syn = Mcswift("synth --artefact camber_offset=0.01 --effect elliptic_contour,cambered_carcass "
                             "--experiments static_load --seed 6 --out " + camp, d);
  ASSERT_EQ(syn.status, 0) << syn.err;
  const nlohmann::json truth = ReadJson(d / "camp" / "truth.json");
  EXPECT_EQ(truth["artefacts"], nlohmann::json({"camber_offset"}));
  EXPECT_EQ(truth["extensions"], nlohmann::json({"elliptic_contour", "cambered_carcass"}));
  EXPECT_EQ(truth["parameters"]["camber_offset_R"]["value"].get<double>(), 0.01);
  const CliRun fit = Mcswift("fit " + camp + "/campaign.yaml --model elliptic_contour,cambered_carcass,camber_offset "
                             "--out " + (d / "fit").string(), d);
  ASSERT_EQ(fit.status, 0) << fit.err;
  const nlohmann::json j = ReadJson(d / "fit" / "fit.json");
  const double v = j["parameters"]["camber_offset_R"]["value"], s = j["parameters"]["camber_offset_R"]["std"];
  EXPECT_LT(std::abs(v - 0.01), 0.25 * 3.14159265 / 180) << v << " +- " << s;
  std::stringstream tir;
  tir << std::ifstream(d / "fit" / "tire.tir").rdbuf();
  EXPECT_EQ(tir.str().find("CAMBER_OFFSET"), std::string::npos);
  EXPECT_NE(tir.str().find("MC_CONTOUR_A"), std::string::npos);
  for (const std::string bad : {"camber_ofset", "camber_offset=0.7deg", "elliptic_contour"}) {
    const CliRun r = Mcswift("synth --artefact " + bad + " --out " + (d / "bad").string(), d);
    EXPECT_EQ(r.status, 1) << bad;
    EXPECT_NE(r.err.find(bad.substr(0, bad.find('='))), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "bad")) << bad;
  }
}

TEST(Cli, BadInputExitsOneAndWritesNothing) {
  const fs::path d = ScratchDir("bad");
  const CliRun r = Mcswift("fit " + (d / "nope.yaml").string() + " --out " + (d / "out").string(), d);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("nope.yaml: campaign file not found"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));

  WriteFile(d / "c" / "campaign.yaml",
            "tire:\n  name: t\n  nominal_load: 1300 N\nexperiments:\n"
            "  - id: a\n    type: static_load\n    load_case: Z\n    camber: 5 deg\n    data: a.csv\n");
  WriteFile(d / "c" / "a.csv", "fz[N],fy[N],axle_height[mm]\n100,-1,298\n200,nan,297\n300,-3,296\n");
  const CliRun nan = Mcswift("fit " + (d / "c" / "campaign.yaml").string() + " --out " + (d / "o2").string(), d);
  EXPECT_EQ(nan.status, 1);
  EXPECT_NE(nan.err.find("a.csv:3: key 'fy': value 'nan'"), std::string::npos) << nan.err;
  EXPECT_FALSE(fs::exists(d / "o2"));
  const CliRun drop = Mcswift("--drop-bad-rows fit " + (d / "c" / "campaign.yaml").string() +
                               " --out " + (d / "o3").string(), d);
  EXPECT_EQ(drop.status, 0) << drop.err;
  EXPECT_NE(drop.err.find("warning: dropped row"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "o3" / "fit.json"));

  const CliRun model = Mcswift("fit " + (d / "c" / "campaign.yaml").string() +
                                " --model nonsense --out " + (d / "o4").string(), d);
  EXPECT_EQ(model.status, 1);
  EXPECT_NE(model.err.find("unknown model extension 'nonsense'"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "o4"));
}

// Issue 18's output and image cases, each exit 1 with one line and no file
// left behind: an --out that is a file (refused before the fit), a tire.tir
// that is a directory (fit.json is not replaced and no temporary is left),
// and a truncated JPEG footprint (it had been fitted silently, the print
// 26 mm wide instead of 44). Broken (the pre-check or the structure check
// left out) the first fits for seconds and the last exits 0.
TEST(Cli, OutputsAreAllOrNothingAndTruncatedImagesAreRefused) {
  const fs::path d = ScratchDir("outputs");
  WriteFile(d / "c" / "campaign.yaml",
            "tire:\n  name: t\n  nominal_load: 1300 N\nexperiments:\n"
            "  - id: a\n    type: static_load\n    load_case: Z\n    camber: 5 deg\n    data: a.csv\n");
  WriteFile(d / "c" / "a.csv", "fz[N],fy[N],axle_height[mm]\n100,-1,298\n200,-2,297\n300,-3,296\n");
  WriteFile(d / "file", "not a directory");
  const std::string campaign = (d / "c" / "campaign.yaml").string();
  const CliRun file = Mcswift("fit " + campaign + " --out " + (d / "file").string(), d);
  EXPECT_EQ(file.status, 1);
  EXPECT_NE(file.err.find("output directory '" + (d / "file").string() + "': '" + (d / "file").string() +
                          "' exists and is not a directory"),
            std::string::npos)
      << file.err;
  EXPECT_EQ(file.err.find("iterations"), std::string::npos) << file.err;  // no fit ran
  EXPECT_EQ(file.out, "");

  fs::create_directories(d / "o" / "tire.tir");
  WriteFile(d / "o" / "fit.json", "previous");
  const CliRun dir = Mcswift("fit " + campaign + " --out " + (d / "o").string(), d);
  EXPECT_EQ(dir.status, 1);
  EXPECT_NE(dir.err.find("cannot write '" + (d / "o" / "tire.tir").string() + "': it is a directory"),
            std::string::npos)
      << dir.err;
  std::stringstream previous;
  previous << std::ifstream(d / "o" / "fit.json").rdbuf();
  EXPECT_EQ(previous.str(), "previous");
  for (const auto& e : fs::directory_iterator(d / "o"))
    EXPECT_EQ(e.path().filename().string().find(".mcswift-"), std::string::npos) << e.path();
  // A new directory (and its new parent) is published by one rename of a
  // staging sibling: afterwards nothing but the outputs, no staging left.
  ASSERT_EQ(Mcswift("fit " + campaign + " --out " + (d / "new" / "o2/").string(), d).status, 0);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d / "new")) names.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(d / "new" / "o2")) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"o2", "fit.json", "tire.tir"}));

  // A second run into a directory another run is publishing into waits for
  // it (here the test holds the lock), says so, and publishes after.
  {
    const int fd = ::open((d / "o").c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // not inherited by the run
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX), 0);
    fs::remove(d / "o" / "tire.tir");
    const std::string cmd = std::string(MCSWIFT_BIN) + " fit " + campaign + " --out " + (d / "o").string() + " >" +
                            (d / "wait.out").string() + " 2>" + (d / "wait.err").string() + " & echo $! >" +
                            (d / "wait.pid").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::string err;
    for (int i = 0; i < 200 && err.find("waiting") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::stringstream e;
      e << std::ifstream(d / "wait.err").rdbuf();
      err = e.str();
    }
    EXPECT_NE(err.find("mcswift: waiting for another mcswift run that is writing into '" + (d / "o").string() + "'"),
              std::string::npos)
        << err;
    EXPECT_FALSE(fs::exists(d / "o" / "tire.tir"));  // nothing published while it waits
    std::stringstream previous_again;
    previous_again << std::ifstream(d / "o" / "fit.json").rdbuf();
    EXPECT_EQ(previous_again.str(), "previous");
    ::close(fd);  // the lock is released: it publishes
    std::stringstream pid;
    pid << std::ifstream(d / "wait.pid").rdbuf();
    const std::string wait_cmd = "while kill -0 " + data::Trim(pid.str(), " \n") + " 2>/dev/null; do sleep 0.1; done";
    ASSERT_EQ(std::system(wait_cmd.c_str()), 0);
    EXPECT_TRUE(fs::exists(d / "o" / "tire.tir"));
    std::stringstream now;
    now << std::ifstream(d / "o" / "fit.json").rdbuf();
    EXPECT_NE(now.str(), "previous");
  }

  ASSERT_EQ(Mcswift("synth --experiments static_load,footprint --out " + (d / "s").string(), d).status, 0);
  fs::path jpg;
  for (const auto& e : fs::directory_iterator(d / "s" / "footprints"))
    if (e.path().extension() == ".jpg") jpg = e.path();
  ASSERT_FALSE(jpg.empty());
  std::ifstream in(jpg, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  WriteFile(jpg, bytes.substr(0, 20000));
  const CliRun cut = Mcswift("fit " + (d / "s" / "campaign.yaml").string() + " --out " + (d / "so").string(), d);
  EXPECT_EQ(cut.status, 1);
  EXPECT_NE(cut.err.find(jpg.filename().string() + ": truncated JPEG (its data end before the end-of-image marker)"),
            std::string::npos)
      << cut.err;
  EXPECT_FALSE(fs::exists(d / "so"));
}

// A campaign the diagnosis cannot work with: one message, exit 1, no files.
TEST(Cli, DiagnoseRefusesWhatItCannotDiagnose) {
  const fs::path d = ScratchDir("diagnose_bad");
  ASSERT_EQ(Mcswift("synth --experiments rolling_radius --out " + (d / "one").string(), d).status, 0);
  // The common options after the subcommand, as README.md and
  // docs/diagnosis.md write them (refused by the parser before).
  const CliRun one = Mcswift("diagnose " + (d / "one" / "campaign.yaml").string() + " --out " + (d / "o1").string() +
                                 " --threads 2 -v",
                             d);
  EXPECT_EQ(one.status, 1);
  EXPECT_NE(one.err.find("too few experiments for a diagnosis"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("campaign.yaml"), std::string::npos) << one.err;
  EXPECT_FALSE(fs::exists(d / "o1"));
  std::string all;
  for (const char* c : {"z", "r"})
    for (int g : {0, 5, 10, 15, 30, 45}) all += std::string(all.empty() ? "" : ",") + "static_" + c + "_" + std::to_string(g);
  ASSERT_EQ(Mcswift("synth --experiments static_load --holdout " + all + " --out " + (d / "held").string(), d).status, 0);
  const CliRun held = Mcswift("diagnose " + (d / "held" / "campaign.yaml").string() + " --out " + (d / "o2").string(), d);
  EXPECT_EQ(held.status, 1);
  EXPECT_NE(held.err.find("every experiment is held out"), std::string::npos) << held.err;
  EXPECT_FALSE(fs::exists(d / "o2"));
}

TEST(Cli, DemoRunsOnTheEmbeddedCampaign) {
  const fs::path d = ScratchDir("demo");
  const CliRun r = Mcswift("demo --out " + (d / "out").string(), d);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"fit.json", "fit_baseline.json", "tire.tir", "diagnosis.json", "index.html"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  // The demo tyre has both static mechanisms planted: the diagnosis names
  // both (as a pair: neither alone helps) and fits with them; its rig's 2 %
  // loading loop is named as the rig's, apart from the causes.
  const nlohmann::json diag = ReadJson(d / "out" / "diagnosis.json");
  EXPECT_EQ(diag["causes"], nlohmann::json({"elliptic_contour", "cambered_carcass"})) << diag["causes"];
  ASSERT_EQ(diag["artefacts"].size(), 1u) << diag["artefacts"];
  EXPECT_EQ(diag["artefacts"][0]["name"], "hysteresis");
  EXPECT_LT(diag["gain"]["holdout_after"].get<double>(), 0.1 * diag["gain"]["holdout_before"].get<double>());
  EXPECT_NE(r.out.find("Cause 1: elliptic_contour"), std::string::npos) << r.out;
  const nlohmann::json fit = ReadJson(d / "out" / "fit.json");
  EXPECT_TRUE(fit["converged"].get<bool>());
  EXPECT_EQ(fit["model"], nlohmann::json({"elliptic_contour", "cambered_carcass", "hysteresis"}));
  EXPECT_LT(std::abs(fit["parameters"]["c_y"]["value"].get<double>() / 140e3 - 1), 0.03);
  EXPECT_FALSE(fit["misfit"]["far"].get<bool>()) << fit["misfit"];
}

}  // namespace
}  // namespace mcswift

namespace mcswift {
namespace {

TEST(Cli, TirCheckAndMergeAndBaseFile) {
  const fs::path d = ScratchDir("tir");
  const std::string base =
      "[UNITS]\nLENGTH='mm'\nFORCE='newton'\n[DIMENSION]\nUNLOADED_RADIUS=299 $radius\nWIDTH=120\n"
      "[VERTICAL]\nFNOMIN=1300\nVERTICAL_STIFFNESS=150 $N/mm in this file\n[VENDOR]\nX='y'\n";
  WriteFile(d / "base.tir", base);
  WriteFile(d / "bad.tir", "[VERTICAL]\nFNOMIN=-1\n");
  EXPECT_EQ(Mcswift("tir check " + (d / "base.tir").string(), d).status, 0);
  const CliRun bad = Mcswift("tir check " + (d / "bad.tir").string(), d);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("bad.tir:2: key 'FNOMIN': value '-1': must be positive"), std::string::npos);

  // A campaign with a base property file: tire.tir is the base with the
  // identified keys replaced in the file's own units.
  ASSERT_EQ(Mcswift("synth --effect mcswift --seed 9 --out " + (d / "c").string(), d).status, 0);
  std::stringstream y;
  y << std::ifstream(d / "c" / "campaign.yaml").rdbuf();
  std::string yaml = y.str();
  yaml.insert(yaml.find("experiments:"), "  base_property_file: ../base.tir\n");
  WriteFile(d / "c" / "campaign.yaml", yaml);
  // Outside the campaign's folder: refused unless the option says otherwise.
  const CliRun confined = Mcswift("fit " + (d / "c" / "campaign.yaml").string() + " --out " + (d / "o").string(), d);
  EXPECT_EQ(confined.status, 1);
  EXPECT_NE(confined.err.find("value '../base.tir': leads outside the campaign's folder"), std::string::npos)
      << confined.err;
  EXPECT_FALSE(fs::exists(d / "o"));
  const CliRun fit = Mcswift("fit " + (d / "c" / "campaign.yaml").string() + " --out " + (d / "o").string() +
                                 " --allow-outside-paths",
                             d);
  ASSERT_EQ(fit.status, 0) << fit.err;
  std::stringstream t;
  t << std::ifstream(d / "o" / "tire.tir").rdbuf();
  const std::string tir = t.str();
  EXPECT_EQ(tir.rfind("[UNITS]\nLENGTH='mm'\nFORCE='newton'\n[DIMENSION]\nUNLOADED_RADIUS=299 $radius\n", 0), 0u) << tir;
  const auto at = tir.find("VERTICAL_STIFFNESS=");
  ASSERT_NE(at, std::string::npos) << tir;
  // Written in N/mm, as the file is, and the tangent of the fitted radial
  // law at FNOMIN (MODEL.md section 1): about sqrt(163^2 + 4 * 1.5 * 1300)
  // = 185.4 N/mm for the seed's law, exactly that of fit.json's c_z0, c_z1.
  const nlohmann::json fj = nlohmann::json::parse(std::ifstream(d / "o" / "fit.json"));
  const double c_z0 = fj["parameters"]["c_z0"]["value"], c_z1 = fj["parameters"]["c_z1"]["value"];
  EXPECT_NEAR(std::stod(tir.substr(at + 19)), std::sqrt(c_z0 * c_z0 + 4 * c_z1 * 1300) * 1e-3, 1e-9) << tir;
  EXPECT_NEAR(std::stod(tir.substr(at + 19)), 185.4, 2.0) << tir;
  // An independent MF 6.2 reader of this tire.tir computes fit.json's tyre:
  // vertical force within 0.5 %, contact half-length within 1 %, 300-3000 N.
  {
    const data::MfReader reader(data::TirFile::Parse(tir, "tire.tir").SiNumbers());
    const auto q = [&](const char* n) { return fj["parameters"][n]["value"].get<double>(); };
    for (double fz = 300; fz <= 3000; fz += 300) {
      const double rho = 2 * fz / (c_z0 + std::sqrt(c_z0 * c_z0 + 4 * c_z1 * fz));
      EXPECT_NEAR(reader.VerticalForce(rho), fz, 0.005 * fz) << fz;
      const double a = q("q_a1") * fz + q("q_a2") * std::sqrt(fz);
      EXPECT_NEAR(reader.ContactHalfLength(fz), a, 0.01 * a) << fz;
    }
  }
  EXPECT_NE(tir.find("[VENDOR]\nX='y'\n"), std::string::npos);

  // mcswift tir merge with the fit.json gives the same file.
  const CliRun merge = Mcswift("tir merge " + (d / "base.tir").string() + " " + (d / "o" / "fit.json").string() +
                                   " --out " + (d / "merged.tir").string(), d);
  ASSERT_EQ(merge.status, 0) << merge.err;
  std::stringstream m;
  m << std::ifstream(d / "merged.tir").rdbuf();
  const std::string merged = m.str();
  EXPECT_EQ(merged.substr(0, merged.rfind("! mcswift")), tir.substr(0, tir.rfind("! mcswift")));
}

// Drum runs from another simulator (tests/independent/drum_sim.cc, written
// from MODEL.md and the seed without this code: a contact body with
// longitudinal and yaw residual springs, the road's own compliance, MF 6.1
// slip linearised), the seed's 18 runs with 3 N of noise, its base file's
// FREQ_*/DAMP_* 15 % off the truth and its belt masses at the truth (held
// keys: INTERFACES.md fits no mass). Its obstacle's push is set through the
// wheel's centre (obstacle_at_centre=1), as the issue says the hidden
// simulator has it. Issue 17's done-when for another simulator's data:
// every frequency within 5 % and every damping ratio within 25 %, asked
// here of all eight. The fit reads its file's LONGITUDINAL_STIFFNESS and
// YAW_STIFFNESS and its MF 6.1 car-form slip. Measured 2026-12-22, seed 7
// (docs/ring.md): f_xz -1.0 %, f_y -0.7 %, f_gp -1.4 %, f_theta -0.1 %,
// zeta_xz -12.0 %, zeta_y +3.6 %, zeta_gp +3.8 %, zeta_theta +18.1 %.
// Fails with the obstacle's push taken past the contact body (measured on
// these data: zeta_gp x3.7, f_gp +16 %, the wind-up on its bound); before
// the patch's heading sign, the yaw spring and the camber/yaw rotating
// dampers were put right too, zeta_gp was -59 % (docs/ring.md). The stds
// do not cover every error (f_y z -40): not asked.
TEST(Cli, RingFitOnAnIndependentSimulatorsDrumData) {
  const fs::path d = ScratchDir("independent_drum");
  const std::string gen = std::string(MCSWIFT_INDEPENDENT_DRUM) + " --out " + (d / "c").string() +
                          " --seed 7 --set obstacle_at_centre=1 >" + (d / "gen.log").string() + " 2>&1";
  ASSERT_EQ(std::system(gen.c_str()), 0);
  const nlohmann::json truth = ReadJson(d / "c" / "truth.json")["parameters"];
  // The belt's masses are held keys of the base file: at the truth.
  std::stringstream b;
  b << std::ifstream(d / "c" / "base.tir").rdbuf();
  std::string base = b.str();
  for (const auto& [key, name] : {std::pair{"BELT_MASS", "m_b"}, {"BELT_IXX", "I_bx"}, {"BELT_IYY", "I_by"}}) {
    const auto at = base.find(std::string("\n") + key);
    ASSERT_NE(at, std::string::npos) << key;
    const auto end = base.find('\n', at + 1);
    base.replace(at + 1, end - at - 1, std::string(key) + " = " + std::to_string(truth[name]["value"].get<double>()));
  }
  std::ofstream(d / "c" / "base.tir") << base;
  const CliRun fit = Mcswift("--threads 2 fit " + (d / "c" / "campaign.yaml").string() +
                                 " --model mcswift --out " + (d / "o").string(),
                             d);
  ASSERT_EQ(fit.status, 0) << fit.err;
  const nlohmann::json p = ReadJson(d / "o" / "fit.json")["parameters"];
  for (const char* name : {"f_xz", "f_y", "f_gp", "f_theta", "zeta_xz", "zeta_y", "zeta_gp", "zeta_theta"}) {
    const double t = truth[name]["value"].get<double>(), v = p[name]["value"].get<double>();
    std::printf("%-10s truth %8.4f fit %8.4f +- %.4f (%+.1f %%)\n", name, t, v, p[name]["std"].get<double>(),
                100 * (v / t - 1));
  }
  for (const auto& [name, tol] : {std::pair{"f_xz", 0.05}, {"f_y", 0.05}, {"f_gp", 0.05}, {"f_theta", 0.05},
                                  {"zeta_xz", 0.25}, {"zeta_y", 0.25}, {"zeta_gp", 0.25}, {"zeta_theta", 0.25}}) {
    ASSERT_TRUE(p[name]["identified"].get<bool>()) << name;
    EXPECT_NEAR(p[name]["value"].get<double>() / truth[name]["value"].get<double>(), 1.0, tol) << name;
  }
}

// The drum runs' moments (INTERFACES.md: mx, my, mz optional), written by
// `synth --drum-moments` and fitted when present: the hub's My sees the
// wind-up mode that fx carries weakly (only the slip force winds the belt
// up). On seed 10's campaign the forces alone leave zeta_theta -18.8 %
// off (std 10 % of its value, z -2.2; docs/discovery.md); with the moments
// it is -0.2 % (std 1.1 %), and zeta_gp -4.3 % -> +0.1 % (2026-12-22, fourth). Required: with
// the moments zeta_theta and zeta_gp within 5 % and 3 std, and zeta_theta's
// std at least 5 times smaller than without; the fit's experiments score the
// moment channels. Fails with the moments left out of the residuals.
TEST(Cli, DrumMomentsIdentifyTheWindUp) {
  const fs::path d = ScratchDir("drum_moments");
  nlohmann::json fits[2];
  for (int with = 0; with < 2; ++with) {
    const fs::path c = d / (with ? "m" : "f");
    ASSERT_EQ(Mcswift("synth --effect elliptic_contour,cambered_carcass --experiments static_load,drum_cleat "
                      "--seed 10 " +
                          std::string(with ? "--drum-moments " : "") + "--out " + (c / "c").string(),
                      d)
                  .status,
              0);
    const CliRun fit = Mcswift("--threads 2 fit " + (c / "c" / "campaign.yaml").string() +
                                   " --model elliptic_contour,cambered_carcass --out " + (c / "o").string(),
                               d);
    ASSERT_EQ(fit.status, 0) << fit.err;
    fits[with] = ReadJson(c / "o" / "fit.json");
  }
  const nlohmann::json truth = ReadJson(d / "m" / "c" / "truth.json")["parameters"];
  const nlohmann::json& p = fits[1]["parameters"];
  for (const char* name : {"zeta_theta", "zeta_gp"}) {
    const double t = truth[name]["value"].get<double>(), v = p[name]["value"].get<double>(),
                 sd = p[name]["std"].get<double>();
    std::printf("%-10s truth %.5f forces %.5f +- %.5f, with moments %.5f +- %.5f\n", name, t,
                fits[0]["parameters"][name]["value"].get<double>(), fits[0]["parameters"][name]["std"].get<double>(),
                v, sd);
    EXPECT_NEAR(v / t, 1.0, 0.05) << name;
    EXPECT_LT(std::abs(v - t), 3 * sd) << name;
  }
  EXPECT_LT(5 * p["zeta_theta"]["std"].get<double>(), fits[0]["parameters"]["zeta_theta"]["std"].get<double>());
  int scored = 0;
  for (const auto& e : fits[1]["experiments"])
    if (e["type"] == "drum_cleat")
      for (const auto& ch : e["channels"]) scored += ch["channel"] == "my";
  EXPECT_EQ(scored, 18);
}

// A rig mode is not the tyre's loaded mode: each run's loaded modes are
// checked against the model's run of the same record. With synth's 37 Hz
// rig mode in the force channels and the truth's tyre simulated (no
// rig_resonance in the model), every run's note names a 36-38 Hz mode
// "the model's tyre does not have" (issue 17: a hub mode had been reported
// as the tyre's fx_loaded_mode in 17 of 18 runs); without the rig mode,
// no run's note does (Cli.DrumSlipModelAndSimulate's campaign, the same
// command). Fails with the check removed (the mode named as loaded).
TEST(Cli, ARigModeIsNotReportedAsTheTyres) {
  const fs::path d = ScratchDir("rig_mode_modes");
  for (const bool rig : {true, false}) {
    const fs::path c = d / (rig ? "rig" : "clean");
    ASSERT_EQ(Mcswift("synth --experiments static_load,drum_cleat --seed 5 " +
                          std::string(rig ? "--rig-resonance 37 " : "") + "--out " + (c / "c").string(),
                      d)
                  .status,
              0);
    ASSERT_EQ(Mcswift("tir merge " + (c / "c" / "base.tir").string() + " " + (c / "c" / "truth.json").string() +
                          " --out " + (c / "truth.tir").string(),
                      d)
                  .status,
              0);
    const CliRun sim = Mcswift("simulate " + (c / "c" / "campaign.yaml").string() + " --tir " +
                                   (c / "truth.tir").string() + " --model baseline --out " + (c / "sim").string(),
                               d);
    ASSERT_EQ(sim.status, 0) << sim.err;
    const nlohmann::json s = ReadJson(c / "sim" / "simulation.json");
    int runs = 0, named = 0;
    for (const auto& e : s["experiments"]) {
      if (e["type"] != "drum_cleat") continue;
      ++runs;
      const std::string note = e["note"].get<std::string>();
      const auto at = note.find("modes the model's tyre does not have:");
      if (at == std::string::npos) continue;
      const auto hz = note.find(" Hz", at);
      const double f = std::stod(note.substr(note.rfind(' ', hz - 1) + 1));
      named += f > 36 && f < 38;
      EXPECT_TRUE(rig) << e["id"] << ": " << note;
    }
    EXPECT_EQ(runs, 18);
    if (rig) {
      EXPECT_EQ(named, runs);
    }
  }
}

// The done-when: a .tdx campaign fits exactly like the same data as CSV.
// Drum runs and their slip model: a base property file without the Magic
// Formula keys the slip forces need stops the fit (exit 1, the keys named,
// nothing written) unless --linear-slip; `simulate` runs the campaign
// through the model of a property file: with the truth the drum residuals
// are the noise, with linear slip stiffnesses (not the synth's truth) they
// are not.
TEST(Cli, DrumSlipModelAndSimulate) {
  const fs::path d = ScratchDir("drum_cli");
  ASSERT_EQ(Mcswift("synth --experiments static_load,drum_cleat --seed 5 --out " + (d / "c").string(), d).status, 0);
  ASSERT_EQ(Mcswift("tir merge " + (d / "c" / "base.tir").string() + " " + (d / "c" / "truth.json").string() +
                        " --out " + (d / "truth.tir").string(),
                    d).status,
            0);
  const std::string campaign = (d / "c" / "campaign.yaml").string();
  const CliRun sim = Mcswift("simulate " + campaign + " --tir " + (d / "truth.tir").string() + " --model baseline --out " +
                                 (d / "sim").string(),
                             d);
  ASSERT_EQ(sim.status, 0) << sim.err;
  const nlohmann::json s = ReadJson(d / "sim" / "simulation.json");
  const nlohmann::json truth = ReadJson(d / "c" / "truth.json");
  const double fz_noise = truth["noise"]["fz_N"].get<double>();
  int drums = 0;
  for (const auto& e : s["experiments"]) {
    if (e["type"] != "drum_cleat") continue;
    ++drums;
    EXPECT_FALSE(e["fitted"].get<bool>());
    for (const auto& c : e["channels"]) EXPECT_LT(c["rms"].get<double>(), 1.3 * fz_noise) << e["id"] << c["channel"];
    EXPECT_TRUE(fs::exists(d / "sim" / "simulated" / (e["id"].get<std::string>() + "_fy.csv")));
  }
  EXPECT_EQ(drums, 18);
  for (const auto& [name, p] : s["parameters"].items()) EXPECT_FALSE(p["identified"].get<bool>()) << name;
  // Linear slip stiffnesses instead of the synth's Magic Formula: the
  // lateral response at camber is no longer the noise.
  const CliRun lin = Mcswift("--linear-slip simulate " + campaign + " --tir " + (d / "truth.tir").string() +
                                 " --model baseline --out " + (d / "lin").string(),
                             d);
  ASSERT_EQ(lin.status, 0) << lin.err;
  double worst = 0;
  const nlohmann::json linear = ReadJson(d / "lin" / "simulation.json");
  const double fy_noise = truth["noise"]["fy_N"].get<double>();
  for (const auto& e : linear["experiments"])
    if (e["type"] == "drum_cleat")
      for (const auto& c : e["channels"])
        if (c["channel"] == "fy") worst = std::max(worst, c["rms"].get<double>());
  // Above the band the truth's residuals stay in (1.3 noise). With the
  // seed's contact the two slip models differ most at 30 deg and 30 km/h:
  // fy rms 8.4 N against 3 N of noise over 2000 samples (the cleat's
  // high-frequency push is carried by the stuck contact alike in both; the
  // slip law shows as it relaxes).
  EXPECT_GT(worst, 1.6 * fy_noise);

  // A car-form base file (no PCY2): MF 6.1's camber, which the run says.
  std::stringstream b;
  b << std::ifstream(d / "c" / "base.tir").rdbuf();
  std::string base = b.str();
  const auto erase = [&](const char* key) {
    const auto at = base.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    base.erase(at, base.find('\n', at) - at + 1);
  };
  erase("PCY2 ");
  WriteFile(d / "c" / "base.tir", base);
  const CliRun car = Mcswift("simulate " + campaign + " --tir " + (d / "c" / "base.tir").string() + " --out " +
                                 (d / "car").string(),
                             d);
  ASSERT_EQ(car.status, 0) << car.err;
  int drum_runs = 0, say_mf61 = 0;
  const nlohmann::json simulated = ReadJson(d / "car" / "simulation.json");
  for (const auto& e : simulated["experiments"]) {
    if (e["type"] != "drum_cleat") continue;
    ++drum_runs;
    say_mf61 += e["note"].get<std::string>().find("MF 6.1 slip forces") != std::string::npos;
  }
  EXPECT_GT(drum_runs, 0);
  EXPECT_EQ(say_mf61, drum_runs);
  // Without the camber stiffness too, no camber thrust exists.
  erase("PKY6 ");
  WriteFile(d / "c" / "base.tir", base);
  for (const std::string& cmd : {"fit " + campaign + " --out " + (d / "o").string(),
                                "simulate " + campaign + " --tir " + (d / "c" / "base.tir").string() + " --out " +
                                    (d / "o").string()}) {
    const CliRun bad = Mcswift(cmd, d);
    EXPECT_EQ(bad.status, 1) << cmd;
    EXPECT_NE(bad.err.find("base.tir: key '[LATERAL_COEFFICIENTS] PKY6'"),
              std::string::npos)
        << bad.err;
    EXPECT_NE(bad.err.find("--linear-slip"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(d / "o")) << cmd;
  }
  // ... unless asked: simulated with linear slip stiffnesses.
  EXPECT_EQ(Mcswift("--linear-slip simulate " + campaign + " --tir " + (d / "c" / "base.tir").string() + " --out " +
                        (d / "o").string(),
                    d).status,
            0);
}

TEST(Cli, TydexCampaignFitsExactlyLikeCsv) {
  const fs::path d = ScratchDir("tdx");
  for (const char* f : {"csv", "tdx"}) {
    ASSERT_EQ(Mcswift(std::string("synth --effect cambered_carcass --seed 9 --format ") + f +
                          " --out " + (d / f).string(), d).status, 0);
    ASSERT_EQ(Mcswift("fit " + (d / f / "campaign.yaml").string() + " --out " +
                          (d / f / "fit").string(), d).status, 0);
  }
  ASSERT_TRUE(fs::exists(d / "tdx" / "static" / "static_z_15.tdx"));
  const nlohmann::json a = ReadJson(d / "csv" / "fit" / "fit.json");
  const nlohmann::json b = ReadJson(d / "tdx" / "fit" / "fit.json");
  EXPECT_EQ(a["parameters"], b["parameters"]);  // every value and std, bit for bit
  EXPECT_EQ(a["nrmse"], b["nrmse"]);
  EXPECT_EQ(Mcswift("synth --format xlsx --out " + (d / "x").string(), d).status, 1);
}

// Issue 19: a command that reads or writes no image does not load OpenCV's
// image codecs (through GDAL about 120 libraries, most of the start-up
// time); one that does loads them from mcswift's module. The loader's own
// trace (LD_DEBUG=files) says which files each process opened. Fails if
// anything links opencv_imgcodecs into the executable again: the first two
// traces then name it.
TEST(Cli, OnlyCommandsWithImagesLoadTheImageCodecs) {
  const fs::path d = ScratchDir("codecs");
  footprints::PrintStyle s;
  s.seed = 4;
  ASSERT_TRUE(cv::imwrite((d / "print.png").string(), footprints::RenderPrint(s).image));
  const std::string bin = MCSWIFT_BIN;
  const auto run = [&](const std::string& args) {
    const std::string cmd = "LD_DEBUG=files " + bin + " " + args + " >" + (d / "stdout").string() + " 2>" +
                            (d / "stderr").string();
    const int raw = std::system(cmd.c_str());
    CliRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::stringstream e;
    e << std::ifstream(d / "stderr").rdbuf();
    r.err = e.str();
    return r;
  };
  for (const std::string& args : {std::string("--help"), "synth --experiments static_load --out " + (d / "s").string()}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find("file=libyaml-cpp"), std::string::npos) << "no loader trace for " << args;
    EXPECT_EQ(r.err.find("libopencv_imgcodecs"), std::string::npos) << args;
    EXPECT_EQ(r.err.find("libgdal"), std::string::npos) << args;
    EXPECT_EQ(r.err.find("libmcswift_imgcodec"), std::string::npos) << args;
  }
  const CliRun fp = run("footprint " + (d / "print.png").string() + " --scale 0.2mm/px");
  EXPECT_EQ(fp.status, 0) << fp.err.substr(fp.err.size() > 2000 ? fp.err.size() - 2000 : 0);
  EXPECT_NE(fp.err.find("libmcswift_imgcodec.so"), std::string::npos);
  EXPECT_NE(fp.err.find("libopencv_imgcodecs"), std::string::npos);
}

// `mcswift footprint` on good and bad images, and footprint experiments in a
// campaign whose images or scale are wrong: exit 1 naming the file and reason.
TEST(Cli, FootprintCommandAndCampaignErrors) {
  const fs::path d = ScratchDir("fp");
  footprints::PrintStyle s;
  s.seed = 9;
  s.length_m = 0.117;
  s.width_m = 0.044;
  ASSERT_TRUE(cv::imwrite((d / "good.png").string(), footprints::RenderPrint(s).image));
  WriteFile(d / "blank.png", "");
  const CliRun ok = Mcswift("footprint " + (d / "good.png").string() + " --scale 0.1mm/px --json " +
                                (d / "fp.json").string(), d);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("good.png: L 11"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find(" mm  2a 103."), std::string::npos) << ok.out;
  const nlohmann::json j = ReadJson(d / "fp.json");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_NEAR(j[0]["length_mm"].get<double>(), 117.0, 0.5);
  EXPECT_NEAR(j[0]["a_m"].get<double>(), 0.5 * 0.117 * std::sqrt(M_PI / 4), 0.3e-3);
  EXPECT_DOUBLE_EQ(j[0]["scale_mm_per_px"].get<double>(), 0.1);

  const CliRun bad = Mcswift("footprint " + (d / "good.png").string() + " " + (d / "blank.png").string() +
                                 " --dpi 254 --json " + (d / "fp2.json").string(), d);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("blank.png: error: empty image file"), std::string::npos) << bad.out;
  EXPECT_NE(bad.err.find("mcswift: error: " + (d / "blank.png").string() + ": empty image file"), std::string::npos)
      << bad.err;  // on stderr too (issue 18: it printed nothing there)
  const nlohmann::json j2 = ReadJson(d / "fp2.json");
  ASSERT_EQ(j2.size(), 2u);
  EXPECT_TRUE(j2[0].contains("length_mm"));
  EXPECT_EQ(j2[1]["error"], "empty image file");
  EXPECT_EQ(Mcswift("footprint " + (d / "good.png").string(), d).status, 1);  // no scale

  // Images analysed in parallel come out in the command line's order, the
  // same as one at a time (issue 19): good, blank, a second print, blank.
  s.seed = 10;
  s.length_m = 0.09;
  s.width_m = 0.035;
  ASSERT_TRUE(cv::imwrite((d / "small.png").string(), footprints::RenderPrint(s).image));
  const std::string four = (d / "good.png").string() + " " + (d / "blank.png").string() + " " +
                           (d / "small.png").string() + " " + (d / "blank.png").string() + " --scale 0.1mm/px";
  const CliRun one = Mcswift("footprint " + four + " --threads 1", d), two = Mcswift("footprint " + four + " --threads 2", d);
  EXPECT_EQ(two.status, 1);
  EXPECT_EQ(two.out, one.out);
  EXPECT_EQ(two.err, one.err);
  EXPECT_LT(two.out.find("good.png: L 11"), two.out.find("small.png: L 9")) << two.out;

  const std::string head = "tire:\n  name: t\n  nominal_load: 1300 N\nexperiments:\n"
                           "  - id: fp\n    type: footprint\n    image: good.png\n    load: 1300 N\n"
                           "    camber: 0 deg\n";
  fs::create_directories(d / "c");
  fs::copy_file(d / "good.png", d / "c" / "good.png");
  const auto fit_error = [&](const std::string& tail) {
    WriteFile(d / "c" / "campaign.yaml", head + tail);
    const CliRun r = Mcswift("fit " + (d / "c" / "campaign.yaml").string() + " --out " + (d / "o").string(), d);
    EXPECT_EQ(r.status, 1) << tail;
    EXPECT_FALSE(fs::exists(d / "o"));
    return r.err;
  };
  EXPECT_NE(fit_error("").find("campaign.yaml:5: key 'scale': a footprint needs scale, dpi, marker or pitch"),
            std::string::npos);
  EXPECT_NE(fit_error("    scale: 0.01 mm/px\n").find("good.png: 2a ="), std::string::npos);
  EXPECT_NE(fit_error("    scale: 0.1 mm/px\n    dpi: 254\n").find("give one of"), std::string::npos);
  EXPECT_NE(fit_error("    marker: {type: aruco, size: 40 mm}\n").find("only a checkerboard marker"),
            std::string::npos);
  EXPECT_NE(fit_error("    marker: {type: checkerboard, size: 10 mm, corners: 9by6}\n")
                .find("key 'marker.corners': value '9by6'"),
            std::string::npos);
  EXPECT_NE(fit_error("    marker: {type: checkerboard, size: 10 mm, corners: 9x6}\n")
                .find("no 9x6 checkerboard found"),
            std::string::npos);
  WriteFile(d / "c" / "campaign.yaml", head + "    scale: 0.1 mm/px\n");
  const CliRun good = Mcswift("fit " + (d / "c" / "campaign.yaml").string() + " --out " + (d / "o").string(), d);
  EXPECT_EQ(good.status, 0) << good.err;
  const nlohmann::json fit = ReadJson(d / "o" / "fit.json");
  bool seen = false;
  for (const auto& e : fit["experiments"])
    if (e["id"] == "fp") {
      seen = true;
      EXPECT_NEAR(e["estimates"]["length"]["value"].get<double>(), 0.117, 0.5e-3);
    }
  EXPECT_TRUE(seen);
  EXPECT_FALSE(fit["parameters"]["q_a2"]["identified"].get<bool>());  // one load: law held
}

}  // namespace
}  // namespace mcswift

namespace mcswift {
namespace {

// `mcswift tir eval` on a file mcswift did not write: the public MF-Swift 6.2
// car file's contact patch (MODEL.md section 5: 2a = 131.8 mm, 2b = 141.2 mm
// at 4 kN) in its own units (mm, kN), and the tangent stiffness at FNOMIN
// equal to VERTICAL_STIFFNESS; a file without VERTICAL_STIFFNESS is refused
// with its name and the key.
TEST(Cli, TirEvalPrintsWhatAnMfReaderComputes) {
  const fs::path d = ScratchDir("eval");
  WriteFile(d / "car.tir",
            "[UNITS]\nLENGTH='mm'\nFORCE='kN'\n[MODEL]\nFITTYP=62\n[DIMENSION]\nUNLOADED_RADIUS=313.5\nWIDTH=205\n"
            "[VERTICAL]\nFNOMIN=4.0\nVERTICAL_STIFFNESS=0.2096515\nQ_FZ2=15\n[CONTACT_PATCH]\nQ_RA1=0.6715\n"
            "Q_RA2=0.7308\nQ_RB1=1.0588\nQ_RB2=-1.1863\n[DEFLECTION_LOAD_CURVE]\n{pen\tfz}\n0\t0\n10\t2.2\n");
  const CliRun r = Mcswift("tir eval " + (d / "car.tir").string() + " --fz 4000", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Cz [N/mm]"), std::string::npos) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  bool found = false;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string fz, rho, cz, rl, re, two_a, two_b;
    if (!(cells >> fz >> rho >> cz >> rl >> re >> two_a >> two_b) || fz != "4000") continue;
    found = true;
    EXPECT_EQ(cz, "209.65");    // the tangent at FNOMIN is the file's Cz
    EXPECT_EQ(re, "n/a");       // no BREFF/DREFF/FREFF: the reader invents none
    EXPECT_EQ(two_a, "131.8");  // MODEL.md's golden numbers
    EXPECT_EQ(two_b, "141.2");
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_NE(r.out.find("n/a: "), std::string::npos) << r.out;  // says which key is missing
  // The file's own load curve against its MF law (Q_FZ2 = 15): by hand,
  // Q_FZ1 = sqrt((209651.5 * 0.3135 / 4000)^2 - 60) = 14.4910 and at 10 mm
  // Fz = 4000 (14.4910 * 0.031898 + 15 * 0.031898^2) = 1910.0 N against
  // the table's 2200 N.
  EXPECT_NE(r.out.find("law/table"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("      2200.0      1910.0      0.8682"), std::string::npos) << r.out;

  WriteFile(d / "nocz.tir", "[DIMENSION]\nUNLOADED_RADIUS=0.3\n[VERTICAL]\nFNOMIN=4000\n");
  const CliRun bad = Mcswift("tir eval " + (d / "nocz.tir").string(), d);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("nocz.tir"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("VERTICAL_STIFFNESS"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace mcswift
