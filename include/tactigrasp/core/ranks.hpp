#pragma once
// The processes of an MPI job (`mpirun -np N tactigrasp ...`) and the few exchanges the
// batch commands need: work item k is computed by rank k mod N (each rank with its own
// OpenMP threads), results travel to rank 0 as bytes (bytes.hpp), and rank 0 alone reads
// and writes the output files, in the order one process writes them. One process (no
// launcher, or a build without MPI) is rank 0 of 1 and every exchange is the identity.
// MPI is called from src/core/ranks.cpp alone.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace tg {

class Ranks {
 public:
  Ranks() = default;  ///< one process: rank 0 of 1
  /// The ranks of the running MPI job (started by MpiSession), or rank 0 of 1.
  static Ranks of_job();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  /// Whether this rank computes work item `item` (round robin, so that every rank's
  /// items are spread over the list and costly stretches of it are shared).
  bool owns(std::size_t item) const { return item % static_cast<std::size_t>(size_) == static_cast<std::size_t>(rank_); }
  /// The items of 0 .. n - 1 this rank computes (owns), in order.
  std::vector<std::size_t> own_items(std::size_t n) const {
    std::vector<std::size_t> items;
    for (auto i = static_cast<std::size_t>(rank_); i < n; i += static_cast<std::size_t>(size_)) items.push_back(i);
    return items;
  }
  /// Rank 0's bytes, on every rank (every rank calls it).
  std::string broadcast(std::string bytes) const;
  /// Every rank's bytes in rank order on rank 0, empty elsewhere (every rank calls it).
  std::vector<std::string> gather(const std::string& bytes) const;

 private:
  int rank_ = 0, size_ = 1;
};

/// Results of work items sent to rank 0 as soon as each is finished, so that rank 0
/// commits every unit while the others still work (an interrupted job keeps them). Any
/// thread may call send and poll; a sink is called on rank 0, one result at a time.
class ResultStream {
 public:
  using Sink = std::function<void(std::uint64_t item, const std::string& bytes)>;
  /// `expected`: on rank 0, how many results the other ranks send in all.
  ResultStream(const Ranks& ranks, std::size_t expected);
  ~ResultStream();
  ResultStream(const ResultStream&) = delete;
  ResultStream& operator=(const ResultStream&) = delete;

  /// A rank other than 0: sends item's result and returns at once.
  void send(std::uint64_t item, std::string bytes);
  /// Rank 0: hands every result arrived so far to `sink`.
  void poll(const Sink& sink);
  /// Rank 0: waits for every expected result, handing each to `sink`; other ranks: waits
  /// until their results are delivered.
  void finish(const Sink& sink);

 private:
  void reap(bool wait);
  Ranks ranks_;
  std::size_t expected_ = 0, received_ = 0;
  std::mutex mutex_;
  struct Pending;
  std::list<std::unique_ptr<Pending>> pending_;  ///< sends in flight, their buffers kept alive
};

/// A ResultStream as the batch commands use it from their OpenMP threads. deliver() takes a
/// finished item's result: rank 0 hands it to `own` (which commits it, e.g. a checkpoint
/// line), then every result the other ranks have sent so far to `received`; another rank
/// sends it. One thread at a time. The first error (e.g. a full disk) is kept: stopped()
/// turns true so that the threads skip the items left, and finish() rethrows it once they
/// are done; without one, finish() hands rank 0 the other ranks' remaining results.
class ResultCommitter {
 public:
  ResultCommitter(const Ranks& ranks, std::size_t expected, ResultStream::Sink own, ResultStream::Sink received);
  void deliver(std::uint64_t item, std::string bytes);
  /// An item that failed before it had a result: keeps the error as deliver() does.
  void fail(std::exception_ptr error);
  bool stopped() const { return stop_; }
  void finish();

 private:
  void keep(std::exception_ptr error);  ///< the first error; under mutex_
  bool root_;
  ResultStream stream_;
  ResultStream::Sink own_, received_;
  std::mutex mutex_;
  std::exception_ptr error_;
  std::atomic<bool> stop_{false};
};

/// MPI for the life of main() when an MPI launcher (mpirun, srun) started the process:
/// MPI_Init_thread at construction, MPI_Finalize at destruction. Otherwise, and in a build
/// without MPI, nothing: the commands run as one process.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// After an error on this rank: ends the whole job (MPI_Abort), so that no rank waits
  /// for a result that will never come; one process: returns `code`.
  int fail(int code) const;

 private:
  bool started_ = false;
};

}  // namespace tg
