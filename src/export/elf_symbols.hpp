// The symbol table of a linked ECU image (ELF, 32 or 64 bit, any byte order),
// read with elfutils libelf: what `calforge a2l update` takes the addresses and
// sizes of the calibration objects from.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cf {

struct ElfSymbol {
  std::uint64_t address = 0;  // st_value: the link address
  std::uint64_t size = 0;     // st_size in bytes (0 when the object file did not say)
};

struct ElfSymbols {
  // Data and untyped symbols (STT_OBJECT, STT_NOTYPE) with a section, by name;
  // a name defined at several addresses keeps them all (an ambiguity the
  // caller reports).
  std::map<std::string, std::vector<ElfSymbol>> by_name;
};

// Throws UserError naming the file: it cannot be opened, is not an ELF file,
// or has no symbol table (a stripped image).
ElfSymbols read_elf_symbols(const std::filesystem::path& file);

}  // namespace cf
