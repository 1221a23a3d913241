// a2l_with_addresses on hand-written A2L text and a made-up symbol table: an
// AXIS_PTS and a CHARACTERISTIC using it (COM_AXIS), a SYMBOL_LINK with an
// offset into a larger object, a VAL_BLK sized by MATRIX_DIM, everything but
// the address tokens kept; and every refusal collected, one line each. The
// real ELF path (a linked Cortex-M4F image, nm) is tests/integration/test_cli_a2l.cpp.
#include "export/a2l_update.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace cf {
namespace {

const char* kA2l = R"(/begin RECORD_LAYOUT RL_AX
  NO_AXIS_PTS_X 1 UWORD
  AXIS_PTS_X 2 FLOAT32_IEEE INDEX_INCR DIRECT
/end RECORD_LAYOUT
/begin RECORD_LAYOUT RL_VAL
  FNC_VALUES 1 SWORD COLUMN_DIR DIRECT
/end RECORD_LAYOUT
/begin AXIS_PTS speed_ax "shared axis"
  0x0 NO_INPUT_QUANTITY RL_AX 0 CM 8 0 8000
/end AXIS_PTS
/begin CHARACTERISTIC curve_c "curve over speed_ax" CURVE 0 /* placeholder: here */ RL_VAL 0 CM -10 10
  /begin AXIS_DESCR COM_AXIS NO_INPUT_QUANTITY CM 8 0 8000
    AXIS_PTS_REF speed_ax
  /end AXIS_DESCR
  SYMBOL_LINK "big_block" 16
/end CHARACTERISTIC
/begin CHARACTERISTIC blk "a 2 x 3 block" VAL_BLK 0x0 RL_VAL 0 CM 0 1
  MATRIX_DIM 2 3
/end CHARACTERISTIC
)";

ElfSymbols symbols() {
  ElfSymbols s;
  s.by_name["speed_ax"] = {{0x1000, 2 + 8 * 4}};
  s.by_name["big_block"] = {{0x2000, 64}};
  s.by_name["blk"] = {{0x3000, 12}};
  return s;
}

std::string problems_of(const std::string& a2l, const ElfSymbols& s) {
  try {
    a2l_with_addresses(a2l, "in.a2l", s, "ecu.elf");
  } catch (const UserError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(A2lUpdateText, AxisPtsOffsetsAndBlocks) {
  const std::string out = a2l_with_addresses(kA2l, "in.a2l", symbols(), "ecu.elf");
  std::string want = kA2l;
  want.replace(want.find("  0x0 NO_INPUT"), 5, "  0x1000");
  want.replace(want.find("CURVE 0 /* placeholder: here */"), 31, "CURVE 0x2010");
  want.replace(want.find("VAL_BLK 0x0"), 11, "VAL_BLK 0x3000");
  EXPECT_EQ(out, want);
}

TEST(A2lUpdateText, EveryProblemOneLine) {
  ElfSymbols s = symbols();
  s.by_name.erase("speed_ax");
  s.by_name["big_block"] = {{0x2000, 20}};                // 16 + 8 * 2 bytes do not fit in 20
  s.by_name["blk"] = {{0x3000, 12}, {0x4000, 12}};        // defined twice
  EXPECT_EQ(problems_of(kA2l, s),
            "in.a2l:8: AXIS_PTS speed_ax: symbol speed_ax is not in the symbol table of ecu.elf\n"
            "in.a2l:11: CHARACTERISTIC curve_c: symbol big_block in ecu.elf is 20 bytes, its RECORD_LAYOUT RL_VAL "
            "describes 16 at offset 16\n"
            "in.a2l:17: CHARACTERISTIC blk: symbol blk is defined 2 times in ecu.elf (at different addresses)");
  std::string unknown = kA2l;
  unknown.replace(unknown.find("FNC_VALUES 1 SWORD COLUMN_DIR DIRECT"), 36,
                  "FNC_VALUES 1 SWORD COLUMN_DIR DIRECT\n  SRC_ADDR_X 2 ULONG");
  const std::string u = problems_of(unknown, symbols());
  EXPECT_NE(u.find("RECORD_LAYOUT RL_VAL holds SRC_ADDR_X, which the size check does "
                    "not know"),
            std::string::npos)
      << u;
}

}  // namespace
}  // namespace cf
