/// \file KokkosCompat.hpp
/// \brief The one place where Kokkos 3.x / 4.x differences and backend checks live.
#pragma once

#include <Kokkos_Core.hpp>
#include <fstream>
#include <string>
#include <type_traits>

#ifndef KOKKOS_VERSION
#error "grainlab: Kokkos_Core.hpp did not define KOKKOS_VERSION"
#endif
static_assert(KOKKOS_VERSION >= 30400, "grainlab needs Kokkos 3.4 or newer");

namespace grainlab {
namespace kmath {
#if KOKKOS_VERSION >= 40000
using Kokkos::acos;
using Kokkos::atan2;
using Kokkos::cbrt;
using Kokkos::cos;
using Kokkos::exp;
using Kokkos::fabs;
using Kokkos::floor;
using Kokkos::fmax;
using Kokkos::fmin;
using Kokkos::sin;
using Kokkos::sqrt;
#else
using Kokkos::Experimental::acos;
using Kokkos::Experimental::atan2;
using Kokkos::Experimental::cbrt;
using Kokkos::Experimental::cos;
using Kokkos::Experimental::exp;
using Kokkos::Experimental::fabs;
using Kokkos::Experimental::floor;
using Kokkos::Experimental::fmax;
using Kokkos::Experimental::fmin;
using Kokkos::Experimental::sin;
using Kokkos::Experimental::sqrt;
#endif
}  // namespace kmath

/// \brief RAII profiling region (shows up in Kokkos tools / nsys).
struct ProfilingRegion {
  explicit ProfilingRegion(const char* name) { Kokkos::Profiling::pushRegion(name); }
  ~ProfilingRegion() { Kokkos::Profiling::popRegion(); }
  ProfilingRegion(const ProfilingRegion&) = delete;
  ProfilingRegion& operator=(const ProfilingRegion&) = delete;
};

/// \brief Human-readable name of an execution space ("Serial", "OpenMP", "Cuda").
template <class ExecSpace>
inline const char* backend_name() {
  return ExecSpace::name();
}

/// \brief Whether ExecSpace is a GPU backend (used to pick atomics vs gathers).
template <class ExecSpace>
struct IsDeviceBackend : std::false_type {};
#if defined(KOKKOS_ENABLE_CUDA)
template <>
struct IsDeviceBackend<Kokkos::Cuda> : std::true_type {};
#endif

/// \brief What an execution space runs on, for benchmark records: the GPU's name,
///        compute capability, multiprocessors and memory for CUDA; the processor model
///        and thread count for host backends.
template <class ExecSpace>
inline std::string device_description() {
  std::string model = "unknown processor";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(ExecSpace().concurrency()) + " threads";
}
#if defined(KOKKOS_ENABLE_CUDA)
template <>
inline std::string device_description<Kokkos::Cuda>() {
  int dev = 0;
  cudaDeviceProp p{};
  if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&p, dev) != cudaSuccess)
    return "CUDA device (properties unavailable)";
  return std::string(p.name) + ", compute capability " + std::to_string(p.major) + "." +
         std::to_string(p.minor) + ", " + std::to_string(p.multiProcessorCount) + " SMs, " +
         std::to_string(static_cast<long long>(p.totalGlobalMem >> 20)) + " MiB";
}
#endif

/// \brief Free memory of the execution space's device [bytes]; -1 for host backends (the
///        caller takes the host's available memory then).
template <class ExecSpace>
inline double device_free_memory_bytes() {
  return -1.0;
}
#if defined(KOKKOS_ENABLE_CUDA)
template <>
inline double device_free_memory_bytes<Kokkos::Cuda>() {
  size_t free = 0, total = 0;
  if (cudaMemGetInfo(&free, &total) != cudaSuccess) return -1.0;
  return static_cast<double>(free);
}
#endif

/// \brief Apply M(Space) to every execution space this build enables (Serial, OpenMP,
///        Cuda). Kernel-owning classes use it for their explicit instantiations: one per
///        enabled backend in a .cpp, matched by `extern template` in the header.
#if defined(KOKKOS_ENABLE_SERIAL)
#define GRAINLAB_IF_SERIAL(M) M(Kokkos::Serial)
#else
#define GRAINLAB_IF_SERIAL(M)
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
#define GRAINLAB_IF_OPENMP(M) M(Kokkos::OpenMP)
#else
#define GRAINLAB_IF_OPENMP(M)
#endif
#if defined(KOKKOS_ENABLE_CUDA)
#define GRAINLAB_IF_CUDA(M) M(Kokkos::Cuda)
#else
#define GRAINLAB_IF_CUDA(M)
#endif
#define GRAINLAB_FOR_EACH_EXECUTION_SPACE(M) GRAINLAB_IF_SERIAL(M) GRAINLAB_IF_OPENMP(M) GRAINLAB_IF_CUDA(M)

/// \brief Kokkos version as "major.minor.patch".
inline std::string kokkos_version_string() {
  const int v = KOKKOS_VERSION;
  return std::to_string(v / 10000) + "." + std::to_string((v / 100) % 100) + "." + std::to_string(v % 100);
}

/// \brief Names of the Kokkos backends compiled into this build.
inline std::string enabled_backends() {
  std::string s;
#if defined(KOKKOS_ENABLE_SERIAL)
  s += "Serial ";
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
  s += "OpenMP ";
#endif
#if defined(KOKKOS_ENABLE_CUDA)
  s += "Cuda ";
#endif
  if (!s.empty()) s.pop_back();
  return s;
}
}  // namespace grainlab
