// The memory a channel file costs to read (issue 18: "< 100 bytes of RSS per
// channel value beyond the data itself"). Not a pass/fail test: the figures
// and the command are in docs/performance.md.
//
//   read_memory --write FILE ROWS   writes a static-loading channel file of
//                                   ROWS rows, 6 channels (CSV, or TYDEX
//                                   when FILE ends in .tdx)
//   read_memory FILE                reads it as mcswift does and prints the
//                                   peak resident memory it added, per value
//
// "Beyond the data" is the peak growth of the process's resident set less 8
// bytes per kept value (the doubles themselves) and 4 per row (its line
// number).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "data/channels.h"
#include "data/error.h"
#include "data/tydex.h"

namespace {

long PeakKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

int Write(const std::string& path, long rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::perror(path.c_str());
    return 1;
  }
  const bool tdx = path.size() > 4 && path.compare(path.size() - 4, 4, ".tdx") == 0;
  if (tdx)
    std::fputs("**HEADER\nRELEASE 1.3\n**MEASURCHANNELS\n"
               "FZW       vertical force                N         1 0 0\n"
               "FYW       lateral force                 N         1 0 0\n"
               "MXW       overturning moment            Nm        1 0 0\n"
               "RL        loaded radius                 mm        1 0 0\n"
               "FXW       longitudinal force            N         1 0 0\n"
               "MZW       aligning moment               Nm        1 0 0\n"
               "**MEASURDATA\n",
               f);
  else
    std::fputs("fz[N],fy[N],mx[Nm],axle_height[mm],fx[N],mz[Nm]\n", f);
  const char sep = tdx ? ' ' : ',';
  for (long r = 0; r < rows; ++r) {
    const double s = static_cast<double>(r % 10000) / 10000.0;
    std::fprintf(f, "%.6f%c%.6f%c%.6f%c%.6f%c%.6f%c%.6f\n", 3000.0 * s, sep, -120.0 * s, sep, 8.5 * s, sep,
                 299.0 - 18.0 * s, sep, 1.25 * s, sep, -0.5 * s);
  }
  if (tdx) std::fputs("**END\n", f);
  return std::fclose(f) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--write") return Write(argv[2], std::atol(argv[3]));
  if (argc != 2) {
    std::cerr << "usage: read_memory --write FILE ROWS | read_memory FILE\n";
    return 1;
  }
  const long before = PeakKiB();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const mcswift::data::ChannelTable t = mcswift::data::ReadChannelFile(argv[1], {});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double values = static_cast<double>(t.rows() * t.names.size());
    const double grown = static_cast<double>(PeakKiB() - before) * 1024.0;
    std::printf("%s: %zu rows x %zu channels, read in %.2f s; peak RSS grew %.1f MiB: %.1f bytes per value, "
                "%.1f beyond the data\n",
                argv[1], t.rows(), t.names.size(), seconds, grown / (1 << 20), grown / values,
                (grown - 8.0 * values - 4.0 * static_cast<double>(t.rows())) / values);
  } catch (const mcswift::data::InputError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
