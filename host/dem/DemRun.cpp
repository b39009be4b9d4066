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
  write_dem_checkpoint(next, state, morphologies);  // complete (and fsynced) before anything is renamed
  std::error_code ec;
  if (fs::exists(target)) {
    fs::remove(prev_tmp, ec);
    fs::create_hard_link(target, prev_tmp, ec);
    if (ec) fs::copy_file(target, prev_tmp, fs::copy_options::overwrite_existing, ec);
    require(!ec, "cannot keep '", target, "' as '", prev, "': ", ec.message());
    fs::rename(prev_tmp, prev, ec);
    require(!ec, "cannot rename '", prev_tmp, "' to '", prev, "': ", ec.message());
  }
  fs::rename(next, target, ec);
  require(!ec, "cannot rename '", next, "' to '", target, "': ", ec.message());
  return target;
}

}  // namespace dem
}  // namespace grainlab
