#pragma once
// The narrow memory facade (style-examples.md §5.6, tni-simulator.md §2.2) that caches use
// and sim/dram implements: can_accept, enqueue, completion callback; ticking is the
// implementation's own business as an engine component.

#include <cstdint>

#include "lvbrt/sim/core/time.h"

namespace lvbrt::sim {

/// One memory access of `bytes` bytes at byte address `addr`.
struct MemRequest {
  std::uint64_t id = 0;    ///< chosen by the client, returned on completion
  std::uint64_t addr = 0;  ///< byte address
  std::uint32_t bytes = 64;
  bool write = false;
  std::uint16_t client = 0;  ///< index from MemoryPort::add_client
};

/// Receives completions and "room again" notices from a MemoryPort.
class MemoryClient {
 public:
  virtual ~MemoryClient() = default;
  /// Request `id` finishes at time t (the data is back at the memory side at t). The call
  /// may come early, as soon as the memory knows t (the DRAM: at the request's last column
  /// command), so t may lie in the future; from the call on, the data in flight is the
  /// client's to account for (busy() until it lands). Calls to one client come in
  /// nondecreasing t among its reads, equal t in the memory's fixed order (the DRAM: channel
  /// index), the order a delivery at t would give; likewise among its writes. A read and a
  /// write need not come in t order: a client that mixes them must not rely on it.
  virtual void on_complete(std::uint64_t id, Ps t) = 0;
  /// A queue slot freed at time t where can_accept() had returned false to this client (for
  /// the DRAM: in the channel that refused it); once per refusal, however often refused. When
  /// fewer slots free than clients wait there, the lowest-numbered waiting clients are told
  /// and the others at a later free (the DRAM: the clients retry in index order, so the
  /// others' retries in that cycle were bound to be refused).
  virtual void on_space(Ps t) = 0;
};

/// A memory below the caches. Calls are per request, never per cycle.
class MemoryPort {
 public:
  virtual ~MemoryPort() = default;
  /// Registers a client; its index goes into MemRequest::client.
  virtual std::uint16_t add_client(MemoryClient& client) = 0;
  /// Whether a request for addr would be accepted now. A false answer records `client` to be
  /// told (on_space) when room appears where addr would go.
  virtual bool can_accept(std::uint64_t addr, std::uint16_t client) = 0;
  /// Accepts a request issued at time now; it becomes visible at the memory's next clock edge
  /// after now. Precondition: can_accept(r.addr, r.client).
  virtual void enqueue(const MemRequest& r, Ps now) = 0;
};

}  // namespace lvbrt::sim
