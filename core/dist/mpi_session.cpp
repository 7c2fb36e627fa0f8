#include "core/dist/mpi_session.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#if TPGX_HAVE_MPI
#include <mpi.h>
#endif

namespace tpgx::dist {
namespace {

#if TPGX_HAVE_MPI
// Results gathered with one MPI_Allgatherv of every process's owned entries, each prefixed by its
// length; entries are owned round-robin (JobDistribution::owner), so the owner of each is known.
class MpiDistribution final : public tpg::JobDistribution {
 public:
  MpiDistribution(int rank, int size) : rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void share(std::vector<std::string>& results) override {
    std::string mine;
    for (std::size_t j = 0; j < results.size(); ++j) {
      if (owner(j) != rank_) continue;
      const std::uint64_t n = results[j].size();
      mine.append(reinterpret_cast<const char*>(&n), sizeof n);
      mine += results[j];
    }
    // Every process's byte count, then the bytes.
    const long long my_count = static_cast<long long>(mine.size());
    std::vector<long long> counts(static_cast<std::size_t>(size_));
    check(MPI_Allgather(&my_count, 1, MPI_LONG_LONG, counts.data(), 1, MPI_LONG_LONG,
                        MPI_COMM_WORLD));
    std::vector<int> sizes(counts.size()), offsets(counts.size());
    long long total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      if (counts[r] > INT32_MAX || total + counts[r] > INT32_MAX)
        throw std::runtime_error("a generation's results exceed 2 GiB: too large to exchange");
      sizes[r] = static_cast<int>(counts[r]);
      offsets[r] = static_cast<int>(total);
      total += counts[r];
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    check(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(),
                         sizes.data(), offsets.data(), MPI_BYTE, MPI_COMM_WORLD));
    // Unpack: each process's entries in job order.
    std::vector<std::size_t> at(counts.size());
    for (std::size_t r = 0; r < counts.size(); ++r) at[r] = static_cast<std::size_t>(offsets[r]);
    for (std::size_t j = 0; j < results.size(); ++j) {
      const auto r = static_cast<std::size_t>(owner(j));
      const std::size_t end =
          static_cast<std::size_t>(offsets[r]) + static_cast<std::size_t>(sizes[r]);
      std::uint64_t n = 0;
      if (at[r] + sizeof n > end)
        throw std::runtime_error("a process sent fewer results than it owns");
      std::memcpy(&n, all.data() + at[r], sizeof n);
      at[r] += sizeof n;
      if (n > end - at[r]) throw std::runtime_error("a process sent a truncated result");
      if (r != static_cast<std::size_t>(rank_)) results[j].assign(all.data() + at[r], n);
      at[r] += n;
    }
  }

 private:
  static void check(int status) {
    if (status != MPI_SUCCESS) throw std::runtime_error("MPI exchange failed");
  }
  int rank_, size_;
};
#endif

}  // namespace

bool launched_by_mpi() {
#if TPGX_HAVE_MPI
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(var)) return true;
#endif
  return false;
}

MpiSession::MpiSession([[maybe_unused]] bool join) {
#if TPGX_HAVE_MPI
  if (!join || !launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  // Errors come back as status codes (checked), not as an abort inside the library.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#endif
}

MpiSession::~MpiSession() {
#if TPGX_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

std::string MpiSession::agree(const std::string& my_error) const {
#if TPGX_HAVE_MPI
  if (!active_ || size_ == 1) return my_error;
  const int failed_here = my_error.empty() ? size_ : rank_;
  int first = size_;
  MPI_Allreduce(&failed_here, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size_) return "";
  int length = rank_ == first ? static_cast<int>(my_error.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::string message =
      rank_ == first ? my_error : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(message.data(), length, MPI_CHAR, first, MPI_COMM_WORLD);
  return message;
#else
  return my_error;
#endif
}

bool MpiSession::any(bool flag) const {
#if TPGX_HAVE_MPI
  if (!active_ || size_ == 1) return flag;
  int mine = flag ? 1 : 0, result = 0;
  MPI_Allreduce(&mine, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return result != 0;
#else
  return flag;
#endif
}

void MpiSession::abort(int status) const {
#if TPGX_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::_Exit(status);
}

std::shared_ptr<tpg::JobDistribution> MpiSession::distribution() const {
#if TPGX_HAVE_MPI
  if (active_ && size_ > 1) return std::make_shared<MpiDistribution>(rank_, size_);
#endif
  return nullptr;
}

}  // namespace tpgx::dist
