#include "framework/distributed/comm.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdlib>

#if ALA_HAVE_MPI
// The C API only: the C++ bindings are deprecated (MPI-2.2) and gone from MPI-3.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace framework {

namespace {
// Seconds spent in a collective, added to the Comm's total when the scope ends.
class CommTimer {
 public:
  CommTimer(double& total, std::uint64_t& calls) : total_(total), start_(std::chrono::steady_clock::now()) {
    ++calls;
  }
  ~CommTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

// The first of these environment variables that holds a positive integer, else 0.
int envInt(std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const char* v = std::getenv(name);
    if (!v || !*v) continue;
    char* end = nullptr;
    long n = std::strtol(v, &end, 10);
    if (end && *end == '\0' && n > 0 && n < INT_MAX) return static_cast<int>(n);
  }
  return 0;
}

#if ALA_HAVE_MPI
void check(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw std::runtime_error(std::string(call) +
                           " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

// MPI_Allgatherv to every rank (all) or MPI_Gatherv to rank 0: the one call both the blobs'
// sizes and their bytes go through.
void collect(const void* send, int count, MPI_Datatype type, void* receive, const int* counts,
             const int* displacements, bool all) {
  if (all)
    check(MPI_Allgatherv(send, count, type, receive, counts, displacements, type, MPI_COMM_WORLD),
          "MPI_Allgatherv");
  else
    check(MPI_Gatherv(send, count, type, receive, counts, displacements, type, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
}

// Blobs of any size move in rounds whose counts and displacements fit MPI's int.
std::vector<Bytes> exchangeBlobs(std::span<const std::byte> mine, int rank, int size, bool all) {
  const bool receives = all || rank == 0;
  const std::size_t ranks = static_cast<std::size_t>(size);
  std::vector<int> counts(ranks), displacements(ranks);
  // The sizes first: one value per rank.
  std::uint64_t ownSize = mine.size();
  std::vector<std::uint64_t> sizes(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    counts[r] = 1;
    displacements[r] = static_cast<int>(r);
  }
  collect(&ownSize, 1, MPI_UINT64_T, sizes.data(), counts.data(), displacements.data(), all);
  // Rank 0 knows every size after the gather; the others need the number of rounds.
  const std::uint64_t chunk = static_cast<std::uint64_t>(INT_MAX / size);
  std::uint64_t rounds = 0;
  if (receives)
    for (std::uint64_t s : sizes) rounds = std::max(rounds, (s + chunk - 1) / chunk);
  if (!all) check(MPI_Bcast(&rounds, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::vector<Bytes> out(receives ? ranks : 0);
  for (std::size_t r = 0; r < out.size(); ++r) out[r].resize(sizes[r]);
  Bytes buffer;
  for (std::uint64_t round = 0; round < rounds; ++round) {
    const std::uint64_t from = round * chunk;
    const int send = static_cast<int>(ownSize > from ? std::min(chunk, ownSize - from) : 0);
    int total = 0;
    if (receives) {
      for (std::size_t r = 0; r < ranks; ++r) {
        counts[r] = static_cast<int>(sizes[r] > from ? std::min(chunk, sizes[r] - from) : 0);
        displacements[r] = total;
        total += counts[r];
      }
      buffer.resize(static_cast<std::size_t>(total));
    }
    const void* sendData = send > 0 ? static_cast<const void*>(mine.data() + from) : nullptr;
    collect(sendData, send, MPI_BYTE, buffer.data(), counts.data(), displacements.data(), all);
    for (std::size_t r = 0; r < out.size(); ++r)
      if (counts[r] > 0)
        std::copy_n(buffer.data() + displacements[r], counts[r],
                    out[r].data() + static_cast<std::ptrdiff_t>(from));
  }
  return out;
}
#endif
}  // namespace

std::vector<Bytes> Comm::allgather(std::span<const std::byte> mine) const { return exchange(mine, true); }

std::vector<Bytes> Comm::gather(std::span<const std::byte> mine) const { return exchange(mine, false); }

std::vector<Bytes> Comm::exchange(std::span<const std::byte> mine, bool all) const {
  CommTimer timer(seconds_, collectives_);
#if ALA_HAVE_MPI
  if (mpi_) return exchangeBlobs(mine, rank_, size_, all);
#else
  (void)all;
#endif
  return {Bytes(mine.begin(), mine.end())};
}

void Comm::barrier() const {
  CommTimer timer(seconds_, collectives_);
#if ALA_HAVE_MPI
  if (mpi_) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
#endif
}

void Comm::abort(int status) const {
#if ALA_HAVE_MPI
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

IndexRange Comm::shareOf(int rank, int size, std::int64_t count, std::int64_t block) {
  if (count <= 0) return {};
  block = std::max<std::int64_t>(1, block);
  const std::int64_t blocks = (count + block - 1) / block;
  // The first (blocks % size) ranks take one block more.
  const std::int64_t base = blocks / size, extra = blocks % size;
  const std::int64_t first = rank * base + std::min<std::int64_t>(rank, extra);
  const std::int64_t n = base + (rank < extra ? 1 : 0);
  return {std::min(count, first * block), std::min(count, (first + n) * block)};
}

MpiSession::MpiSession(int& argc, char**& argv) {
#if ALA_HAVE_MPI
  if (!launchedAsRanks()) return;
  check(MPI_Init(&argc, &argv), "MPI_Init");
  initialised_ = true;
  world_.mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world_.size_);
  // Errors come back as statuses, which check() turns into exceptions naming the call.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
#else
  (void)argc;
  (void)argv;
#endif
}

MpiSession::~MpiSession() {
#if ALA_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
}

bool MpiSession::builtWithMpi() {
#if ALA_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool MpiSession::launchedAsRanks() {
  return launcherSize() > 0 || std::getenv("OMPI_COMM_WORLD_RANK") || std::getenv("PMIX_RANK") ||
         std::getenv("PMI_RANK");
}

int MpiSession::launcherSize() { return envInt({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}); }

std::string MpiSession::noMpiMessage() {
  return "this build of ala has no MPI (configured with -DALA_MPI=OFF, or MPI was not found): it runs as "
         "one process; run it without mpirun, or rebuild with Open MPI (libopenmpi-dev) installed";
}

}  // namespace framework
