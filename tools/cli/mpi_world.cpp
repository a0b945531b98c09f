// MPI_Init only under a launcher, so that a plain run never starts MPI's runtime (mpi_world.hpp).
#include "mpi_world.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "pushgn/types.hpp"  // Error

#ifdef PUSHGN_WITH_MPI
// The C API only: Open MPI and MPICH would otherwise pull in their deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace pushgn::cli {
namespace {

#ifdef PUSHGN_WITH_MPI
bool g_joined = false;  // this process called MPI_Init
#endif

// Launchers set these for their processes: Open MPI's mpirun, PMIx (srun --mpi=pmix, mpirun of
// Open MPI 4 and 5), PMI-1/2 (MPICH's hydra, srun --mpi=pmi2).
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

}  // namespace

bool mpi_built() {
#ifdef PUSHGN_WITH_MPI
  return true;
#else
  return false;
#endif
}

void mpi_start(int& argc, char**& argv) {
#ifdef PUSHGN_WITH_MPI
  if (!launched_by_mpi()) return;
  MPI_Init(&argc, &argv);
  g_joined = true;
#else
  (void)argc;
  (void)argv;
  if (launched_by_mpi() && std::getenv("PUSHGN_IGNORE_MPI") == nullptr) {
    std::fprintf(stderr,
                 "pushgn: started by an MPI launcher, but this build has no MPI: every rank would do the whole "
                 "work (rebuild with MPI, docs/cluster.md; PUSHGN_IGNORE_MPI=1 runs anyway)\n");
    std::exit(2);
  }
#endif
}

void mpi_finish() {
#ifdef PUSHGN_WITH_MPI
  if (g_joined) MPI_Finalize();
  g_joined = false;
#endif
}

MpiWorld mpi_world() {
  MpiWorld w;
#ifdef PUSHGN_WITH_MPI
  if (g_joined) {
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  }
#endif
  return w;
}

bool mpi_all_ok(bool ok) {
#ifdef PUSHGN_WITH_MPI
  if (!g_joined) return ok;
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return all == 1;
#else
  return ok;
#endif
}

void mpi_send(int to, std::span<const double> values) {
#ifdef PUSHGN_WITH_MPI
  if (!g_joined) throw Error("mpi: send outside an MPI job");
  if (values.size() > 0x7FFFFFFFu) throw Error("mpi: a message over 2^31 - 1 values");  // MPI counts are int
  MPI_Send(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, to, 0, MPI_COMM_WORLD);
#else
  (void)to, (void)values;
  throw Error("mpi: this build has no MPI");
#endif
}

void mpi_receive(int from, std::span<double> values) {
#ifdef PUSHGN_WITH_MPI
  if (!g_joined) throw Error("mpi: receive outside an MPI job");
  if (values.size() > 0x7FFFFFFFu) throw Error("mpi: a message over 2^31 - 1 values");
  const int count = static_cast<int>(values.size());
  MPI_Status status;
  MPI_Recv(values.data(), count, MPI_DOUBLE, from, 0, MPI_COMM_WORLD, &status);
  int got = 0;
  MPI_Get_count(&status, MPI_DOUBLE, &got);
  if (got != count) {
    throw Error("mpi: rank " + std::to_string(from) + " sent " + std::to_string(got) + " values, " +
                std::to_string(count) + " expected");
  }
#else
  (void)from, (void)values;
  throw Error("mpi: this build has no MPI");
#endif
}

void mpi_send_text(int to, const std::string& text) {
#ifdef PUSHGN_WITH_MPI
  if (!g_joined) throw Error("mpi: send outside an MPI job");
  if (text.size() > 0x7FFFFFFFu) throw Error("mpi: a text message over 2 GiB");
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, 1, MPI_COMM_WORLD);
#else
  (void)to, (void)text;
  throw Error("mpi: this build has no MPI");
#endif
}

std::string mpi_receive_text(int from) {
#ifdef PUSHGN_WITH_MPI
  if (!g_joined) throw Error("mpi: receive outside an MPI job");
  MPI_Status status;
  MPI_Probe(from, 1, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, from, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
#else
  (void)from;
  throw Error("mpi: this build has no MPI");
#endif
}

void mpi_abort(int code) {
#ifdef PUSHGN_WITH_MPI
  if (g_joined) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace pushgn::cli
