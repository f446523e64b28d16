#include "game/tune/mpi_tune.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "common/load_error.h"

#ifndef ESPLAB_WITH_MPI
#define ESPLAB_WITH_MPI 0
#endif
#if ESPLAB_WITH_MPI
// The C API only: Open MPI's deprecated C++ bindings (mpicxx.h) are not used, nor linked.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <thread>

#include "game/manoeuvres/track_library.h"
#endif

namespace game::tune::mpi {

bool built() { return ESPLAB_WITH_MPI != 0; }

bool launched() {
  // Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE; MPICH's hydra and Slurm's PMI set PMI_SIZE;
  // PMIx launchers (srun --mpi=pmix) PMIX_RANK.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#if !ESPLAB_WITH_MPI

Session::Session() {
  throw std::invalid_argument(
      "this esplab was built without MPI, so `mpirun esplab tune` would run one whole tune per rank into one "
      "folder: rebuild with libopenmpi-dev installed (CMake option ESPLAB_MPI), or run esplab tune without mpirun");
}
Session::~Session() = default;
std::string Session::shareSpecText(const std::function<std::string()>& read) { return read(); }
std::vector<int> Session::ranksThatFailed(bool) { return {}; }
RunBackend& Session::backend() { throw std::logic_error("no MPI"); }
void Session::finish(int) {}
int Session::serve(const TuneSpec&) { return 1; }

#else

namespace {

enum Tag : int { kTask = 1, kResult = 2, kQuit = 3 };
// What a result message carries besides outcomes.
enum ResultKind : std::uint8_t { kOutcomes = 0, kLoadError = 1, kOtherError = 2 };

// Bytes in, bytes out: the messages are small (a few values and labels), so plain packing beats
// MPI derived types. Doubles travel as their bits, so a value is the same on every rank.
class Packer {
 public:
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void u8(std::uint8_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    i64(std::int64_t(s.size()));
    raw(s.data(), s.size());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  void raw(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
  }
  std::vector<char> bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& b) : b_(b) {}
  std::int64_t i64() { return get<std::int64_t>(); }
  std::uint8_t u8() { return get<std::uint8_t>(); }
  double f64() { return get<double>(); }
  std::string str() {
    const std::size_t n = std::size_t(i64());
    need(n);
    std::string s(b_.data() + at_, n);
    at_ += n;
    return s;
  }

 private:
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  void need(std::size_t n) const {
    if (at_ + n > b_.size()) throw std::runtime_error("MPI tune: a message ended early (ranks of different builds?)");
  }
  const std::vector<char>& b_;
  std::size_t at_ = 0;
};

void send(const Packer& p, int to, Tag tag) {
  MPI_Send(p.bytes().data(), int(p.bytes().size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// Waits for a message from `from` (MPI_ANY_SOURCE too) with `tag` (MPI_ANY_TAG too), sleeping
// between polls rather than spinning in MPI_Recv. Returns false, with nothing received, as soon
// as `stop` is set (nullptr: waits for the message).
bool receive(int from, int tag, std::vector<char>& bytes, MPI_Status& status, const std::atomic<bool>* stop) {
  for (;;) {
    int flag = 0;
    MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    if (stop && stop->load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  bytes.resize(std::size_t(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

// Rank 0's backend: each worker rank runs one task at a time; rank 0 hands out the next task as
// a result comes back, so a long run does not hold up the others.
class MpiBackend : public RunBackend {
 public:
  explicit MpiBackend(int size) : in_flight_(std::size_t(size), -1) {}

  bool run(const RunBatch& batch, std::vector<std::vector<RunOutcome>>& out, const std::atomic<bool>* stop) override {
    drain();  // a batch given up by a stop leaves nothing behind for this one
    out.assign(batch.tasks, {});
    std::size_t next = 0;
    std::exception_ptr error;
    for (;;) {
      const bool stopping = stop && stop->load();
      for (std::size_t w = 1; w < in_flight_.size() && next < batch.tasks && !stopping && !error; ++w) {
        if (in_flight_[w] >= 0) continue;
        Packer p;
        p.i64(int(batch.list));
        p.i64(std::int64_t(batch.values ? batch.values->size() : 0));
        if (batch.values)
          for (double v : *batch.values) p.f64(v);
        p.i64(std::int64_t(next));
        send(p, int(w), kTask);
        in_flight_[w] = std::int64_t(next++);
      }
      // A stop does not wait for the runs in flight (mpirun kills every rank a second after
      // Ctrl-C): the tune writes its folder now; finish() collects them before the ranks quit.
      if (stopping) return false;
      if (busy() == 0) break;
      std::vector<char> bytes;
      MPI_Status st;
      if (!receive(MPI_ANY_SOURCE, kResult, bytes, st, stop)) continue;  // stopped: returns above
      const std::exception_ptr e = take(bytes, st.MPI_SOURCE, &out);
      if (e && !error) error = e;
    }
    if (error) std::rethrow_exception(error);
    return next == batch.tasks;
  }

  std::string describe() const override {
    return std::to_string(in_flight_.size() - 1) + " MPI worker rank" + (in_flight_.size() == 2 ? "" : "s");
  }

  // Collects the results of tasks still in flight (after a stop), discarding them.
  void drain() {
    while (busy() > 0) {
      std::vector<char> bytes;
      MPI_Status st;
      receive(MPI_ANY_SOURCE, kResult, bytes, st, nullptr);
      take(bytes, st.MPI_SOURCE, nullptr);
    }
  }

 private:
  std::size_t busy() const {
    std::size_t n = 0;
    for (std::int64_t t : in_flight_) n += t >= 0;
    return n;
  }

  // Stores a result message in out[task] (out null: discards it); returns the task's exception.
  std::exception_ptr take(const std::vector<char>& bytes, int from, std::vector<std::vector<RunOutcome>>* out) {
    in_flight_.at(std::size_t(from)) = -1;
    Unpacker u(bytes);
    const std::size_t task = std::size_t(u.i64());
    const std::uint8_t kind = u.u8();
    if (kind == kLoadError) {
      std::string file = u.str(), where = u.str(), reason = u.str();
      return std::make_exception_ptr(esplab::LoadError(std::move(file), std::move(where), std::move(reason)));
    }
    if (kind != kOutcomes)
      return std::make_exception_ptr(std::runtime_error("MPI rank " + std::to_string(from) + ": " + u.str()));
    std::vector<RunOutcome> outcomes(std::size_t(u.i64()));
    for (RunOutcome& o : outcomes) {
      o.label = u.str();
      o.failure = u.str();
      o.value = u.f64();
    }
    if (out) out->at(task) = std::move(outcomes);
    return nullptr;
  }

  std::vector<std::int64_t> in_flight_;  // per rank: its task in flight, -1 idle (rank 0 unused)
};

}  // namespace

Session::Session() {
  int provided = 0;
  // Only the main thread calls MPI (a worker rank runs one task at a time on it).
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (rank_ == 0) backend_ = std::make_unique<MpiBackend>(size_);
}

Session::~Session() {
  if (rank_ == 0 && !finished_) finish(1);
  MPI_Finalize();
}

std::string Session::shareSpecText(const std::function<std::string()>& read) {
  std::string text;
  std::exception_ptr error;
  int ok = 1;
  if (rank_ == 0) {
    try {
      text = read();
    } catch (...) {
      error = std::current_exception();
      ok = 0;
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) {
    if (error) std::rethrow_exception(error);
    throw esplab::LoadError("", "", "MPI rank 0 could not read the spec");
  }
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(std::size_t(n));
  MPI_Bcast(text.data(), int(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return text;
}

std::vector<int> Session::ranksThatFailed(bool ok) {
  int mine = ok ? 1 : 0;
  std::vector<int> all(std::size_t(size_), 0);
  MPI_Allgather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> failed;
  for (int r = 0; r < size_; ++r)
    if (!all[std::size_t(r)]) failed.push_back(r);
  // Every rank sees the same list and ends now: no worker will serve, so none waits for a quit.
  if (!failed.empty()) finished_ = true;
  return failed;
}

RunBackend& Session::backend() {
  if (!backend_) throw std::logic_error("MPI tune: only rank 0 has the backend");
  return *backend_;
}

void Session::finish(int exit_code) {
  if (rank_ != 0 || finished_) return;
  finished_ = true;
  static_cast<MpiBackend&>(*backend_).drain();
  Packer p;
  p.i64(exit_code);
  for (int w = 1; w < size_; ++w) send(p, w, kQuit);
}

int Session::serve(const TuneSpec& spec) {
  EvaluatorSettings es;
  es.jobs = 1;
  TrackLibrary library;
  Evaluator evaluator(spec, es, library);
  std::vector<double> mode_values;  // the candidate the cached mode is for
  std::shared_ptr<const esp::ModeSettings> mode = std::make_shared<const esp::ModeSettings>(spec.base);
  for (;;) {
    std::vector<char> bytes;
    MPI_Status st;
    receive(0, MPI_ANY_TAG, bytes, st, nullptr);
    Unpacker u(bytes);
    if (st.MPI_TAG == kQuit) return int(u.i64());
    const RunList list = RunList(u.i64());
    std::vector<double> values(std::size_t(u.i64()));
    for (double& v : values) v = u.f64();
    const std::size_t task = std::size_t(u.i64());
    Packer p;
    p.i64(std::int64_t(task));
    try {
      if (values != mode_values) {
        // Rank 0 sends a task only for a candidate whose mode it built, so this does not throw
        // on a mode rule; a throw still reaches rank 0 as the task's error.
        mode = std::make_shared<const esp::ModeSettings>(values.empty() ? spec.base : evaluator.candidateMode(values));
        mode_values = values;
      }
      const std::vector<RunOutcome> outcomes = evaluator.runTask(list, mode, task);
      p.u8(kOutcomes);
      p.i64(std::int64_t(outcomes.size()));
      for (const RunOutcome& o : outcomes) {
        p.str(o.label);
        p.str(o.failure);
        p.f64(o.value);
      }
    } catch (const esplab::LoadError& e) {
      p = Packer();
      p.i64(std::int64_t(task));
      p.u8(kLoadError);
      p.str(e.file());
      p.str(e.where());
      p.str(e.reason());
    } catch (const std::exception& e) {
      p = Packer();
      p.i64(std::int64_t(task));
      p.u8(kOtherError);
      p.str(e.what());
    }
    send(p, 0, kResult);
  }
}

#endif

}  // namespace game::tune::mpi
