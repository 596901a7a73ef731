#include "dr_strategy/node/bag_reader.hpp"

#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "dr_strategy/core/error.hpp"

namespace drs::node {

std::string BagReadReport::summary() const {
  std::string s = "read " + std::to_string(read) + (expected ? " of " + std::to_string(expected) : "") +
                  " experience messages";
  if (!indexed) s += " (bag not indexed: scanned sequentially)";
  if (damaged) {
    if (expected > read) s += "; " + std::to_string(expected - read) + " messages skipped";
    if (skipped_bytes) s += "; " + std::to_string(skipped_bytes) + " bytes skipped";
    s += " after damage: " + error;
  }
  return s;
}

namespace {

// Header fields of a bag record: name -> raw bytes.
using Fields = std::map<std::string, std::string>;

bool parseFields(const char* p, std::uint32_t len, Fields& f) {
  std::uint32_t off = 0;
  while (off + 4 <= len) {
    std::uint32_t n;
    std::memcpy(&n, p + off, 4);
    off += 4;
    if (n > len - off) return false;
    const std::string field(p + off, n);
    off += n;
    const auto eq = field.find('=');
    if (eq == std::string::npos) return false;
    f[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return off == len;
}

std::uint32_t u32(const std::string& s) {
  std::uint32_t v = 0;
  if (s.size() >= 4) std::memcpy(&v, s.data(), 4);
  return v;
}

// Sequential scan of a bag without an index (format 2.0, uncompressed chunks): the records a
// recorder wrote before it was killed, up to the first incomplete or malformed one.
struct Scanner {
  const std::string& topic;
  const ExperienceFn& fn;
  BagReadReport& rep;
  std::map<std::uint32_t, bool> conns;  // connection id -> on our topic with our type
  std::map<std::uint32_t, std::string> callers;  // connection id -> the publisher's caller id

  // Parses records in [p, p + len); returns the offset where parsing stopped.
  std::size_t records(const char* p, std::size_t len, bool top_level, std::string& err) {
    std::size_t off = 0;
    while (off < len) {
      if (len - off < 4) return err = "incomplete record header length", off;
      std::uint32_t hl;
      std::memcpy(&hl, p + off, 4);
      if (hl > len - off - 4) return err = "record header cut off", off;
      Fields f;
      if (!parseFields(p + off + 4, hl, f) || !f.count("op")) return err = "malformed record header", off;
      const std::size_t d = off + 4 + hl;
      if (len - d < 4) return err = "incomplete record data length", off;
      std::uint32_t dl;
      std::memcpy(&dl, p + d, 4);
      const char* data = p + d + 4;
      const std::uint8_t op = static_cast<std::uint8_t>(f["op"][0]);
      if (dl > len - d - 4) {
        // A chunk cut off by the end of the file: read the complete records it still holds.
        if (op == 0x05 && top_level && f["compression"] == "none") {
          std::string inner;
          const std::size_t avail = len - d - 4;
          const std::size_t used = records(data, avail, false, inner);
          err = "chunk cut off (" + inner + ")";
          return d + 4 + used;
        }
        return err = "record data cut off", off;
      }
      if (op == 0x05 && top_level) {  // chunk
        if (f["compression"] != "none") return err = "compressed chunk (" + f["compression"] + "): run rosbag reindex", off;
        std::string inner;
        const std::size_t used = records(data, dl, false, inner);
        if (used < dl) return err = "inside a chunk: " + inner, off;
      } else if (op == 0x07) {  // connection: data holds the connection header (type, md5sum, ...)
        Fields c;
        parseFields(data, dl, c);
        conns[u32(f["conn"])] = f["topic"] == topic && c["type"] == "dr_strategy/Experience";
        callers[u32(f["conn"])] = c["callerid"];
      } else if (op == 0x02) {  // message data
        const std::uint32_t conn = u32(f["conn"]);
        if (conns[conn]) {
          dr_strategy::Experience m;
          try {
            ros::serialization::IStream s(reinterpret_cast<std::uint8_t*>(const_cast<char*>(data)), dl);
            ros::serialization::deserialize(s, m);
          } catch (const std::exception& e) {
            return err = std::string("bad message: ") + e.what(), off;
          }
          fn(m, callers[conn]);
          ++rep.read;
        }
      }
      off = d + 4 + dl;
    }
    return off;
  }
};

BagReadReport scanUnindexed(const std::string& path, const std::string& topic, const ExperienceFn& fn) {
  BagReadReport rep;
  rep.indexed = false;
  std::ifstream f(path, std::ios::binary);
  std::vector<char> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string magic = "#ROSBAG V2.0\n";
  if (buf.size() < magic.size() || std::memcmp(buf.data(), magic.data(), magic.size()) != 0)
    throw core::DataError(path + ": not a rosbag 2.0 file");
  Scanner sc{topic, fn, rep, {}, {}};
  std::string err;
  const std::size_t len = buf.size() - magic.size();
  const std::size_t used = sc.records(buf.data() + magic.size(), len, true, err);
  if (used < len) {
    rep.damaged = true;
    rep.error = err;
    rep.skipped_bytes = len - used;
  }
  return rep;
}

}  // namespace

BagReadReport readExperienceBag(const std::string& path, const std::string& topic, const ExperienceFn& fn) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    return scanUnindexed(path, topic, fn);
  } catch (const std::exception& e) {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw core::DataError(path + ": cannot open bag: " + e.what());
    // A recording cut off before its index was written can also fail this way: scan it.
    try {
      return scanUnindexed(path, topic, fn);
    } catch (const std::exception&) {
      throw core::DataError(path + ": cannot open bag: " + e.what());
    }
  }
  BagReadReport rep;
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    rep.expected = view.size();
    for (const rosbag::MessageInstance& mi : view) {
      auto m = mi.instantiate<dr_strategy::Experience>();
      if (!m) continue;  // another type on the topic
      fn(*m, mi.getCallerId());
      ++rep.read;
    }
  } catch (const std::exception& e) {
    rep.damaged = true;
    rep.error = e.what();
  }
  if (rep.expected > rep.read && !rep.damaged) {
    rep.damaged = true;
    rep.error = "messages of another type on the topic";
  }
  return rep;
}

}  // namespace drs::node
