#pragma once
// The distributed engine behind one small interface, so that nothing else includes mpi.h.
// A Comm is a group of ranks (processes) that run the same program on the same input: each
// rank knows its number and the group's size, and the ranks exchange byte blobs (allgather,
// gather to rank 0) and meet at barriers. Under mpirun (and in a build with MPI, the CMake
// option ALA_MPI) it is MPI_COMM_WORLD through the MPI C API; otherwise it is one rank, whose
// collectives return at once what it gave them, so a program written against Comm behaves as
// a single process does. The time spent inside the collectives (waiting for the slowest rank
// included) is summed in seconds(), for the statistics.
//
// Every collective must be called by every rank, in the same order (as in MPI).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/core/byte_stream.h"

namespace framework {

using Bytes = std::vector<std::byte>;

// [begin, end) of a count split over ranks.
struct IndexRange {
  std::int64_t begin = 0, end = 0;
  std::int64_t size() const { return end - begin; }
};

class Comm {
 public:
  // One rank, no MPI (what a program started without mpirun, or built without MPI, gets).
  Comm() = default;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool isRoot() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  // Every rank's blob, in rank order, on every rank.
  std::vector<Bytes> allgather(std::span<const std::byte> mine) const;
  // Every rank's blob, in rank order, on rank 0; the other ranks get an empty vector.
  std::vector<Bytes> gather(std::span<const std::byte> mine) const;
  void barrier() const;
  // Ends every rank of the group with this status (MPI_Abort); one rank: std::exit.
  [[noreturn]] void abort(int status) const;

  // The contiguous share of [0, count) that this rank takes: `count` split in whole blocks of
  // `block` items (the last block may be short), the blocks dealt in order so that the ranks'
  // ranges, concatenated in rank order, are [0, count) again.
  IndexRange share(std::int64_t count, std::int64_t block = 1) const {
    return shareOf(rank_, size_, count, block);
  }
  // The share of `rank` in a group of `size` ranks.
  static IndexRange shareOf(int rank, int size, std::int64_t count, std::int64_t block = 1);

  // Seconds spent in this Comm's collectives so far, and how many were called.
  double seconds() const { return seconds_; }
  std::uint64_t collectives() const { return collectives_; }

 private:
  friend class MpiSession;
  // allgather (all) or gather: timed, one rank or MPI.
  std::vector<Bytes> exchange(std::span<const std::byte> mine, bool all) const;
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
  mutable double seconds_ = 0;
  mutable std::uint64_t collectives_ = 0;
};

// Initialises MPI when the program was started by mpirun (and MPI is built in), finalises it
// when destroyed; world() is the group of all ranks, or one rank without mpirun.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  const Comm& world() const { return world_; }

  // Whether this build has MPI (the CMake option ALA_MPI).
  static bool builtWithMpi();
  // Whether the environment says an MPI launcher (mpirun, mpiexec, srun) started this process
  // as one of several ranks: the Open MPI, PMIx, PMI and Slurm variables.
  static bool launchedAsRanks();
  // The number of ranks the launcher started (0 when none says).
  static int launcherSize();
  // The message for a build without MPI asked for several ranks.
  static std::string noMpiMessage();

 private:
  Comm world_;
  bool initialised_ = false;
};

// Blobs are written and read with framework/core/byte_stream.h (ByteWriter, ByteReader).

// For work split by index: each rank has filled its share comm.share(count, block) of every
// vector in `values` (each of `count` elements); afterwards every rank holds every rank's share,
// in place: the vectors one process fills alone. One rank: nothing to do.
template <typename... T>
void joinShares(const Comm& comm, std::int64_t count, std::int64_t block, std::vector<T>&... values) {
  static_assert((std::is_trivially_copyable_v<T> && ...), "shares travel between ranks as bytes");
  if (!comm.distributed()) return;
  const IndexRange mine = comm.share(count, block);
  ByteWriter out;
  (out.putVector(std::span<const T>(values.data() + mine.begin, static_cast<std::size_t>(mine.size()))), ...);
  std::vector<Bytes> all = comm.allgather(out.bytes());
  for (int r = 0; r < comm.size(); ++r) {
    const IndexRange theirs = Comm::shareOf(r, comm.size(), count, block);
    ByteReader in(all[static_cast<std::size_t>(r)]);
    auto take = [&](auto& into) {
      using V = typename std::decay_t<decltype(into)>::value_type;
      const std::vector<V> part = in.template getVector<V>();
      if (static_cast<std::int64_t>(part.size()) != theirs.size() ||
          static_cast<std::int64_t>(into.size()) != count)
        in.fail("rank " + std::to_string(r) + " sent a share of another size");
      std::copy(part.begin(), part.end(), into.begin() + theirs.begin);
    };
    (take(values), ...);
    all[static_cast<std::size_t>(r)] = Bytes();
  }
}

}  // namespace framework
