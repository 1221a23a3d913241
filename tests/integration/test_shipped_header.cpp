// The C header of the shipped config compiles as strict C99 and as C++17,
// and a C program looking points up through cf_lut2 gets what the C++ Lut2
// gives on the same table (to float precision).
#include <gtest/gtest.h>

#include <sstream>

#include "core/hdf5_io.hpp"
#include "core/lut.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::shell_quote;

const char* kProgram = R"(#include <stdio.h>
#include <stdlib.h>
#include "ev_thesis.h"
/* argv: pairs of (soc_pct, motor_speed_rpm); prints tau* per pair. */
int main(int argc, char **argv) {
  int i;
  for (i = 1; i + 1 < argc; i += 2) {
    float soc = (float)atof(argv[i]), rpm = (float)atof(argv[i + 1]);
    float a = cf_lut2(ev_thesis_soc_pct, EV_THESIS_SOC_PCT_N, ev_thesis_motor_speed_rpm,
                      EV_THESIS_MOTOR_SPEED_RPM_N, ev_thesis_regen_torque_opt_Nm, soc, rpm);
    float b = ev_thesis_regen_torque_opt_Nm_lookup(soc, rpm);
    printf("%.9g %.9g\n", (double)a, (double)b);
  }
  return 0;
}
)";

struct Point {
  double soc, rpm;
};
const Point kPoints[] = {{70, 3000}, {72.5, 3125}, {0, 0}, {100, 8500}, {-10, 9000}, {37.3, 4321.7},
                         {92.5, 2000}, {95, 6000}, {50, 25}, {64.99, 2401}, {120, -5}};

std::vector<double> run_program(const fs::path& exe) {
  std::string args;
  for (const auto& p : kPoints) args += " " + std::to_string(p.soc) + " " + std::to_string(p.rpm);
  auto r = test::run_shell(shell_quote(exe.string()) + args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<double> v;
  double a, b;
  while (in >> a >> b) {
    EXPECT_EQ(a, b) << "generated _lookup differs from cf_lut2";
    v.push_back(a);
  }
  return v;
}

TEST(ShippedHeader, CompilesStrictlyAndMatchesCppLut2) {
  test::TempDir dir;
  auto r = test::run_calforge("regen build --quiet --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                              " --out " + shell_quote(dir.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  test::write_text(dir / "main.c", kProgram);
  test::write_text(dir / "main.cpp", kProgram);
  const std::string rt = (test::source_dir() / "src/runtime").string();
  const std::string inc = " -I" + shell_quote(dir.path().string()) + " -I" + shell_quote(rt);
  const std::string lut_c = shell_quote(rt + "/cf_lut.c");

  // Reference: the C++ Lut2 over the same (double) table read back from HDF5.
  TableSet set = read_h5_single(dir / "ev_thesis.h5");
  const Table& t = set.table("regen_torque_opt_Nm");
  Lut2 lut(Axis(t.axes[0].breakpoints), Axis(t.axes[1].breakpoints), t.values);

  struct Build {
    std::string name, cmd;
  };
  std::vector<Build> builds = {
      {"gcc-c99", std::string(CF_C_COMPILER) + " -std=c99 -Wall -Wextra -Werror -pedantic" + inc + " " +
                      shell_quote((dir / "main.c").string()) + " " + lut_c + " -lm -o " + shell_quote((dir / "c99").string())},
      {"g++-c++17", "cc -std=c99 -c " + lut_c + " -o " + shell_quote((dir / "lut.o").string()) + " && " +
                        std::string(CF_CXX_COMPILER) + " -std=c++17 -Wall -Wextra -Werror" + inc + " " +
                        shell_quote((dir / "main.cpp").string()) + " " + shell_quote((dir / "lut.o").string()) +
                        " -o " + shell_quote((dir / "cxx17").string())},
  };
  if (fs::exists("/usr/bin/clang"))
    builds.push_back({"clang-c99", "/usr/bin/clang -std=c99 -Wall -Wextra -Werror -pedantic" + inc + " " +
                                       shell_quote((dir / "main.c").string()) + " " + lut_c + " -lm -o " +
                                       shell_quote((dir / "clang99").string())});
  const char* exes[] = {"c99", "cxx17", "clang99"};
  for (std::size_t b = 0; b < builds.size(); ++b) {
    SCOPED_TRACE(builds[b].name);
    auto c = test::run_shell(builds[b].cmd);
    ASSERT_EQ(c.exit_code, 0) << builds[b].cmd << "\n" << c.err;
    std::vector<double> got = run_program(dir / exes[b]);
    ASSERT_EQ(got.size(), std::size(kPoints));
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double want = lut.clamped(static_cast<float>(kPoints[i].soc), static_cast<float>(kPoints[i].rpm));
      EXPECT_NEAR(got[i], want, 1e-6 * std::abs(want) + 1e-4) << "soc " << kPoints[i].soc << " rpm " << kPoints[i].rpm;
    }
  }
}

}  // namespace
}  // namespace cf
