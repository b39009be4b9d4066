/// \file Backend.hpp
/// \brief The `--backend host|device` option of the compute sub-commands: the execution
///        space a command runs on is chosen at run time, as every library class is
///        instantiated for every backend the build enables.
#pragma once

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <string>

#include "host/common/Error.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace cli {

/// \brief Whether this build has a device backend (Kokkos' default execution space is a GPU).
constexpr bool build_has_device() { return IsDeviceBackend<Kokkos::DefaultExecutionSpace>::value; }

/// \brief The default of --backend: "device" in a build with a GPU backend, else "host".
inline std::string default_backend() { return build_has_device() ? "device" : "host"; }

/// \brief Add `--backend host|device` to `sub`, stored in `backend` (default_backend()).
inline void add_backend_option(CLI::App* sub, std::string& backend) {
  backend = default_backend();
  sub->add_option("--backend", backend,
                  "execution space: host (Kokkos' default host space, e.g. OpenMP) or device (the GPU; "
                  "only in a build with a device backend)")
      ->check(CLI::IsMember({"host", "device"}))
      ->capture_default_str();
}

/// \brief Call f(Space{}) with the execution space `backend` names ("host":
///        Kokkos::DefaultHostExecutionSpace, "device": Kokkos::DefaultExecutionSpace) and
///        return its result; "device" in a build without a device backend is refused.
template <class F>
auto with_backend(const std::string& backend, F&& f) {
  if (backend == "device") {
    require(build_has_device(), "--backend device: this build has no device backend (Kokkos backends: ",
            enabled_backends(), "); use --backend host or a CUDA build (docs/cuda.md)");
    return f(Kokkos::DefaultExecutionSpace{});
  }
  require(backend == "host", "--backend must be host or device (got '", backend, "')");
  return f(Kokkos::DefaultHostExecutionSpace{});
}

}  // namespace cli
}  // namespace grainlab
