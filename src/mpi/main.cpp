// mlsurf-mpi: `mlsurf reconstruct` across MPI ranks. Every rank reads the
// input and runs the reconstruction; the offsets' ε and the band's bricks
// are split between them (Band_sharing), and rank 0 writes the mesh, the
// same mesh as one process's.
#include <mlsurf/error.h>
#include <mlsurf/internal/peak_memory.h>
#include <mlsurf/io.h>

#include "cli/commands.h"

#include <mpi.h>
#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

const char* usage = R"(usage: mpirun -np K mlsurf-mpi reconstruct INPUT -o OUTPUT [options]

mlsurf reconstruct across K MPI ranks: each reads INPUT; the offsets'
epsilons and the band's bricks are split between them, each fitting its
bricks from the sites near them, and rank 0 writes OUTPUT, the mesh one
process gives, vertex for vertex. A rank runs
threads on the cores it is bound to, or where it is not bound (mpirun
--bind-to none), on the node's cores divided by the ranks there, unless
--threads or OMP_NUM_THREADS says otherwise. 'mlsurf-mpi reconstruct
--help' lists the options, the same as mlsurf reconstruct's.
)";

// MPI_Allgatherv of each rank's bytes; counts what this rank received.
class Exchange {
 public:
  explicit Exchange(int ranks) : ranks_(ranks) {}
  std::vector<char> all_gather(const std::vector<char>& mine) {
    if (mine.size() > std::size_t(INT_MAX))
      throw mlsurf::Error("a rank's share of the band is over 2 GiB, more than one MPI message carries: use more ranks");
    const int size = int(mine.size());
    std::vector<int> sizes(static_cast<std::size_t>(ranks_)), offsets(static_cast<std::size_t>(ranks_));
    MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    long long total = 0;
    for (int r = 0; r < ranks_; ++r) offsets[std::size_t(r)] = int(total), total += sizes[std::size_t(r)];
    if (total > INT_MAX)
      throw mlsurf::Error("the band's exchange is over 2 GiB, more than one MPI message carries: lower --resolution");
    std::vector<char> all(static_cast<std::size_t>(total));
    MPI_Allgatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
    received_ += std::size_t(total) - mine.size();
    return all;
  }
  std::size_t received() const { return received_; }

 private:
  int ranks_;
  std::size_t received_ = 0;
};

bool has_argument(int argc, char** argv, const char* name) {
  for (int i = 0; i < argc; ++i)
    if (!std::strcmp(argv[i], name) || !std::strncmp(argv[i], (std::string(name) + "=").c_str(), std::strlen(name) + 1))
      return true;
  return false;
}

// The threads of each rank, unless the user chose: the cores the rank is
// bound to (mpirun binds each rank to one core when it starts two or
// fewer), or where it is not bound, the node's cores shared among its ranks.
void share_the_cores(int argc, char** argv) {
  if (has_argument(argc, argv, "--threads") || std::getenv("OMP_NUM_THREADS")) return;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int on_node = 1;
  MPI_Comm_size(node, &on_node);
  MPI_Comm_free(&node);
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  cpu_set_t mask;
  const int bound = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : cores;
  omp_set_num_threads(bound < cores ? std::max(1, bound) : std::max(1, cores / on_node));
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (argc < 2 || std::strcmp(argv[1], "reconstruct")) {
    const bool asked = argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"));
    if (rank == 0) std::fputs(usage, asked ? stdout : stderr);
    if (rank == 0 && !asked && argc >= 2) std::fprintf(stderr, "mlsurf-mpi: unknown command '%s'\n", argv[1]);
    MPI_Finalize();
    return asked ? 0 : 2;
  }
  if (rank == 0) mlsurf::remove_unfinished_outputs_on_signals();  // the only rank that writes
  share_the_cores(argc - 2, argv + 2);
  Exchange exchange(ranks);
  mlsurf::cli::Process_role role;
  role.sharing.part = rank, role.sharing.parts = ranks;
  if (ranks > 1) role.sharing.all_gather = [&](const std::vector<char>& mine) { return exchange.all_gather(mine); };
  role.writes = rank == 0;
  bool reconstructed = false;  // else --help
  unsigned long long sites = 0, all_sites = 0;  // this rank's indexed sites, and the fit's
  role.finished = [&](const mlsurf::Reconstruction_report& report) {
    reconstructed = true;
    sites = report.part_sites ? report.part_sites : report.constraints;
    all_sites = report.constraints;
  };
  // Before any exchange the ranks agree whether all have read their
  // arguments and input: where one has not (a typo, a missing file), the
  // lowest such rank says why, once, and all exit with 1.
  bool agreed = false;
  auto agree = [&](bool failed) {
    int lowest = INT_MAX;
    const int mine = failed ? rank : INT_MAX;
    MPI_Allreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    agreed = true;
    return lowest;
  };
  struct Another_rank_failed {};
  role.ready = [&] {
    if (agree(false) != INT_MAX) throw Another_rank_failed{};
  };
  int code = 0;
  try {
    code = mlsurf::cli::reconstruct_command(argc - 2, argv + 2, role);
  } catch (const Another_rank_failed&) {
    MPI_Finalize();
    return 1;
  } catch (const std::exception& e) {
    const bool before_agreement = !agreed;
    if (!before_agreement || agree(true) == rank)
      std::fprintf(stderr, "mlsurf-mpi reconstruct: error%s: %s\n",
                   ranks > 1 ? (" on rank " + std::to_string(rank)).c_str() : "", e.what());
    std::fflush(stderr);
    if (before_agreement) {  // every rank is here or in the agreement: none waits in an exchange
      MPI_Finalize();
      return 1;
    }
    // Past the agreement, the other ranks may wait in an exchange this one will never join.
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (!reconstructed) {
    MPI_Finalize();
    return code;
  }
  // Each rank's peak, what it received and the sites it indexed, for the summary.
  constexpr int fields = 3;
  const unsigned long long mine[fields] = {mlsurf::peak_memory_bytes(), exchange.received(), sites};
  std::vector<unsigned long long> all(fields * std::size_t(ranks));
  MPI_Gather(mine, fields, MPI_UNSIGNED_LONG_LONG, all.data(), fields, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  if (rank == 0 && !has_argument(argc - 2, argv + 2, "--quiet")) {
    auto field = [&](int r, int f) { return double(all[fields * std::size_t(r) + std::size_t(f)]); };
    std::printf("ranks:       %d sharing the band; peak MiB per rank", ranks);
    for (int r = 0; r < ranks; ++r) std::printf(" %.0f", field(r, 0) / 1048576.0);
    std::printf("; received MiB per rank");
    for (int r = 0; r < ranks; ++r) std::printf(" %.1f", field(r, 1) / 1048576.0);
    double indexed = 0;
    for (int r = 0; r < ranks; ++r) indexed += field(r, 2);
    if (all_sites > 0)
      std::printf("; sites indexed %.2fx the fit's %llu (each rank its bricks' and their support's)", indexed / double(all_sites),
                  all_sites);
    std::printf("\n");
  }
  MPI_Finalize();
  return code;
}
