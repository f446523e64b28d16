#pragma once
// `mpirun -np N esplab tune SPEC`: rank 0 runs the tune exactly as a local run (the same NLopt
// stages, seeds and journal), and its evaluations' runs go to ranks 1..N-1 through MpiBackend,
// one more RunBackend beside the thread pool; every other rank serves runs until rank 0 is done.
// A run is deterministic and lands in its task's slot, so the tune's evaluations, best point and
// mode file equal a local run's byte for byte (wall times aside).
//
// The protocol (point to point on MPI_COMM_WORLD, rank 0 <-> each worker):
//   rank 0's spec text      MPI_Bcast to every rank, which parses it itself (a bad spec fails
//                           on every rank alike: each exits 2, none waits for another)
//   task   0 -> k           (run list, candidate values, task index)
//   result k -> 0           (task index, each metric's value or failure; or the exception)
//   quit   0 -> k           (the exit code every rank returns)
// Idle ranks poll with a 1 ms sleep instead of blocking in MPI_Recv, which spins a core in Open
// MPI: on a machine with as many ranks as cores, a waiting rank would slow the working ones.
//
// MPI stays in this file pair and game/tune/mpi_tune.cpp (no MPI header in this one): built
// without MPI (ESPLAB_WITH_MPI=0), launched() still sees mpirun and start() refuses, so N copies
// of a local tune never write one folder.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "game/tune/evaluate.h"
#include "game/tune/spec.h"

namespace game::tune::mpi {

// This esplab was built with MPI (CMake found it; option ESPLAB_MPI).
bool built();
// Started by an MPI launcher (mpirun / mpiexec: OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set).
bool launched();

class Session {
 public:
  // MPI_Init; throws std::invalid_argument when built without MPI. Call only when launched().
  Session();
  ~Session();  // rank 0: tells workers still waiting to quit (exit 1); then MPI_Finalize
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // The spec text every rank parses: rank 0 calls `read` (its file or DIR/spec.json) and sends
  // the text to the others. When `read` throws on rank 0 it rethrows there, and the others get
  // an esplab::LoadError naming rank 0 (they exit 2 quietly, rank 0 prints the reason).
  std::string shareSpecText(const std::function<std::string()>& read);
  // After each rank parsed the spec (`ok` false: it threw): the ranks whose parse failed, the
  // same list on every rank, so a spec that loads on rank 0 but not elsewhere (a data file
  // missing on one node) ends every rank instead of leaving rank 0 waiting.
  std::vector<int> ranksThatFailed(bool ok);

  // Rank 0: the backend that sends an evaluation's runs to ranks 1..N-1.
  RunBackend& backend();
  // Rank 0: every worker returns `exit_code` (once; the destructor sends 1 if never called).
  void finish(int exit_code);
  // Ranks > 0: run tasks for rank 0 until it says quit; returns the exit code it sent.
  int serve(const TuneSpec& spec);

 private:
  int rank_ = 0, size_ = 1;
  bool finished_ = false;
  std::unique_ptr<RunBackend> backend_;
};

}  // namespace game::tune::mpi
