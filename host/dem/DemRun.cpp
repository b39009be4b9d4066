/// \file DemRun.cpp
/// \brief Checkpoint rotation of the DEM run driver.
#include "host/dem/DemRun.hpp"

#include <filesystem>
#include <system_error>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

namespace fs = std::filesystem;

std::string dem_checkpoint_path(const std::string& directory) { return directory + "/checkpoint.h5"; }
std::string dem_previous_checkpoint_path(const std::string& directory) {
  return directory + "/checkpoint.prev.h5";
}

std::string write_rotating_dem_checkpoint(const std::string& directory, const DemEngineState& state,
                                          const std::vector<morphology::LevelSetGrain>& morphologies) {
  const std::string target = dem_checkpoint_path(directory), prev = dem_previous_checkpoint_path(directory);
  const std::string next = directory + "/checkpoint.next.h5", prev_tmp = prev + ".link";
  // Complete, closed without error and fsynced before anything is renamed: a failed write
  // (disk full) throws here and leaves checkpoint.h5 and checkpoint.prev.h5 as they were.
  write_dem_checkpoint(next, state, morphologies);
  std::error_code ec;
  if (fs::exists(target)) {
    fs::remove(prev_tmp, ec);
    fs::create_hard_link(target, prev_tmp, ec);
    if (ec) fs::copy_file(target, prev_tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) {
      fs::remove(next, ec);
      throw IoError(cat("cannot keep '", target, "' as '", prev, "': ", ec.message(), "; '", target,
                        "' is unchanged"));
    }
    fs::rename(prev_tmp, prev, ec);
    if (ec) {
      const std::string why = ec.message();
      fs::remove(prev_tmp, ec);
      fs::remove(next, ec);
      throw IoError(cat("cannot rename '", prev_tmp, "' to '", prev, "': ", why, "; '", target,
                        "' is unchanged"));
    }
  }
  fs::rename(next, target, ec);
  if (ec)
    throw IoError(cat("cannot rename '", next, "' to '", target, "': ", ec.message(), "; '", target,
                      "' is unchanged"));
  return target;
}

}  // namespace dem
}  // namespace grainlab
