#pragma once
// Reads dr_strategy/Experience messages from a rosbag, tolerating damage: a corrupt chunk or a
// truncated (unindexed) recording is read up to the damage and the rest is reported as skipped.
#include <cstdint>
#include <functional>
#include <string>

#include "dr_strategy/Experience.h"

namespace drs::node {

/// What reading one bag found.
struct BagReadReport {
  std::uint64_t read = 0;           ///< Experience messages delivered
  std::uint64_t expected = 0;       ///< messages the bag's index lists (0: unindexed, unknown)
  std::uint64_t skipped_bytes = 0;  ///< unindexed bags: bytes after the damage
  bool indexed = true;              ///< false: the bag had no index (truncated recording); scanned
  bool damaged = false;             ///< reading stopped early
  std::string error;                ///< what stopped it
  /// One line for a log: "read N of M messages; K skipped after damage: ...".
  std::string summary() const;
};

/// Called with each message and its sender: the caller id of the node that published it, as the
/// bag recorded it ("" if the bag did not).
using ExperienceFn = std::function<void(const dr_strategy::Experience&, const std::string& sender)>;

/// Calls `fn` for every dr_strategy/Experience on `topic` in bag `path`, in recorded order.
/// Throws DataError if the file cannot be opened at all; damage after the first message is
/// reported, not thrown.
BagReadReport readExperienceBag(const std::string& path, const std::string& topic, const ExperienceFn& fn);

}  // namespace drs::node
