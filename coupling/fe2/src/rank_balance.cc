// RankBalance: items handed from busy ranks to idle ones (rank_balance.h).
#include "cosmic/fe2/rank_balance.h"

#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>
#include <utility>

namespace cosmic::fe2 {

namespace {

constexpr int tag_request = 1; ///< empty: "give me items"
constexpr int tag_work = 2;    ///< frames of packed items (none: nothing left)
constexpr int tag_result = 3;  ///< frames of results

/// A message of frames: (item index, byte count, bytes) each.
void append_frame(std::string& message, std::size_t item, const std::string& bytes) {
  const std::uint64_t head[2] = {item, bytes.size()};
  message.append(reinterpret_cast<const char*>(head), sizeof head);
  message.append(bytes);
}

template <typename F>
void for_each_frame(const std::string& message, F&& f) {
  std::size_t at = 0;
  std::string bytes;
  while (at < message.size()) {
    std::uint64_t head[2];
    if (message.size() - at < sizeof head)
      throw std::runtime_error("RankBalance: truncated message");
    std::memcpy(head, message.data() + at, sizeof head);
    at += sizeof head;
    if (message.size() - at < head[1])
      throw std::runtime_error("RankBalance: truncated message");
    bytes.assign(message, at, head[1]);
    at += head[1];
    f(static_cast<std::size_t>(head[0]), bytes);
  }
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS)
    throw std::runtime_error(std::string("RankBalance: ") + what + " failed");
}

/// The message with `tag` from `source` if one has arrived (true), received into `out`.
bool receive_if_there(MPI_Comm comm, int source, int tag, std::string& out, int* from = nullptr) {
  int flag = 0;
  MPI_Status status;
  check(MPI_Iprobe(source, tag, comm, &flag, &status), "MPI_Iprobe");
  if (!flag)
    return false;
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  out.resize(static_cast<std::size_t>(count));
  check(MPI_Recv(out.data(), count, MPI_BYTE, status.MPI_SOURCE, tag, comm, MPI_STATUS_IGNORE),
        "MPI_Recv");
  if (from)
    *from = status.MPI_SOURCE;
  return true;
}

} // namespace

RankBalance::RankBalance(MPI_Comm comm) {
  check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

RankBalance::~RankBalance() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL)
    MPI_Comm_free(&comm_);
}

RankBalanceStatistics RankBalance::run(const std::vector<std::size_t>& order, const Callbacks& c) {
  RankBalanceStatistics stats;
  std::vector<std::size_t> queue = order; // own items not started: queue[front, back)
  std::size_t front = 0, back = queue.size();
  std::size_t outstanding = 0; // own items out with other ranks
  // Messages being sent, kept until MPI is done with their buffers.
  std::vector<std::pair<MPI_Request, std::unique_ptr<std::string>>> sending;
  const auto send = [&](std::string message, int to, int tag) {
    auto buffer = std::make_unique<std::string>(std::move(message));
    MPI_Request r;
    check(MPI_Isend(buffer->data(), static_cast<int>(buffer->size()), MPI_BYTE, to, tag, comm_, &r),
          "MPI_Isend");
    sending.emplace_back(r, std::move(buffer));
  };
  // Answers every request that has arrived (the last half of the items not started, or none)
  // and takes every result that has come back.
  std::string message;
  const auto serve = [&] {
    int from = 0;
    while (receive_if_there(comm_, MPI_ANY_SOURCE, tag_request, message, &from)) {
      // Every second item not started: in a queue ordered by cost, about half of its cost.
      std::string work, packed;
      std::size_t kept = front, take = 0;
      for (std::size_t k = front; k < back; ++k) {
        if ((k - front) % 2 == 1) {
          packed.clear();
          c.pack(queue[k], packed);
          append_frame(work, queue[k], packed);
          ++take;
        } else {
          queue[kept++] = queue[k];
        }
      }
      back = kept;
      outstanding += take;
      stats.exported += take;
      send(std::move(work), from, tag_work);
    }
    while (receive_if_there(comm_, MPI_ANY_SOURCE, tag_result, message)) {
      for_each_frame(message, [&](std::size_t i, const std::string& bytes) {
        c.unpack(i, bytes);
        --outstanding;
      });
    }
    for (std::size_t k = 0; k < sending.size();) {
      int done = 0;
      check(MPI_Test(&sending[k].first, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) {
        sending[k] = std::move(sending.back());
        sending.pop_back();
      } else {
        ++k;
      }
    }
  };

  // Own items first, answering requests between them.
  while (true) {
    if (size_ > 1)
      serve();
    if (front == back)
      break;
    c.evaluate(queue[front++]);
  }
  if (size_ == 1)
    return stats;

  // Then the others' items: ask each other rank in turn until all of them have none left.
  int victim = (rank_ + 1) % size_;
  for (int refusals = 0; refusals < size_ - 1;) {
    send(std::string(), victim, tag_request);
    ++stats.requests;
    std::string work;
    while (true) {
      serve();
      if (receive_if_there(comm_, victim, tag_work, work))
        break;
      std::this_thread::yield();
    }
    if (work.empty()) {
      ++refusals;
      victim = (victim + 1) % size_;
      if (victim == rank_)
        victim = (victim + 1) % size_;
      continue;
    }
    refusals = 0;
    std::string results, result;
    for_each_frame(work, [&](std::size_t i, const std::string& in) {
      result.clear();
      c.evaluate_packed(in, result);
      append_frame(results, i, result);
      ++stats.imported;
      serve();
    });
    send(std::move(results), victim, tag_result);
  }

  // Own results back, then every rank done (answering requests with "none" meanwhile).
  while (outstanding > 0) {
    serve();
    std::this_thread::yield();
  }
  MPI_Request barrier;
  check(MPI_Ibarrier(comm_, &barrier), "MPI_Ibarrier");
  for (int done = 0; !done;) {
    serve();
    check(MPI_Test(&barrier, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (!done)
      std::this_thread::yield();
  }
  for (auto& s : sending)
    check(MPI_Wait(&s.first, MPI_STATUS_IGNORE), "MPI_Wait");
  return stats;
}

} // namespace cosmic::fe2
