// calforge a2l update --a2l F.a2l --elf ECU.elf --out G.a2l
//
// Fills the ECU addresses of an A2L file (a calforge fragment, or an ECU's
// whole A2L that /include's or holds them) from the symbol table of the
// linked ECU image: each CHARACTERISTIC and AXIS_PTS gets the address of the
// ELF symbol its SYMBOL_LINK names, after its size is checked against its
// RECORD_LAYOUT (export/a2l_update.hpp). Any problem (not an ELF file, a
// missing symbol, a size mismatch) exits 1 with one line per problem and
// writes nothing; the output is written atomically.
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "export/a2l_update.hpp"
#include "export/elf_symbols.hpp"

namespace cf::cli {

namespace {

struct A2lUpdateOptions {
  std::string a2l, elf, out;
};

void run_a2l_update(const A2lUpdateOptions& o) {
  const std::string text = read_file(o.a2l);
  const ElfSymbols symbols = read_elf_symbols(o.elf);
  write_file_atomic(o.out, a2l_with_addresses(text, o.a2l, symbols, o.elf));
}

}  // namespace

void add_a2l_command(CLI::App& app) {
  CLI::App* a2l = app.add_subcommand("a2l", "Work on A2L files");
  a2l->require_subcommand(1);
  auto opts = std::make_shared<A2lUpdateOptions>();
  CLI::App* cmd = a2l->add_subcommand(
      "update", "Set the ECU addresses of an A2L file from the symbol table of the linked ECU image (ELF)");
  cmd->add_option("--a2l", opts->a2l, "A2L file (e.g. <set>.a2l written by calforge)")->required();
  cmd->add_option("--elf", opts->elf, "Linked ECU image (ELF with its symbol table)")->required();
  cmd->add_option("--out", opts->out, "Output A2L (written atomically; may be the input file)")->required();
  cmd->callback([opts] { run_a2l_update(*opts); });
}

}  // namespace cf::cli
