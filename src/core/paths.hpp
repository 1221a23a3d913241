// Where the shipped data lives at run time.
#pragma once

#include <filesystem>
#include <string>

namespace cf {

// The folder of shipped configs, cycles (cycles/) and component maps
// (components/): $CALFORGE_CALIB_DIR when set, else the source tree's calib/.
std::filesystem::path calib_dir();

}  // namespace cf

namespace cf {

// Checks that an input file can be opened for reading: throws UserError naming
// the file and why not: "file not found", "symbolic link loop (too many levels
// of symbolic links)", "is a folder, not <what>", or the errno text (e.g.
// permission denied). `what` names the expected kind ("an HDF5 file").
void check_input_file(const std::filesystem::path& file, const std::string& what);

}  // namespace cf
