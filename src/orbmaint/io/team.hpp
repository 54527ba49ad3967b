// orbmaint/io/team.hpp: the processes that share one sweep (MPI ranks), seen through the few
// messages the sweep needs.
//
// The io library does not depend on MPI: a sweep run by one process has no Team (nullptr), and the
// orbmaint command supplies an MPI-backed Team when it is started by mpirun (apps/mpi_team.cpp).
// Rank 0 coordinates and writes; every other rank computes what rank 0 hands it.
#pragma once

#include <string>

namespace orbmaint::sweep {

class Team {
 public:
  virtual ~Team() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // A whole message of bytes to rank `to`, with a tag (blocking until it can be sent).
  virtual void send(int to, int tag, const std::string& bytes) = 0;
  // The next message from `from` (or any rank: -1) with any tag; sets from and tag. Waits without
  // spinning a core, so a coordinating rank costs next to nothing while the others compute.
  virtual std::string receive(int from, int& sender, int& tag) = 0;
  // Rank 0's value, on every rank (collective).
  virtual int broadcast(int value) = 0;
};

// Ends a rank other than 0 with `status` and nothing printed: rank 0 has reported the reason.
struct QuietExit {
  int status;
};

}  // namespace orbmaint::sweep
