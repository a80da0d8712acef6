// SIGTERM/SIGINT during a run: the staging directory of the output being
// written is removed and the process exits with kExitInterrupted, so a
// stopped nightly job leaves the previous output and nothing else. After the
// swap the new output is complete: the signal removes the previous one and
// the exit is kExitOk, saying so.
//
// The signals are blocked in every thread and taken by one thread with
// sigwait(), so the clean-up runs as ordinary code (removing a directory
// tree is not async-signal-safe). kill -9 cannot be caught: the next run
// removes what it left (OutputDir::begin).
#pragma once
#include <mutex>
#include <string>

#include "merian/tiler.h"

namespace merian {

// install_interrupt_handler() is declared in merian/tiler.h.

// The staging directory the handler removes ("" when none), guarded by
// interrupt_mutex(). OutputDir sets it in begin() and clears it under the
// lock when it commits or removes the directory, so a signal never removes
// a directory that was already swapped in.
std::mutex& interrupt_mutex();
std::string& interrupt_staging();  // hold interrupt_mutex()
// The output directory once the new output is swapped in ("" before): a
// signal after that point still removes interrupt_staging() (now the
// previous output) but exits kExitOk, since the run's result is complete.
std::string& interrupt_published();  // hold interrupt_mutex()

}  // namespace merian
