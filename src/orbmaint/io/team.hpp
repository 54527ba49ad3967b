// orbmaint/io/team.hpp: the processes that share one sweep (MPI ranks), seen through the few
// messages the sweep needs.
//
// The io library does not depend on MPI: a sweep run by one process has no Team (nullptr), and the
// orbmaint command supplies an MPI-backed Team when it is started by mpirun (apps/mpi_team.cpp).
// Rank 0 coordinates and writes, and computes on a thread of its own beside; every other rank
// computes what rank 0 hands it.
#pragma once

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

namespace orbmaint::sweep {

class Team {
 public:
  virtual ~Team() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // A whole message of bytes to rank `to`, with a tag (blocking until it can be sent).
  virtual void send(int to, int tag, const std::string& bytes) = 0;
  // The next message from `from` (or any rank: -1), if one has arrived: sets sender, tag and bytes
  // and returns true; false at once otherwise.
  virtual bool poll(int from, int& sender, int& tag, std::string& bytes) = 0;
  // Rank 0's value, on every rank (collective).
  virtual int broadcast(int value) = 0;

  // Waits for the next message from `from` (-1: any) without spinning a core: polls with pauses
  // that grow to 2 ms, which is all a hand-over can wait (a batch takes far longer).
  std::string receive(int from, int& sender, int& tag);
};

// Ends a rank other than 0 with status 0 and nothing printed: rank 0 reports, and its exit
// status is the job's.
struct QuietExit {};

inline std::string Team::receive(int from, int& sender, int& tag) {
  std::string bytes;
  auto pause = std::chrono::microseconds(20);
  while (!poll(from, sender, tag, bytes)) {
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
  return bytes;
}

}  // namespace orbmaint::sweep
