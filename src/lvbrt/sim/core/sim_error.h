#pragma once
// Failures of a simulation run that are not bad input: a deadlock or a watchdog timeout.

#include <stdexcept>
#include <string>

namespace lvbrt::sim {

/// Raised by the engine's watchdog; what() holds the reason and a dump of every component.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lvbrt::sim
