#pragma once
// The archive of recent program behaviours: (observation, program, bid) records. A new or
// mutated program must bid differently (beyond a tolerance) from every archived program on the
// archived observations. NaN and infinities count as behaviours too (GEGELATI let them pass).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/tpg/agent.hpp"
#include "core/util/json_reader.hpp"

namespace tpgx::tpg {

// How the uniqueness test compares a new bid with an archived one (within the tolerance).
enum class BidMatch {
  kNonFiniteAlike,  // default rules: NaN matches NaN and an infinity the same infinity
  kGegelati,        // GEGELATI's |a - b| <= tolerance: a NaN or infinite bid never matches
};

struct ArchiveRecord {
  std::uint32_t observation = 0;  // index into Archive::observations()
  std::uint64_t program_uid = 0;
  double bid = 0.0;
};

class Archive {
 public:
  explicit Archive(std::size_t capacity = 0) : capacity_(capacity) {}

  // Appends records (their observation indices refer to `observations`), then keeps the newest
  // `capacity` records.
  void add(const std::vector<std::vector<double>>& observations,
           const std::vector<ArchiveRecord>& records);
  // True when no archived program has the same bids as `program` on its archived observations.
  bool is_unique(const Agent& shape, const Program& program, double tolerance = 1e-4,
                 BidMatch match = BidMatch::kNonFiniteAlike) const;

  std::size_t size() const { return records_.size(); }
  const std::vector<std::vector<double>>& observations() const { return observations_; }
  const std::vector<ArchiveRecord>& records() const { return records_; }

  nlohmann::json to_json() const;
  // Checks every field against the run (capacity = archiveSize, observations of the
  // environment's size, record indices in range); throws tpgx::ConfigError
  // "ORIGIN: field 'archive.FIELD': reason"; `in` is the archive object.
  static Archive from_json(const JsonReader& in, std::size_t capacity, int observation_size);

 private:
  std::size_t capacity_;
  std::vector<std::vector<double>> observations_;
  std::vector<ArchiveRecord> records_;  // oldest first
};

// Bids of one program on a list of observations (through the same interpreter as decisions).
std::vector<double> program_bids(const Agent& shape, const Program& program,
                                 const std::vector<std::vector<double>>& observations);

}  // namespace tpgx::tpg
