// calforge a2l update (issue 17): the _calib.h records of a shipped set linked
// into a tiny Cortex-M4F image (arm-none-eabi-gcc, a linker script placing
// .cf_calib at 0x08060000), the shipped A2L updated from it, and every address
// compared with what arm-none-eabi-nm says; the rest of the file unchanged.
// Refusals: a non-ELF file, missing symbols, a size mismatch: exit 1, one line
// per problem, no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_shell;
using test::shell_quote;

std::string q(const fs::path& p) { return shell_quote(p.string()); }

constexpr unsigned long kCalibOrigin = 0x08060000ul;

const char* kLinkerScript = R"(/* Tiny Cortex-M4F image: code in flash, calibration memory at a known address. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 256K
  CALIB (r)   : ORIGIN = 0x08060000, LENGTH = 64K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
ENTRY(main)
SECTIONS
{
  .text : { *(.text*) *(.rodata*) } > FLASH
  .cf_calib : { KEEP(*(.cf_calib)) } > CALIB
  .data : { *(.data*) } > RAM AT > FLASH
  .bss : { *(.bss*) *(COMMON) } > RAM
}
)";

class A2lUpdate : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists("/usr/bin/arm-none-eabi-gcc") || !fs::exists("/usr/bin/arm-none-eabi-nm")) {
      GTEST_FAIL() << "arm-none-eabi-gcc / -nm not installed (scripts/install-deps.sh)";
    }
    const fs::path tables = test::source_dir() / "tables";
    for (const char* f : {"ev_thesis_calib.h", "cf_real.h", "cf_lut.h", "cf_lut.c"}) fs::copy_file(tables / f, dir_ / f);
    test::write_text(dir_ / "calib.c", "#define EV_THESIS_CALIB_DEFINE\n#include \"ev_thesis_calib.h\"\n");
    test::write_text(dir_ / "main.c",
                     "#include \"ev_thesis_calib.h\"\nint main(void);\n"
                     "int main(void) { return (int)ev_thesis_regen_torque_opt_Nm_lookup(50.0f, 1000.0f); }\n");
    test::write_text(dir_ / "ecu.ld", kLinkerScript);
    const std::string cmd = "cd " + q(dir_.path()) +
                            " && arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os "
                            "-std=c99 -pedantic -Wall -Wextra -Werror -nostdlib -T ecu.ld main.c calib.c cf_lut.c "
                            "-lgcc -o ecu.elf";
    const auto r = run_shell(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
  }

  // name -> (address, size) from arm-none-eabi-nm -S.
  std::map<std::string, std::pair<unsigned long, unsigned long>> nm() const {
    const auto r = run_shell("arm-none-eabi-nm -S " + q(dir_ / "ecu.elf"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::map<std::string, std::pair<unsigned long, unsigned long>> m;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      std::istringstream w(line);
      std::string addr, size, type, name;
      if (w >> addr >> size >> type >> name) m[name] = {std::stoul(addr, nullptr, 16), std::stoul(size, nullptr, 16)};
    }
    return m;
  }

  test::RunResult update(const fs::path& a2l, const fs::path& elf, const fs::path& out) const {
    return test::run_calforge("a2l update --a2l " + q(a2l) + " --elf " + q(elf) + " --out " + q(out));
  }

  test::TempDir dir_;
};

// "<name> <address token>" of every CHARACTERISTIC, in file order.
std::vector<std::pair<std::string, std::string>> addresses(const std::string& a2l) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(a2l);
  std::string line, name;
  while (std::getline(in, line)) {
    if (line.rfind("/begin CHARACTERISTIC ", 0) == 0) {
      name = line.substr(22, line.find(' ', 22) - 22);
      std::getline(in, line);
      std::istringstream w(line);
      std::string type, addr;
      w >> type >> addr;
      out.push_back({name, addr});
    }
  }
  return out;
}

TEST_F(A2lUpdate, EveryAddressIsTheLinkedSymbols) {
  const fs::path in = test::source_dir() / "tables" / "ev_thesis.a2l";
  const auto r = update(in, dir_ / "ecu.elf", dir_ / "ev_thesis.a2l");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string before = test::read_text(in), after = test::read_text(dir_ / "ev_thesis.a2l");
  const auto symbols = nm();
  const auto placed = addresses(after);
  ASSERT_EQ(placed.size(), addresses(before).size());
  ASSERT_GE(placed.size(), 4u);
  for (const auto& [name, addr] : placed) {
    SCOPED_TRACE(name);
    const auto it = symbols.find(name);
    ASSERT_NE(it, symbols.end()) << "nm does not list it";
    EXPECT_EQ(std::stoul(addr, nullptr, 16), it->second.first) << addr;
    EXPECT_GE(it->second.first, kCalibOrigin);  // in the calibration section
    EXPECT_LT(it->second.first, kCalibOrigin + 0x10000);
  }
  // Only the address lines changed (and their placeholder comments went).
  EXPECT_EQ(after.find("/* placeholder"), std::string::npos);
  std::istringstream a(before), b(after);
  std::string la, lb;
  std::size_t changed = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (la == lb) continue;
    ++changed;
    EXPECT_EQ(la.substr(0, la.find(" 0x0 ")), lb.substr(0, lb.find(" 0x"))) << la << "\n" << lb;
  }
  EXPECT_FALSE(std::getline(a, la) || std::getline(b, lb)) << "line counts differ";
  EXPECT_EQ(changed, placed.size());
  // Updating the updated file again gives the same file.
  ASSERT_EQ(update(dir_ / "ev_thesis.a2l", dir_ / "ecu.elf", dir_ / "again.a2l").exit_code, 0);
  EXPECT_EQ(test::read_text(dir_ / "again.a2l"), after);
}

TEST_F(A2lUpdate, NotAnElfFileIsRefused) {
  const fs::path in = test::source_dir() / "tables" / "ev_thesis.a2l";
  const auto r = update(in, in, dir_ / "out.a2l");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: " + in.generic_string() +
                       ": not an ELF file (calforge a2l update reads the linked ECU image's symbol table)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.a2l"));
}

TEST_F(A2lUpdate, MissingSymbolsAreOneLineEach) {
  // ev_realistic's A2L against the image of ev_thesis's records: none is there.
  const fs::path in = test::source_dir() / "tables" / "ev_realistic.a2l";
  const auto r = update(in, dir_ / "ecu.elf", dir_ / "out.a2l");
  EXPECT_EQ(r.exit_code, 1);
  const std::size_t n = addresses(test::read_text(in)).size();
  std::istringstream err(r.err);
  std::size_t lines = 0;
  for (std::string line; std::getline(err, line); ++lines) {
    EXPECT_NE(line.find("is not in the symbol table of"), std::string::npos) << line;
    EXPECT_NE(line.find("ev_realistic.a2l:"), std::string::npos) << line;
  }
  EXPECT_EQ(lines, n) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.a2l"));
}

TEST_F(A2lUpdate, SizeMismatchIsRefused) {
  // One axis described one point shorter than the linked record.
  std::string a2l = test::read_text(test::source_dir() / "tables" / "ev_thesis.a2l");
  const std::string axis = "/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY ev_thesis_CM_0_pct 21 ";
  const auto at = a2l.find(axis);
  ASSERT_NE(at, std::string::npos);
  a2l.replace(at, axis.size(), "/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY ev_thesis_CM_0_pct 20 ");
  test::write_text(dir_ / "short.a2l", a2l);
  const auto r = update(dir_ / "short.a2l", dir_ / "ecu.elf", dir_ / "out.a2l");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("CHARACTERISTIC ev_thesis_regen_torque_opt_Nm: symbol ev_thesis_regen_torque_opt_Nm in " +
                       (dir_ / "ecu.elf").string() + " is "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bytes, its RECORD_LAYOUT ev_thesis_RL_MAP_F32 describes "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.a2l"));
}

}  // namespace
}  // namespace cf
