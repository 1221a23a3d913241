// ECU addresses for an A2L file from the linked ECU image: what
// `calforge a2l update --a2l F.a2l --elf ECU.elf --out G.a2l` does.
//
// Every CHARACTERISTIC and AXIS_PTS of the file gets the address of its ELF
// symbol: the one its SYMBOL_LINK "<symbol>" <offset> names (address =
// symbol + offset), or the object's own name without a SYMBOL_LINK. The size
// the A2L describes (its RECORD_LAYOUT: FNC_VALUES, AXIS_PTS_X/Y/Z/4/5,
// NO_AXIS_PTS_X/Y/Z/4/5, with the counts of its AXIS_DESCRs, MATRIX_DIM or
// NUMBER) must equal the symbol's st_size (or, with an offset, fit inside it).
// The text is otherwise kept byte for byte: only each address token changes
// (written 0x<hex>, upper case), and a "/* placeholder ... */" comment right
// after it on the same line (as calforge's fragments write) goes.
//
// Problems (all collected, one line each, "file:line: ..."): a missing or
// ambiguous symbol, a size mismatch, a record layout this check cannot size,
// a malformed object. Nothing is returned then.
#pragma once

#include <string>
#include <string_view>

#include "export/elf_symbols.hpp"

namespace cf {

// `a2l_source` and `elf_source` name the files in the messages.
std::string a2l_with_addresses(std::string_view a2l, const std::string& a2l_source, const ElfSymbols& symbols,
                               const std::string& elf_source);

}  // namespace cf
