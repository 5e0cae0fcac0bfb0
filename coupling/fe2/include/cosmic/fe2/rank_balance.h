#pragma once
/// @file rank_balance.h
/// Work sharing between MPI ranks for a batch of independent items of unknown cost (FE2: the
/// REVs of a macro iteration, docs/fe2.md "Balance of ranks"). Every rank works through its own
/// items in the order given (the most expensive first); a rank that has none left asks the
/// others in turn, and one that is asked hands over every second item it has not started,
/// which in a queue ordered by cost is about half of what it has left. The items travel as
/// bytes (the owner packs an item, the helper evaluates the packed item, the owner unpacks the
/// result), so what an item computes must depend only on what it packs: then the results are
/// those of evaluating every item at home, whichever rank took it.
///
/// Protocol: a request, answered by a batch (possibly empty: "nothing left"), whose results go
/// back in one message. A rank answers requests between its items, and after its own work
/// until every rank is done (a non-blocking barrier). On its own communicator (a duplicate), so
/// its messages never meet the caller's.

#include <cstddef>
#include <functional>
#include <mpi.h>
#include <string>
#include <vector>

namespace cosmic::fe2 {

/// What one run() did on this rank.
struct RankBalanceStatistics {
  std::size_t exported = 0; ///< own items evaluated by another rank
  std::size_t imported = 0; ///< other ranks' items evaluated here
  std::size_t requests = 0; ///< batches asked for (answered with work or not)
};

class RankBalance {
public:
  /// Duplicates `comm` (collective).
  explicit RankBalance(MPI_Comm comm);
  ~RankBalance();
  RankBalance(const RankBalance&) = delete;
  RankBalance& operator=(const RankBalance&) = delete;

  struct Callbacks {
    /// Evaluates own item i here.
    std::function<void(std::size_t i)> evaluate;
    /// Appends own item i, as another rank's `evaluate_packed` needs it, to `out`.
    std::function<void(std::size_t i, std::string& out)> pack;
    /// Evaluates an item another rank packed; appends its result to `out`.
    std::function<void(const std::string& in, std::string& out)> evaluate_packed;
    /// Takes the result of own item i, evaluated elsewhere.
    std::function<void(std::size_t i, const std::string& result)> unpack;
  };

  /// Collective: evaluates the items `order` (own item indices, in the order this rank takes
  /// them), each exactly once, here or elsewhere; returns when every
  /// rank's items are done and their results are back with their owners. An exception from a
  /// callback is not caught: callbacks must not throw (they record failures in their results).
  RankBalanceStatistics run(const std::vector<std::size_t>& order, const Callbacks& c);

  int size() const { return size_; }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
};

} // namespace cosmic::fe2
