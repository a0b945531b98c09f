// The MPI job a command runs in (docs/cluster.md): its rank and size, 0 and 1 without MPI. pushgn
// joins a job only when a launcher started it (mpirun, srun): a plain `pushgn ...` never touches
// MPI, in a build with or without it. Private to the CLI; the runtime never links MPI.
#pragma once

#include <span>
#include <string>

namespace pushgn::cli {

struct MpiWorld {
  int rank = 0, size = 1;
  bool active() const { return size > 1; }
};

// Joins the job if a launcher started this process (MPI_Init); call once, first thing in main.
void mpi_start(int& argc, char**& argv);
// Leaves the job (MPI_Finalize) if joined.
void mpi_finish();
// This process's rank and the job's size.
MpiWorld mpi_world();
// Waits for every rank and tells whether every rank passed `ok` (a collective: all ranks call it).
bool mpi_all_ok(bool ok);
// Sends `values` to rank `to` (blocking until the receiver takes them or MPI buffers them).
void mpi_send(int to, std::span<const double> values);
// Receives exactly values.size() values from rank `from`; throws Error on a message of another size.
void mpi_receive(int from, std::span<double> values);
// Sends a text message to rank `to` (at most 2^31 - 1 bytes).
void mpi_send_text(int to, const std::string& text);
// Receives the next text message from rank `from`, whatever its length.
std::string mpi_receive_text(int from);
// Stops the whole job after a rank's fatal error, so that no rank waits forever for it.
[[noreturn]] void mpi_abort(int code);
// Whether this build can join MPI jobs.
bool mpi_built();

}  // namespace pushgn::cli
