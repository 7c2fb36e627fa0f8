#include "core/tpg/evolution/result_codec.hpp"

#include <bit>
#include <cstring>
#include <stdexcept>

namespace tpgx::tpg {
namespace {

class Writer {
 public:
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  std::uint64_t u64() {
    if (at_ + 8 > in_.size()) throw std::runtime_error("a job result ends too early");
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in_[at_ + i])) << (8 * i);
    at_ += 8;
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  // A count of items of at least `item_bytes` each that must fit in what is left.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (n > (in_.size() - at_) / item_bytes)
      throw std::runtime_error("a job result's count is too large");
    return static_cast<std::size_t>(n);
  }
  bool done() const { return at_ == in_.size(); }

 private:
  const std::string& in_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encode_result(const EpisodeResult& r) {
  Writer w;
  w.f64(r.score);
  w.u64(r.steps);
  w.u64(r.observations.size());
  for (std::size_t s = 0; s < r.observations.size(); ++s) {
    for (double x : r.observations[s]) w.f64(x);
    w.u64(r.bids[s].size());
    for (const auto& [program, bid] : r.bids[s]) {
      w.u64(program);
      w.f64(bid);
    }
  }
  for (std::uint32_t c : r.action_counts) w.u64(c);
  return w.take();
}

EpisodeResult decode_result(const std::string& bytes, std::size_t observation_size,
                            std::size_t nb_action_counts) {
  Reader in(bytes);
  EpisodeResult r;
  r.score = in.f64();
  r.steps = in.u64();
  const std::size_t n = in.count(8 * observation_size + 8);
  r.observations.resize(n);
  r.bids.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    r.observations[s].resize(observation_size);
    for (double& x : r.observations[s]) x = in.f64();
    r.bids[s].resize(in.count(16));
    for (auto& [program, bid] : r.bids[s]) {
      program = static_cast<std::uint32_t>(in.u64());
      bid = in.f64();
    }
  }
  r.action_counts.resize(nb_action_counts);
  for (std::uint32_t& c : r.action_counts) c = static_cast<std::uint32_t>(in.u64());
  if (!in.done()) throw std::runtime_error("a job result has trailing bytes");
  return r;
}

std::string encode_scores(const std::vector<double>& scores) {
  Writer w;
  w.u64(scores.size());
  for (double s : scores) w.f64(s);
  return w.take();
}

std::vector<double> decode_scores(const std::string& bytes) {
  Reader in(bytes);
  std::vector<double> scores(in.count(8));
  for (double& s : scores) s = in.f64();
  if (!in.done()) throw std::runtime_error("validation scores have trailing bytes");
  return scores;
}

}  // namespace tpgx::tpg
