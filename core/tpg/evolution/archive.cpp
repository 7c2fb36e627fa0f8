#include "core/tpg/evolution/archive.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/interpreter.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

namespace {
// One program compiled alone, to bid on archived observations.
CompiledAgent compile_alone(const Agent& shape, const Program& program) {
  Agent one;
  one.instruction_names = shape.instruction_names;
  one.nb_registers = shape.nb_registers;
  one.nb_constants = shape.nb_constants;
  one.observation_size = shape.observation_size;
  one.programs = {program};
  return compile_agent(one);
}
}  // namespace

std::vector<double> program_bids(const Agent& shape, const Program& program,
                                 const std::vector<std::vector<double>>& observations) {
  const CompiledAgent c = compile_alone(shape, program);
  std::vector<double> memory = make_memory(c);
  std::vector<double> bids;
  bids.reserve(observations.size());
  for (const auto& obs : observations)
    bids.push_back(run_program(c, c.programs[0], memory.data(), obs.data()));
  return bids;
}

void Archive::add(const std::vector<std::vector<double>>& observations,
                  const std::vector<ArchiveRecord>& records) {
  if (capacity_ == 0) return;
  const std::uint32_t base = static_cast<std::uint32_t>(observations_.size());
  observations_.insert(observations_.end(), observations.begin(), observations.end());
  for (ArchiveRecord r : records) {
    r.observation += base;
    records_.push_back(r);
  }
  if (records_.size() > capacity_)
    records_.erase(records_.begin(), records_.end() - static_cast<std::ptrdiff_t>(capacity_));
  // Drop observations no record uses any more, keeping their order.
  std::vector<std::uint32_t> remap(observations_.size(), UINT32_MAX);
  for (const ArchiveRecord& r : records_) remap[r.observation] = 0;
  std::vector<std::vector<double>> kept;
  for (std::size_t i = 0; i < observations_.size(); ++i) {
    if (remap[i] == UINT32_MAX) continue;
    remap[i] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(std::move(observations_[i]));
  }
  observations_ = std::move(kept);
  for (ArchiveRecord& r : records_) r.observation = remap[r.observation];
}

namespace {
bool same_behaviour(double a, double b, double tolerance, BidMatch match) {
  if (match == BidMatch::kGegelati) return std::fabs(a - b) <= tolerance;
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::fabs(a - b) <= tolerance;
}
}  // namespace

bool Archive::is_unique(const Agent& shape, const Program& program, double tolerance,
                        BidMatch match) const {
  if (records_.empty()) return true;
  // The program runs only on the observations it is compared on: once an archived program's
  // record differs, its other records need no bid (the answer is the same as with every bid).
  const CompiledAgent c = compile_alone(shape, program);
  std::vector<double> memory = make_memory(c);
  std::vector<double> bids(observations_.size());
  std::vector<char> known(observations_.size(), 0);
  std::map<std::uint64_t, bool> all_same;  // program uid -> every record matched so far
  for (const ArchiveRecord& r : records_) {
    auto [it, inserted] = all_same.emplace(r.program_uid, true);
    if (!it->second) continue;
    if (!known[r.observation]) {
      bids[r.observation] =
          run_program(c, c.programs[0], memory.data(), observations_[r.observation].data());
      known[r.observation] = 1;
    }
    if (!same_behaviour(bids[r.observation], r.bid, tolerance, match)) it->second = false;
  }
  for (const auto& [uid, same] : all_same)
    if (same) return false;
  return true;
}

nlohmann::json Archive::to_json() const {
  nlohmann::json records = nlohmann::json::array();
  for (const ArchiveRecord& r : records_) {
    // Bids may be non-finite: store them as their bit pattern to round-trip exactly.
    std::uint64_t bits;
    static_assert(sizeof bits == sizeof r.bid);
    std::memcpy(&bits, &r.bid, sizeof bits);
    records.push_back({r.observation, r.program_uid, bits});
  }
  return {{"capacity", capacity_}, {"observations", observations_}, {"records", records}};
}

Archive Archive::from_json(const JsonReader& in, std::size_t capacity, int observation_size) {
  const JsonReader saved_capacity = in["capacity"];
  if (!saved_capacity.json().is_number_unsigned() ||
      saved_capacity.json().get<std::uint64_t>() != capacity)
    saved_capacity.fail("expected " + std::to_string(capacity) + " (archiveSize)" +
                        saved_capacity.got());
  Archive a(capacity);
  const JsonReader observations = in["observations"];
  for (std::size_t i = 0, n = observations.array_size(); i < n; ++i) {
    const JsonReader obs = observations.at(i);
    if (!obs.json().is_array() || obs.json().size() != static_cast<std::size_t>(observation_size))
      obs.fail("expected " + std::to_string(observation_size) + " numbers (the observation size)");
    std::vector<double> values;
    values.reserve(obs.json().size());
    for (std::size_t k = 0; k < obs.json().size(); ++k) values.push_back(obs.at(k).real());
    a.observations_.push_back(std::move(values));
  }
  const JsonReader records = in["records"];
  if (!records.json().is_array() || records.json().size() > capacity)
    records.fail("expected an array of at most " + std::to_string(capacity) + " records");
  for (std::size_t i = 0; i < records.json().size(); ++i) {
    const JsonReader r = records.at(i);
    const nlohmann::json& v = r.json();
    if (!v.is_array() || v.size() != 3 || !v[0].is_number_unsigned() ||
        !v[1].is_number_unsigned() || !v[2].is_number_unsigned())
      r.fail("expected [observation, program uid, bid bits]" + r.got());
    if (v[0].get<std::uint64_t>() >= a.observations_.size())
      r.at(0).fail("observation " + v[0].dump() + " is not below the " +
                   std::to_string(a.observations_.size()) + " archived observations");
    ArchiveRecord rec;
    rec.observation = v[0].get<std::uint32_t>();
    rec.program_uid = v[1].get<std::uint64_t>();
    const std::uint64_t bits = v[2].get<std::uint64_t>();
    std::memcpy(&rec.bid, &bits, sizeof bits);
    a.records_.push_back(rec);
  }
  return a;
}

}  // namespace tpgx::tpg
