// libFuzzer harness over the DCM reader (src/export/dcm_reader.cpp): any byte
// string either parses or throws cf::UserError -- never a crash, a hang, an
// out-of-bounds access, undefined behaviour or another exception. A parsed file
// must be internally consistent (the counts the reader promises).
// Built and run by run_fuzz_dcm.sh (a ctest) with clang
// -fsanitize=fuzzer,address,undefined.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "export/dcm_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const cf::DcmFile f = cf::parse_dcm(text, "fuzz.dcm");
    for (const cf::DcmParameter& p : f.parameters) {
      if (p.rank() == 2 && p.values.size() != p.x.size() * p.y.size()) std::abort();
      if (p.rank() == 1 && p.values.size() != p.x.size()) std::abort();
      if (p.name.empty() || p.line < 1) std::abort();
    }
  } catch (const cf::UserError& e) {
    if (e.problems().size() != 1) std::abort();  // the reader reports the first problem, with its place
  }
  return 0;
}
