// The 64-case EV study both study benchmarks run (bench_study: 1 vs 2 jobs;
// bench_study_mpi: 2 ranks vs 2 threads): 8 masses x 8 charge-current limits
// on ev_thesis, grid regen table + FTP-75 active each.
#pragma once

#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"

namespace cf::bench {

// Writes the spec into `dir` (created) and returns its path. Atomic (temp +
// rename): under mpirun every rank writes the same bytes, and a rank that
// reads while another writes must never see a half-written file.
inline std::filesystem::path write_study64_spec(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path spec = dir / "s.toml";
  write_file_atomic(spec, std::string("kind = \"study\"\nbase = \"") + CF_SOURCE_DIR +
                              "/calib/ev_thesis.toml\"\npipeline = \"ev\"\n"
                              "[ev]\nregen_method = \"grid\"\ncycles = [\"ftp75\"]\nbraking = [\"active\"]\n"
                              "[[parameter]]\nkey = \"vehicle.mass_kg\"\nfrom = 1200\nto = 2000\ncount = 8\n"
                              "[[parameter]]\nkey = \"battery.charge_current_max_A\"\nfrom = 100\nto = 250\ncount = 8\n");
  return spec;
}

}  // namespace cf::bench
