// The calforge runtime files a generated C header needs (cf_lut.h and its
// implementation cf_lut.c), as calforge's own src/runtime holds them, embedded
// at build time. Every C export writes them beside the header, so that the
// output folder compiles on its own: an ECU project adds the folder to its
// include path and cf_lut.c to its sources. One compiled cf_lut.c serves every
// generated header (several sets in one ECU share it), and it is the file the
// runtime's tests, fuzzers and MISRA check cover.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cf {

// {file name, text} in a fixed order.
const std::vector<std::pair<std::string, std::string>>& c_runtime_files();

// Writes them into `dir` (each atomically); returns the paths.
std::vector<std::filesystem::path> write_c_runtime_files(const std::filesystem::path& dir);

}  // namespace cf
