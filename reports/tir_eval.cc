#include "reports/tir_eval.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "data/mf_reader.h"

namespace mcswift::reports {

namespace {

// One cell: the value scaled and printed, or "n/a" when the reader cannot
// compute it (the reason is listed once under the table).
std::string Cell(const std::function<double()>& f, double scale, int digits, std::vector<std::string>& notes) {
  try {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, f() * scale);
    return buf;
  } catch (const std::exception& e) {
    const std::string why = e.what();
    bool seen = false;
    for (const std::string& n : notes) seen = seen || n == why;
    if (!seen) notes.push_back(why);
    return "n/a";
  }
}

std::string Row(const std::vector<std::string>& cells) {
  std::string s;
  for (const std::string& c : cells) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%12s", c.c_str());
    s += buf;
  }
  return s + "\n";
}

}  // namespace

std::string TirEvalText(const data::TirFile& tir, std::vector<double> loads) {
  const std::map<std::string, double> keys = tir.SiNumbers();
  const auto fittyp = keys.count("FITTYP") ? static_cast<int>(keys.at("FITTYP")) : 62;
  std::ostringstream o;
  o << tir.path() << ": as an MF 6.1/6.2 reader evaluates it (standstill, camber 0, nominal pressure)\n";
  if (fittyp != 61 && fittyp != 62)
    o << "note: FITTYP " << fittyp << " evaluated with the MF 6.1/6.2 formulas (Q_FZ1 derived)\n";
  std::optional<data::MfReader> reader;
  try {
    reader.emplace(keys, fittyp == 61 ? 61 : 62);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(tir.path() + ": cannot be evaluated: " + e.what());
  }
  const data::MfReader& r = *reader;
  const double fz0 = keys.at("FNOMIN");
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "R0 %.2f mm, FNOMIN %.0f N, VERTICAL_STIFFNESS %.2f N/mm, Q_FZ2 %.6g, Q_FZ1 (derived) %.6g\n",
                r.FreeRadius() * 1e3, fz0, keys.at("VERTICAL_STIFFNESS") * 1e-3, r.QFz2(), r.QFz1());
  o << buf;
  if (const std::optional<double> q = r.FileQFz1(); q && std::abs(*q - r.QFz1()) > 1e-6 * std::abs(r.QFz1()))
    o << "warning: the file's Q_FZ1 = " << *q << " disagrees with the derived " << r.QFz1()
      << "; readers that take Q_FZ1 as given compute another tyre\n";
  if (loads.empty())
    for (double k : {0.25, 0.5, 1.0, 1.5, 2.0}) loads.push_back(k * fz0);

  std::vector<std::string> notes;
  o << "\nat the given loads\n"
    << Row({"Fz [N]", "rho [mm]", "Cz [N/mm]", "R_L [mm]", "r_e [mm]", "2a [mm]", "2b [mm]"});
  for (double fz : loads)
    o << Row({Cell([&] { return fz; }, 1, 0, notes), Cell([&] { return r.Deflection(fz); }, 1e3, 3, notes),
              Cell([&] { return r.TangentStiffness(r.Deflection(fz)); }, 1e-3, 2, notes),
              Cell([&] { return r.LoadedRadius(fz); }, 1e3, 2, notes),
              Cell([&] { return r.EffectiveRollingRadius(fz); }, 1e3, 2, notes),
              Cell([&] { return 2 * r.ContactHalfLength(fz); }, 1e3, 1, notes),
              Cell([&] { return 2 * r.ContactHalfWidth(fz); }, 1e3, 1, notes)});

  o << "\nvertical force against deflection\n" << Row({"rho [mm]", "Fz [N]"});
  double rho_max = 0;
  try {
    rho_max = r.Deflection(2 * fz0);
  } catch (const std::exception&) {
    rho_max = 2 * fz0 / keys.at("VERTICAL_STIFFNESS");
  }
  for (int i = 0; i <= 8; ++i) {
    const double rho = rho_max * i / 8;
    o << Row({Cell([&] { return rho; }, 1e3, 2, notes), Cell([&] { return r.VerticalForce(rho); }, 1, 1, notes)});
  }

  // A [DEFLECTION_LOAD_CURVE] is measured data about the tyre: shown
  // against the file's own MF law, never used to change it.
  const std::vector<std::vector<double>> curve = tir.TableRows("DEFLECTION_LOAD_CURVE");
  if (!curve.empty()) {
    const double to_m = tir.UnitToSi("LENGTH"), to_n = tir.UnitToSi("FORCE");
    o << "\n[DEFLECTION_LOAD_CURVE] against the vertical law above\n"
      << Row({"rho [mm]", "table [N]", "law [N]", "law/table"});
    for (const std::vector<double>& row : curve) {
      if (row.size() < 2) continue;
      const double rho = row[0] * to_m, fz = row[1] * to_n;
      o << Row({Cell([&] { return rho; }, 1e3, 2, notes), Cell([&] { return fz; }, 1, 1, notes),
                Cell([&] { return r.VerticalForce(rho); }, 1, 1, notes),
                fz > 0 ? Cell([&] { return r.VerticalForce(rho) / fz; }, 1, 4, notes) : std::string("-")});
    }
  }

  o << "\nrigid ring (belt against rim, rim fixed)\n";
  try {
    const std::vector<data::RingMode> modes = r.RingModes();
    if (modes.empty()) o << "no FREQ_* keys with their BELT_* inertias\n";
    for (const data::RingMode& m : modes) {
      std::snprintf(buf, sizeof buf, "%-13s %-12s f %8.3f Hz  zeta %7.4f  %s %.6g  c %.6g %s  k %.6g %s\n",
                    m.name.c_str(), m.frequency_key.c_str(), m.frequency_hz, m.damping_ratio, m.inertia_key.c_str(),
                    m.inertia, m.stiffness, m.stiffness_unit.c_str(), m.damping, m.damping_unit.c_str());
      o << buf;
    }
  } catch (const std::exception& e) {
    o << "n/a: " << e.what() << "\n";
  }
  for (const std::string& n : notes) o << "n/a: " << n << "\n";
  return o.str();
}

}  // namespace mcswift::reports
