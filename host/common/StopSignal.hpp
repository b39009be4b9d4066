/// \file StopSignal.hpp
/// \brief A clean stop on SIGINT / SIGTERM: the handler only records the signal (no I/O,
///        async-signal-safe); long loops (the lab's stage loops through their observer,
///        dem::run_dem) poll stop_requested(), finish the step, write a checkpoint and
///        throw Interrupted, which the CLI maps to exit 128 + signal (130 for SIGINT, 143
///        for SIGTERM; docs/cli.md "Exit codes").
#pragma once

#include <string>

#include "host/common/Error.hpp"

namespace grainlab {

/// \brief Install the SIGINT and SIGTERM handlers (idempotent). Until then the default
///        action (end at once) applies.
void install_stop_handlers();
/// \brief The signal received since install_stop_handlers() (SIGINT or SIGTERM), 0 if none.
int stop_requested();
/// \brief Forget a received signal (tests).
void clear_stop_request();
/// \brief "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int signal);

/// \brief A run stopped cleanly on a signal after writing what it needed to continue.
///        The message says where it stopped and how to continue.
class Interrupted : public Error {
 public:
  Interrupted(int signal, const std::string& what) : Error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

}  // namespace grainlab
