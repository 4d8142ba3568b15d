// The messages of an MPI campaign (MPI builds only): a job's or an
// outcome's JSON text between rank 0 and a worker, and rank 0's stop with
// the exit code. Only each process's main thread calls these
// (MPI_THREAD_FUNNELED).
#pragma once

#ifdef SOILUNIT_HAVE_MPI

#include <mpi.h>

#include <chrono>
#include <string>
#include <thread>

namespace soilunit::mpi_messages {

enum Tag : int { kJob = 1, kOutcome = 2, kStop = 3 };

inline void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), int(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

/// The message `status` announced (by MPI_Probe or MPI_Iprobe).
inline std::string receive_announced(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(std::size_t(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

/// The next message from `from` (any tag); its tag in *tag. Waits by
/// polling with short sleeps: OpenMPI's blocking probe spins a core, which
/// an idle worker would take from the ranks computing beside it.
inline std::string receive_text(int from, int* tag) {
  MPI_Status status;
  for (int ready = 0;;) {
    MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &ready, &status);
    if (ready) break;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  *tag = status.MPI_TAG;
  return receive_announced(status);
}

}  // namespace soilunit::mpi_messages

#endif
