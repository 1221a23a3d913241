// Where the shipped data lives at run time.
#pragma once

#include <filesystem>

namespace cf {

// The folder of shipped configs, cycles (cycles/) and component maps
// (components/): $CALFORGE_CALIB_DIR when set, else the source tree's calib/.
std::filesystem::path calib_dir();

}  // namespace cf
