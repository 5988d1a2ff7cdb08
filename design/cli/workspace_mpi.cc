// The MPI distribution of the workspace synthesis (workspace_mpi.h, docs/cluster.md).
//
// Per stage of the tree: every worker rank asks rank 0 for a chain ("ready", later with the
// previous chain's result); rank 0 answers with the next chain of the stage, in order, or −1 when
// none is left. Rank 0 also solves chains on a second thread (which makes no MPI call: the
// funneled thread level suffices). When the stage is done rank 0 sends every rank all of the
// stage's outcomes, so that every rank can warm-start the next stage from any node. Doubles
// travel as their bytes, so a rank's result is the one it computed, bit for bit.
//
// Every call goes to the profiling names (PMPI_*, MPI standard §15.2), which only Open MPI
// defines: the sequential MUMPS under Ipopt exports stub MPI_Init, MPI_Comm_rank, MPI_Finalize
// and MPI_Wtime, and as libdmumps_seq is loaded before libmpi those names would bind to the stubs
// (every rank "rank 0"). Ipopt keeps calling its stubs, as it must.
//
// Waiting ranks poll (MPI_Iprobe, then a 1 ms sleep) instead of blocking in MPI_Recv: Open MPI's
// blocking calls spin, and a spinning idle rank takes a core from a working one.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "cdpm/runtime/demand.h"
#include "workspace_mpi.h"

namespace cdpm::cli {
namespace {

constexpr int kTagRequest = 1;   // worker -> root: Message
constexpr int kTagAssign = 2;    // root -> worker: one int, the chain or −1
constexpr int kTagStageEnd = 3;  // root -> worker: ok flag, then every outcome of the stage

enum Kind : std::int32_t { kReady = 0, kResult = 1, kError = 2 };

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    const char* bytes = reinterpret_cast<const char*>(&value);
    buffer_.insert(buffer_.end(), bytes, bytes + sizeof(T));
  }
  void PutDoubles(const double* values, std::int64_t count) {
    Put(count);
    const char* bytes = reinterpret_cast<const char*>(values);
    buffer_.insert(buffer_.end(), bytes, bytes + count * static_cast<std::int64_t>(sizeof(double)));
  }
  void PutString(const std::string& text) {
    Put(static_cast<std::int64_t>(text.size()));
    buffer_.insert(buffer_.end(), text.begin(), text.end());
  }
  std::vector<char>& buffer() { return buffer_; }

 private:
  std::vector<char> buffer_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& buffer) : buffer_(buffer) {}
  template <typename T>
  T Get() {
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  std::int64_t GetCount() {
    const auto count = Get<std::int64_t>();
    CDPM_DEMAND(count >= 0 && static_cast<std::size_t>(count) <= buffer_.size() - offset_);
    return count;
  }
  std::string GetString() {
    std::string text(static_cast<std::size_t>(GetCount()), '\0');
    Take(text.data(), text.size());
    return text;
  }
  void Take(void* out, std::size_t bytes) {
    CDPM_DEMAND(offset_ + bytes <= buffer_.size());
    if (bytes > 0) std::memcpy(out, buffer_.data() + offset_, bytes);
    offset_ += bytes;
  }
  bool at_end() const { return offset_ == buffer_.size(); }

 private:
  const std::vector<char>& buffer_;
  std::size_t offset_ = 0;
};

void PutOutcome(const WorkspaceChainOutcome& chain, Writer* w) {
  w->Put(static_cast<std::int64_t>(chain.size()));
  for (const WorkspaceNodeOutcome& node : chain) {
    w->Put<std::int32_t>(node.index);
    w->Put<std::int32_t>(node.parent);
    w->Put<std::int32_t>(node.process);
    w->Put(node.wall_time_s);
    const SynthesisResult& r = node.result;
    w->Put(static_cast<std::int32_t>(r.status));
    w->PutString(r.message);
    w->Put<std::int32_t>(r.native_code);
    w->Put<std::int32_t>(r.iterations);
    w->Put<std::int32_t>(r.evaluations);
    w->Put(static_cast<std::int64_t>(r.gains.K_T.rows()));
    w->PutDoubles(r.gains.K_T.data(), r.gains.K_T.size());
    w->PutDoubles(r.gains.K_L.data(), r.gains.K_L.size());
    const ClosedLoopFigures& f = r.figures;
    w->Put(f.min_ee_damping);
    w->Put(f.min_ee_decay);
    w->Put(f.spectral_abscissa);
    w->Put<std::int32_t>(f.num_ee_modes);
    w->Put<std::int32_t>(f.stable ? 1 : 0);
    w->Put(static_cast<std::int64_t>(f.modes.size()));
    for (const ClosedLoopMode& m : f.modes) {
      w->Put(m.eigenvalue.real());
      w->Put(m.eigenvalue.imag());
      w->Put(m.damping);
      w->Put(m.decay);
      w->Put(m.frequency_hz);
      w->Put(m.ee_participation);
      w->Put<std::int32_t>(m.is_ee_mode ? 1 : 0);
    }
  }
}

void GetDoubles(Reader* r, Eigen::Ref<Eigen::VectorXd> out) {
  const std::int64_t count = r->GetCount();
  CDPM_DEMAND(count == out.size());
  r->Take(out.data(), static_cast<std::size_t>(count) * sizeof(double));
}

WorkspaceChainOutcome GetOutcome(Reader* r) {
  WorkspaceChainOutcome chain(static_cast<std::size_t>(r->GetCount()));
  for (WorkspaceNodeOutcome& node : chain) {
    node.index = r->Get<std::int32_t>();
    node.parent = r->Get<std::int32_t>();
    node.process = r->Get<std::int32_t>();
    node.wall_time_s = r->Get<double>();
    SynthesisResult& s = node.result;
    s.status = static_cast<SynthesisStatus>(r->Get<std::int32_t>());
    s.message = r->GetString();
    s.native_code = r->Get<std::int32_t>();
    s.iterations = r->Get<std::int32_t>();
    s.evaluations = r->Get<std::int32_t>();
    const auto n = r->Get<std::int64_t>();
    CDPM_DEMAND(n >= 0 && n < 100000);
    s.gains.K_T.resize(n, n);
    s.gains.K_L.resize(n);
    Eigen::Map<Eigen::VectorXd> k_t(s.gains.K_T.data(), n * n);
    GetDoubles(r, k_t);
    GetDoubles(r, s.gains.K_L);
    ClosedLoopFigures& f = s.figures;
    f.min_ee_damping = r->Get<double>();
    f.min_ee_decay = r->Get<double>();
    f.spectral_abscissa = r->Get<double>();
    f.num_ee_modes = r->Get<std::int32_t>();
    f.stable = r->Get<std::int32_t>() != 0;
    f.modes.resize(static_cast<std::size_t>(r->GetCount()));
    for (ClosedLoopMode& m : f.modes) {
      const double re = r->Get<double>(), im = r->Get<double>();
      m.eigenvalue = {re, im};
      m.damping = r->Get<double>();
      m.decay = r->Get<double>();
      m.frequency_hz = r->Get<double>();
      m.ee_participation = r->Get<double>();
      m.is_ee_mode = r->Get<std::int32_t>() != 0;
    }
  }
  return chain;
}

// Waits, sleeping, for a message with `tag` from `source` (or any), and receives it whole.
std::vector<char> Receive(int source, int tag, int* from) {
  MPI_Status status;
  for (;;) {
    int flag = 0;
    PMPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int bytes = 0;
  PMPI_Get_count(&status, MPI_BYTE, &bytes);
  std::vector<char> buffer(static_cast<std::size_t>(bytes));
  PMPI_Recv(buffer.data(), bytes, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = status.MPI_SOURCE;
  return buffer;
}

void Send(std::vector<char>& buffer, int destination, int tag) {
  PMPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD);
}

class MpiWorkspaceDistribution final : public WorkspaceDistribution {
 public:
  MpiWorkspaceDistribution() {
    int provided = 0;
    PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
    CDPM_DEMAND(provided >= MPI_THREAD_FUNNELED);
  }
  ~MpiWorkspaceDistribution() override { PMPI_Finalize(); }

  int process() const override { return rank_; }
  int processes() const override { return size_; }

  void RunStage(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
                const std::function<void(int)>& done, std::vector<WorkspaceChainOutcome>* outcomes) override {
    outcomes->assign(static_cast<std::size_t>(count), WorkspaceChainOutcome());
    if (rank_ == 0) {
      RunRoot(count, solve, done, outcomes);
    } else {
      RunWorker(count, solve, outcomes);
    }
  }

 private:
  void RunRoot(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
               const std::function<void(int)>& done, std::vector<WorkspaceChainOutcome>* outcomes) {
    std::mutex mutex;  // guards next, error, done()
    int next = 0;
    std::string error;
    const auto take = [&] {
      std::lock_guard<std::mutex> lock(mutex);
      return error.empty() && next < count ? next++ : -1;
    };
    const auto fail = [&](int rank, const std::string& what) {
      std::lock_guard<std::mutex> lock(mutex);
      if (error.empty()) error = "rank " + std::to_string(rank) + ", " + what;
    };
    std::thread local([&] {
      for (int c = take(); c >= 0; c = take()) {
        try {
          (*outcomes)[c] = solve(c);
        } catch (const std::exception& e) {
          fail(0, e.what());
          return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (done) done(c);
      }
    });
    for (int active = size_ - 1; active > 0;) {
      int from = -1;
      const std::vector<char> message = Receive(MPI_ANY_SOURCE, kTagRequest, &from);
      Reader reader(message);
      const auto kind = reader.Get<std::int32_t>();
      const auto chain = reader.Get<std::int32_t>();
      if (kind == kResult) {
        CDPM_DEMAND(chain >= 0 && chain < count);
        (*outcomes)[chain] = GetOutcome(&reader);
        CDPM_DEMAND(reader.at_end());
        std::lock_guard<std::mutex> lock(mutex);
        if (done) done(chain);
      } else if (kind == kError) {
        fail(from, reader.GetString());
      }
      int assigned = take();
      PMPI_Send(&assigned, 1, MPI_INT, from, kTagAssign, MPI_COMM_WORLD);
      if (assigned < 0) --active;
    }
    local.join();
    Writer end;
    end.Put<std::int32_t>(error.empty() ? 1 : 0);
    if (error.empty()) {
      for (const WorkspaceChainOutcome& outcome : *outcomes) PutOutcome(outcome, &end);
    }
    for (int rank = 1; rank < size_; ++rank) Send(end.buffer(), rank, kTagStageEnd);
    if (!error.empty()) throw std::runtime_error(error);
  }

  void RunWorker(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
                 std::vector<WorkspaceChainOutcome>* outcomes) {
    Writer ready;
    ready.Put<std::int32_t>(kReady);
    ready.Put<std::int32_t>(-1);
    Send(ready.buffer(), 0, kTagRequest);
    for (;;) {
      const std::vector<char> assignment = Receive(0, kTagAssign, nullptr);
      Reader reader(assignment);
      const int chain = reader.Get<int>();
      if (chain < 0) break;
      Writer reply;
      try {
        const WorkspaceChainOutcome outcome = solve(chain);
        reply.Put<std::int32_t>(kResult);
        reply.Put<std::int32_t>(chain);
        PutOutcome(outcome, &reply);
      } catch (const std::exception& e) {
        reply = Writer();
        reply.Put<std::int32_t>(kError);
        reply.Put<std::int32_t>(chain);
        reply.PutString(e.what());
      }
      Send(reply.buffer(), 0, kTagRequest);
    }
    const std::vector<char> end = Receive(0, kTagStageEnd, nullptr);
    Reader reader(end);
    if (reader.Get<std::int32_t>() == 0) throw WorkspaceRunAborted();
    for (int c = 0; c < count; ++c) (*outcomes)[c] = GetOutcome(&reader);
    CDPM_DEMAND(reader.at_end());
  }

  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

bool StartedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

std::unique_ptr<WorkspaceDistribution> JoinMpiWorld() { return std::make_unique<MpiWorkspaceDistribution>(); }

void AbortMpiWorld(int code) {
  PMPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace cdpm::cli
