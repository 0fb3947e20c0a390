#pragma once
// Point-to-point messages over MPI without a collective in the steady state: sends
// are MPI_Isend from buffers kept until they complete, receives a matched probe
// (MPI_Improbe) then MPI_Mrecv of exactly the probed bytes. One thread per process
// calls it (MPI_THREAD_SERIALIZED). The startup broadcast is the only collective.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <list>
#include <optional>
#include <string>

namespace ho2 {

// MPI_Init_thread / MPI_Finalize around one distributed run.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  const std::string& host() const { return host_; }
  // Rank 0's `bytes` to every rank (startup only).
  void broadcast(std::string& bytes) const;

 private:
  int rank_ = 0, size_ = 1;
  std::string host_;
};

struct Received {
  int source = 0;
  std::string bytes;
};

class Mailbox {
 public:
  void send(int destination, std::string bytes);
  // The next message that has arrived from any rank, if any.
  std::optional<Received> poll();
  // Frees the buffers of sends that completed; true when none is pending.
  bool progress();
  std::size_t pending() const { return pending_.size(); }
  // Waits for pending sends until `deadline`; true when all completed.
  bool flush(std::chrono::steady_clock::time_point deadline);

 private:
  struct Pending {
    std::string bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;  // a list: a buffer never moves while MPI holds it
};

}  // namespace ho2
