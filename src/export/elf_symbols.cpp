#include "export/elf_symbols.hpp"

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "core/error.hpp"

namespace cf {

namespace {

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
struct ElfEnd {
  void operator()(Elf* e) const { elf_end(e); }
};

std::string elf_message() {
  const char* m = elf_errmsg(-1);
  return m ? m : "unknown libelf error";
}

}  // namespace

ElfSymbols read_elf_symbols(const std::filesystem::path& file) {
  const std::string where = file.generic_string();
  if (elf_version(EV_CURRENT) == EV_NONE) throw UserError(where, "libelf is too old: " + elf_message());
  Fd fd;
  fd.fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd.fd < 0) throw UserError(where, std::string("cannot open: ") + std::strerror(errno));
  std::unique_ptr<Elf, ElfEnd> elf(elf_begin(fd.fd, ELF_C_READ, nullptr));
  if (!elf || elf_kind(elf.get()) != ELF_K_ELF) {
    throw UserError(where, "not an ELF file (calforge a2l update reads the linked ECU image's symbol table)");
  }
  ElfSymbols out;
  bool have_symtab = false;
  for (Elf_Scn* scn = elf_nextscn(elf.get(), nullptr); scn; scn = elf_nextscn(elf.get(), scn)) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh)) throw UserError(where, "unreadable section header: " + elf_message());
    if (sh.sh_type != SHT_SYMTAB) continue;
    have_symtab = true;
    Elf_Data* data = elf_getdata(scn, nullptr);
    if (!data || sh.sh_entsize == 0) throw UserError(where, "unreadable symbol table: " + elf_message());
    const std::size_t n = sh.sh_size / sh.sh_entsize;
    for (std::size_t k = 1; k < n; ++k) {
      GElf_Sym s;
      if (!gelf_getsym(data, static_cast<int>(k), &s)) throw UserError(where, "unreadable symbol: " + elf_message());
      const int type = GELF_ST_TYPE(s.st_info);
      if ((type != STT_OBJECT && type != STT_NOTYPE) || s.st_shndx == SHN_UNDEF) continue;
      const char* name = elf_strptr(elf.get(), sh.sh_link, s.st_name);
      if (!name || !*name) continue;
      auto& list = out.by_name[name];
      bool known = false;
      for (const ElfSymbol& e : list) known = known || (e.address == s.st_value && e.size == s.st_size);
      if (!known) list.push_back({s.st_value, s.st_size});
    }
  }
  if (!have_symtab) throw UserError(where, "no symbol table (.symtab): link without stripping (no -s)");
  return out;
}

}  // namespace cf
