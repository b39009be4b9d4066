#include "host/common/Error.hpp"

#include "host/common/ExitCodes.hpp"
#include "host/common/StopSignal.hpp"

namespace grainlab {

ExitCode exit_code_of(const std::exception& e) {
  if (const auto* i = dynamic_cast<const Interrupted*>(&e)) return static_cast<ExitCode>(128 + i->signal());
  if (dynamic_cast<const IoError*>(&e)) return ExitCode::io_failure;
  if (dynamic_cast<const NumericalFailure*>(&e)) return ExitCode::numerical_failure;
  if (dynamic_cast<const Error*>(&e)) return ExitCode::bad_input;
  return ExitCode::internal_error;
}

}  // namespace grainlab
