// Ranks of an MPI job (ranks.hpp): the one file that calls MPI.
#include "tactigrasp/core/ranks.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "tactigrasp/core/error.hpp"

#ifdef TG_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API alone (MPI's C++ bindings are deprecated and not linked)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace tg {

namespace {

#ifdef TG_HAVE_MPI
// Set by the launchers in every process they start: Open MPI's mpirun, PMIx (srun
// --mpi=pmix, Open MPI 5), PMI-1/2 (MPICH's launchers, srun --mpi=pmi2).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
#else
// The job's size as the launcher says it (1 where it does not say).
int launched_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(v)) return std::atoi(n);
  return 1;
}
#endif

#ifdef TG_HAVE_MPI
constexpr int kResultTag = 17;

bool mpi_running() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized && !finalized;
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}
#endif

}  // namespace

#ifdef TG_HAVE_MPI

struct ResultStream::Pending {
  std::string message;  // the item, then the result
  MPI_Request request = MPI_REQUEST_NULL;
};

Ranks Ranks::of_job() {
  Ranks r;
  if (mpi_running()) {
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size_);
  }
  return r;
}

std::string Ranks::broadcast(std::string bytes) const {
  if (size_ == 1) return bytes;
  std::uint64_t n = bytes.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcast");
  bytes.resize(n);
  check(MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD), "broadcast");
  return bytes;
}

std::vector<std::string> Ranks::gather(const std::string& bytes) const {
  if (size_ == 1) return {bytes};
  const int n = static_cast<int>(bytes.size());
  std::vector<int> sizes(root() ? size_ : 0), offsets(sizes.size());
  check(MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "gather");
  std::string all;
  if (root()) {
    std::size_t total = 0;
    for (int r = 0; r < size_; ++r) offsets[r] = static_cast<int>(total), total += sizes[r];
    all.resize(total);
  }
  check(MPI_Gatherv(bytes.data(), n, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD),
        "gather");
  std::vector<std::string> out;
  for (int r = 0; r < static_cast<int>(sizes.size()); ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

ResultStream::ResultStream(const Ranks& ranks, std::size_t expected) : ranks_(ranks), expected_(expected) {}

// Sends still in flight at destruction belong to a failed run (MpiSession::fail aborts
// the job): their buffers are left to it rather than freed under MPI.
ResultStream::~ResultStream() {
  for (auto& p : pending_)
    if (p->request != MPI_REQUEST_NULL) p.release();
}

void ResultStream::send(std::uint64_t item, std::string bytes) {
  auto p = std::make_unique<Pending>();
  p->message.resize(sizeof item);
  std::memcpy(p->message.data(), &item, sizeof item);
  p->message += bytes;
  const std::lock_guard lock(mutex_);
  check(MPI_Isend(p->message.data(), static_cast<int>(p->message.size()), MPI_BYTE, 0, kResultTag, MPI_COMM_WORLD,
                  &p->request),
        "send");
  pending_.push_back(std::move(p));
  reap(false);
}

void ResultStream::reap(bool wait) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    if (wait) check(MPI_Wait(&(*it)->request, MPI_STATUS_IGNORE), "send"), done = 1;
    else check(MPI_Test(&(*it)->request, &done, MPI_STATUS_IGNORE), "send");
    it = done ? pending_.erase(it) : std::next(it);
  }
}

void ResultStream::poll(const Sink& sink) {
  if (ranks_.size() == 1) return;
  const std::lock_guard lock(mutex_);
  for (;;) {
    int arrived = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &arrived, &status), "probe");
    if (!arrived) return;
    int n = 0;
    MPI_Get_count(&status, MPI_BYTE, &n);
    std::string message(static_cast<std::size_t>(n), '\0');
    check(MPI_Recv(message.data(), n, MPI_BYTE, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "receive");
    std::uint64_t item = 0;
    if (message.size() < sizeof item) throw Error("MPI: a result without its item");
    std::memcpy(&item, message.data(), sizeof item);
    ++received_;
    sink(item, message.substr(sizeof item));
  }
}

void ResultStream::finish(const Sink& sink) {
  if (ranks_.size() == 1) return;
  if (!ranks_.root()) {
    const std::lock_guard lock(mutex_);
    reap(true);
    return;
  }
  // A short sleep between probes: a blocking receive would spin a core the other ranks need.
  for (poll(sink); received_ < expected_; poll(sink))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // Any thread may send or probe (ResultStream serialises the calls).
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  started_ = true;
  if (provided < MPI_THREAD_SERIALIZED) throw Error("MPI: the library offers no MPI_THREAD_SERIALIZED");
}

MpiSession::~MpiSession() {
  if (started_) MPI_Finalize();
}

int MpiSession::fail(int code) const {
  if (Ranks::of_job().size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
  return code;
}

#else  // one process: every exchange is the identity

struct ResultStream::Pending {};

Ranks Ranks::of_job() { return {}; }
std::string Ranks::broadcast(std::string bytes) const { return bytes; }
std::vector<std::string> Ranks::gather(const std::string& bytes) const { return {bytes}; }
ResultStream::ResultStream(const Ranks& ranks, std::size_t expected) : ranks_(ranks), expected_(expected) {}
ResultStream::~ResultStream() = default;
void ResultStream::send(std::uint64_t, std::string) {}
void ResultStream::reap(bool) {}
void ResultStream::poll(const Sink&) {}
void ResultStream::finish(const Sink&) {}

MpiSession::MpiSession(int&, char**&) {
  if (launched_size() > 1)
    throw Error("started by an MPI launcher, but this tactigrasp was built without MPI (install libopenmpi-dev and "
                "reconfigure); run it without mpirun");
}
MpiSession::~MpiSession() = default;
int MpiSession::fail(int code) const { return code; }

#endif

}  // namespace tg

namespace tg {

ResultCommitter::ResultCommitter(const Ranks& ranks, std::size_t expected, ResultStream::Sink own,
                                 ResultStream::Sink received)
    : root_(ranks.root()), stream_(ranks, expected), own_(std::move(own)), received_(std::move(received)) {}

void ResultCommitter::deliver(std::uint64_t item, std::string bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    if (!root_) {
      stream_.send(item, std::move(bytes));
    } else {
      own_(item, bytes);
      stream_.poll(received_);
    }
  } catch (...) {
    keep(std::current_exception());
  }
}

void ResultCommitter::fail(std::exception_ptr error) {
  std::lock_guard<std::mutex> lock(mutex_);
  keep(std::move(error));
}

void ResultCommitter::keep(std::exception_ptr error) {
  if (!error_) error_ = std::move(error);
  stop_ = true;
}

void ResultCommitter::finish() {
  if (error_) std::rethrow_exception(error_);
  stream_.finish(received_);
}

}  // namespace tg
