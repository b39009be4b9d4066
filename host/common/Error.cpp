#include "host/common/Error.hpp"

#include <new>
#include <stdexcept>

#include "host/common/ExitCodes.hpp"
#include "host/common/Limits.hpp"
#include "host/common/StopSignal.hpp"

namespace grainlab {

ExitCode exit_code_of(const std::exception& e) {
  if (const auto* i = dynamic_cast<const Interrupted*>(&e)) return static_cast<ExitCode>(128 + i->signal());
  if (dynamic_cast<const IoError*>(&e)) return ExitCode::io_failure;
  if (dynamic_cast<const NumericalFailure*>(&e)) return ExitCode::numerical_failure;
  if (dynamic_cast<const Error*>(&e)) return ExitCode::bad_input;
  // An allocation that failed (std::bad_alloc, Kokkos' RawMemoryAllocationFailure, a
  // std::vector/string beyond max_size): the input asked for more than the machine has.
  if (dynamic_cast<const std::bad_alloc*>(&e) || dynamic_cast<const std::length_error*>(&e))
    return ExitCode::bad_input;
  return ExitCode::internal_error;
}

bool is_out_of_memory(const std::exception& e) {
  return dynamic_cast<const std::bad_alloc*>(&e) != nullptr ||
         dynamic_cast<const std::length_error*>(&e) != nullptr;
}

std::string error_message(const std::exception& e) {
  if (!is_out_of_memory(e)) return e.what();
  const double avail = available_memory_bytes();
  return cat("out of memory: an allocation failed (", e.what(),
             "); the input asks for more memory than this process could get",
             avail > 0 ? cat(" (this machine has ", format_memory(avail), " available)") : std::string(),
             ". Reduce its sizes (grains, morphologies, cells per diameter, nodes, mesh cells, copies, ",
             "data points)");
}

}  // namespace grainlab
