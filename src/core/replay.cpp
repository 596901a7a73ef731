#include "dr_strategy/core/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"

namespace drs::core {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'D', 'R', 'S', 'R', 'E', 'P', 'L', '1'};
// Version 1: frames, actions, flags. Version 2 adds state_dim floats of ground truth per step
// after the flags (state_dim in the field version 1 reserved, and may be 0). Version 3 adds the
// stream id of every step (uint32) after the states.
constexpr std::uint32_t kVersion = 3;

// Header of a chunk file, followed by frames, actions, flags, states, streams (version 3) and a
// CRC-32 of all of it.
struct ChunkHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t image_size;
  std::uint32_t action_dim;
  std::uint32_t state_dim;  // version 1: reserved (0)
  std::uint64_t start;  // global index of the first step
  std::uint64_t count;  // steps in the chunk
};
static_assert(sizeof(ChunkHeader) == 40, "packed header");

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t n) {
  static std::uint32_t table[256];
  static bool init = false;
  if (!init) {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    init = true;
  }
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace

std::vector<float> stateVector(const WorldState& s) {
  std::vector<float> v{static_cast<float>(s.pose.x), static_cast<float>(s.pose.y), static_cast<float>(s.pose.yaw)};
  for (double j : s.joints) v.push_back(static_cast<float>(j));
  return v;
}

ReplayBuffer::ReplayBuffer(const ReplayConfig& config) : config_(config) {
  if (config.capacity == 0) throw ConfigError("replay.capacity", "must be > 0, got 0");
  if (config.image_size <= 0)
    throw ConfigError("replay.image_size", "must be > 0, got " + std::to_string(config.image_size));
  if (config.action_dim <= 0)
    throw ConfigError("replay.action_dim", "must be > 0, got " + std::to_string(config.action_dim));
  if (config.chunk == 0 || config.chunk > config.capacity)
    throw ConfigError("replay.chunk", "must be in [1, capacity=" + std::to_string(config.capacity) +
                                          "], got " + std::to_string(config.chunk));
  if (config.state_dim < 0 || config.state_dim > 4096)
    throw ConfigError("replay.state_dim", "must be in [0, 4096], got " + std::to_string(config.state_dim));
  frame_bytes_ = static_cast<std::size_t>(config.image_size) * config.image_size * 3;
}

void ReplayBuffer::add(const Image& frame, const std::vector<float>& action, bool is_first,
                       bool is_last, const std::vector<float>& state, std::uint32_t stream) {
  if (frame.width != config_.image_size || frame.height != config_.image_size ||
      frame.data.size() != frame_bytes_)
    throw InvalidInput("replay: frame is " + std::to_string(frame.width) + "x" +
                       std::to_string(frame.height) + ", expected " +
                       std::to_string(config_.image_size) + "x" + std::to_string(config_.image_size));
  if (static_cast<int>(action.size()) != config_.action_dim)
    throw InvalidInput("replay: action has " + std::to_string(action.size()) + " values, expected " +
                       std::to_string(config_.action_dim));
  std::vector<float> st;
  if (config_.state_dim > 0 && !state.empty()) {
    st.assign(config_.state_dim, std::nanf(""));
    std::copy_n(state.begin(), std::min<std::size_t>(state.size(), st.size()), st.begin());
  }
  add(frame.data.data(), action.data(), is_first, is_last, st.empty() ? nullptr : st.data(), stream);
}

void ReplayBuffer::add(const std::uint8_t* frame, const float* action, bool is_first, bool is_last,
                       const float* state, std::uint32_t stream) {
  for (int i = 0; i < config_.action_dim; ++i)
    if (!std::isfinite(action[i]))
      throw InvalidInput("replay: action[" + std::to_string(i) + "] is not finite");
  appendStep(frame, action, is_first, is_last, state, stream);
  if (!save_dir_.empty() && end_ - chunk_origin_ == config_.chunk) {
    writeChunk(next_chunk_, chunk_origin_, config_.chunk);
    ++next_chunk_;
    chunk_origin_ = end_;
  }
}

void ReplayBuffer::appendStep(const std::uint8_t* frame, const float* action, bool is_first,
                              bool is_last, const float* state, std::uint32_t stream) {
  const std::size_t s = slot(end_);
  const std::size_t A = static_cast<std::size_t>(config_.action_dim);
  const std::size_t D = static_cast<std::size_t>(config_.state_dim);
  if (s == flags_.size()) {
    // Still growing. Frames live in fixed blocks so that growth never copies or doubles memory.
    if (s % kBlock == 0) {
      const std::size_t steps = std::min<std::uint64_t>(kBlock, config_.capacity - s);
      blocks_.emplace_back(steps * frame_bytes_);
    }
    actions_.resize(actions_.size() + A);
    states_.resize(states_.size() + D);
    flags_.push_back(0);
    stream_of_.push_back(0);
  } else if (end_ - begin_ == config_.capacity) {
    members_[stream_of_[s]].pop_front();  // slot s holds step begin_, the oldest: dropped below
  }
  std::memcpy(framePtr(s), frame, frame_bytes_);
  std::memcpy(actions_.data() + s * A, action, A * sizeof(float));
  if (D > 0) {
    if (state)
      std::memcpy(states_.data() + s * D, state, D * sizeof(float));
    else
      std::fill_n(states_.data() + s * D, D, std::nanf(""));
  }
  // A stream's first step starts an episode: nothing before it in this buffer continues into it.
  auto [it, new_stream] = members_.try_emplace(stream);
  it->second.push_back(end_);
  stream_of_[s] = stream;
  flags_[s] = static_cast<std::uint8_t>((is_first || new_stream ? 1 : 0) | (is_last ? 2 : 0));
  ++end_;
  if (end_ - begin_ > config_.capacity) ++begin_;
}

void ReplayBuffer::check(std::uint64_t g) const {
  if (g < begin_ || g >= end_)
    throw InvalidInput("replay: step " + std::to_string(g) + " is not held (valid [" +
                       std::to_string(begin_) + ", " + std::to_string(end_) + "))");
}

const std::uint8_t* ReplayBuffer::frame(std::uint64_t g) const {
  check(g);
  return framePtr(slot(g));
}

const float* ReplayBuffer::action(std::uint64_t g) const {
  check(g);
  return actions_.data() + slot(g) * config_.action_dim;
}

bool ReplayBuffer::isFirst(std::uint64_t g) const {
  check(g);
  return flags_[slot(g)] & 1;
}

bool ReplayBuffer::isLast(std::uint64_t g) const {
  check(g);
  return flags_[slot(g)] & 2;
}

const float* ReplayBuffer::state(std::uint64_t g) const {
  check(g);
  if (config_.state_dim == 0) throw InvalidInput("replay: this buffer keeps no ground truth (state_dim 0)");
  return states_.data() + slot(g) * config_.state_dim;
}

std::uint32_t ReplayBuffer::stream(std::uint64_t g) const {
  check(g);
  return stream_of_[slot(g)];
}

std::vector<std::uint32_t> ReplayBuffer::streams() const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, steps] : members_)
    if (!steps.empty()) ids.push_back(id);
  return ids;
}

std::uint64_t ReplayBuffer::streamSize(std::uint32_t stream) const {
  auto it = members_.find(stream);
  return it == members_.end() ? 0 : it->second.size();
}

std::uint64_t ReplayBuffer::windows(int length) const {
  std::uint64_t w = 0;
  for (const auto& [id, steps] : members_)
    if (length >= 1 && steps.size() >= static_cast<std::size_t>(length)) w += steps.size() - length + 1;
  return w;
}

std::uint64_t ReplayBuffer::windowStart(std::uint64_t u, int length) const {
  for (const auto& [id, steps] : members_) {
    if (steps.size() < static_cast<std::size_t>(length)) continue;
    const std::uint64_t w = steps.size() - length + 1;
    if (u < w) return steps[u];
    u -= w;
  }
  throw InvalidInput("replay: window " + std::to_string(u) + " beyond the windows held");
}

std::pair<const std::deque<std::uint64_t>*, std::size_t> ReplayBuffer::streamPosition(std::uint64_t g) const {
  const std::deque<std::uint64_t>& steps = members_.at(stream_of_[slot(g)]);
  const auto it = std::lower_bound(steps.begin(), steps.end(), g);
  return {&steps, static_cast<std::size_t>(it - steps.begin())};
}

ReplayBatch ReplayBuffer::sample(int batch, int length, std::mt19937_64& rng) const {
  if (batch < 1 || length < 1)
    throw InvalidInput("replay: batch and length must be >= 1, got " + std::to_string(batch) + " x " +
                       std::to_string(length));
  if (size() < static_cast<std::uint64_t>(length))
    throw InvalidInput("replay: " + std::to_string(size()) + " steps held, need at least " +
                       std::to_string(length));
  const std::uint64_t w = windows(length);
  if (w == 0)
    throw InvalidInput("replay: no stream holds " + std::to_string(length) + " steps (" + std::to_string(size()) +
                       " steps in " + std::to_string(streams().size()) + " streams)");
  // One draw per sequence over all windows: with one stream this is a uniform start in
  // [begin, end - length], the same draws as before streams existed.
  std::uniform_int_distribution<std::uint64_t> dist(0, w - 1);
  std::vector<std::uint64_t> starts(batch);
  for (auto& s : starts) s = windowStart(dist(rng), length);
  return gather(starts, length);
}

ReplayBatch ReplayBuffer::gather(const std::vector<std::uint64_t>& starts, int length) const {
  ReplayBatch b;
  b.batch = static_cast<int>(starts.size());
  b.length = length;
  b.image_size = config_.image_size;
  b.action_dim = config_.action_dim;
  const std::size_t n = starts.size() * length;
  const std::size_t A = config_.action_dim, D = config_.state_dim;
  b.state_dim = config_.state_dim;
  b.frames.resize(n * frame_bytes_);
  b.actions.resize(n * A);
  b.state.resize(n * D);
  b.is_first.resize(n);
  b.is_last.resize(n);
  b.stream.resize(n);
  b.start = starts;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    check(starts[i]);
    const auto [steps, pos] = streamPosition(starts[i]);
    if (pos + length > steps->size())
      throw InvalidInput("replay: stream " + std::to_string(stream_of_[slot(starts[i])]) + " holds " +
                         std::to_string(steps->size() - pos) + " steps from step " + std::to_string(starts[i]) +
                         ", a sequence needs " + std::to_string(length));
    for (int t = 0; t < length; ++t) {
      const std::uint64_t g = (*steps)[pos + t];
      const std::size_t j = i * length + t, s = slot(g);
      std::memcpy(b.frames.data() + j * frame_bytes_, framePtr(s), frame_bytes_);
      std::memcpy(b.actions.data() + j * A, actions_.data() + s * A, A * sizeof(float));
      if (D > 0) std::memcpy(b.state.data() + j * D, states_.data() + s * D, D * sizeof(float));
      b.is_first[j] = flags_[s] & 1;
      b.is_last[j] = (flags_[s] >> 1) & 1;
      b.stream[j] = stream_of_[s];
    }
  }
  return b;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> ReplayBuffer::samplePairs(
    int n, int min_k, int max_k, std::mt19937_64& rng) const {
  if (min_k < 0 || max_k < min_k)
    throw InvalidInput("replay: need 0 <= min_k <= max_k, got " + std::to_string(min_k) + ", " +
                       std::to_string(max_k));
  if (size() <= static_cast<std::uint64_t>(max_k))
    throw InvalidInput("replay: " + std::to_string(size()) + " steps held, pairs need more than " +
                       std::to_string(max_k));
  if (windows(max_k + 1) == 0)
    throw InvalidInput("replay: no stream holds more than " + std::to_string(max_k) + " steps");
  std::uniform_int_distribution<int> kd(min_k, max_k);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out(n);
  for (auto& p : out) {
    const int k = kd(rng);
    std::uniform_int_distribution<std::uint64_t> td(0, windows(k + 1) - 1);
    p.first = windowStart(td(rng), k + 1);
    const auto [steps, pos] = streamPosition(p.first);
    p.second = (*steps)[pos + k];
  }
  return out;
}

std::string ReplayBuffer::chunkName(std::uint64_t k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "chunk_%09llu.drsr", static_cast<unsigned long long>(k));
  return buf;
}

bool ReplayBuffer::parseChunkName(const std::string& name, std::uint64_t* k) {
  unsigned long long v;
  char tail[8] = {0};
  if (std::sscanf(name.c_str(), "chunk_%llu.%5s", &v, tail) != 2 || std::string(tail) != "drsr")
    return false;
  if (name != chunkName(v)) return false;
  *k = v;
  return true;
}

bool ReplayBuffer::probe(const std::string& dir, int* image_size, int* action_dim, int* state_dim) {
  if (!fs::is_directory(dir)) return false;
  std::map<std::uint64_t, fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::uint64_t k;
    if (parseChunkName(e.path().filename().string(), &k)) files[k] = e.path();
  }
  for (const auto& [k, path] : files) {
    std::ifstream in(path, std::ios::binary);
    ChunkHeader h;
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) continue;
    if (std::memcmp(h.magic, kMagic, 8) != 0 || h.image_size == 0 || h.action_dim == 0) continue;
    *image_size = static_cast<int>(h.image_size);
    *action_dim = static_cast<int>(h.action_dim);
    if (state_dim) *state_dim = h.version >= 2 ? static_cast<int>(h.state_dim) : 0;
    return true;
  }
  return false;
}

void ReplayBuffer::setSaveDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir + ": cannot create replay directory: " + ec.message());
  std::uint64_t next = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::uint64_t k;
    if (parseChunkName(e.path().filename().string(), &k)) next = std::max(next, k + 1);
  }
  save_dir_ = dir;
  next_chunk_ = next;
  chunk_origin_ = end_;
}

ReplayMark ReplayBuffer::flush() {
  if (!save_dir_.empty() && end_ > chunk_origin_) writeChunk(next_chunk_, chunk_origin_, end_ - chunk_origin_);
  return ReplayMark{next_chunk_, end_ - chunk_origin_};
}

void ReplayBuffer::resumeSaving(const std::string& dir, const ReplayMark& mark) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir + ": cannot create replay directory: " + ec.message());
  const std::uint64_t kept = last_loaded_chunk_ == mark.chunk ? std::min(last_loaded_steps_, size()) : 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::uint64_t k;
    if (parseChunkName(e.path().filename().string(), &k) && (k > mark.chunk || (k == mark.chunk && kept == 0)))
      fs::remove(e.path());
  }
  save_dir_ = dir;
  next_chunk_ = mark.chunk;
  chunk_origin_ = end_ - kept;
}

void ReplayBuffer::writeChunk(std::uint64_t k, std::uint64_t start, std::uint64_t count) const {
  ChunkHeader h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = kVersion;
  h.image_size = static_cast<std::uint32_t>(config_.image_size);
  h.action_dim = static_cast<std::uint32_t>(config_.action_dim);
  h.state_dim = static_cast<std::uint32_t>(config_.state_dim);
  h.start = start;
  h.count = count;
  const std::size_t A = config_.action_dim, D = config_.state_dim;
  std::vector<std::uint8_t> data;
  data.reserve(sizeof h + count * (frame_bytes_ + A * 4 + 1 + D * 4 + 4) + 4);
  auto put = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    data.insert(data.end(), c, c + n);
  };
  put(&h, sizeof h);
  for (std::uint64_t g = start; g < start + count; ++g) put(framePtr(slot(g)), frame_bytes_);
  for (std::uint64_t g = start; g < start + count; ++g) put(actions_.data() + slot(g) * A, A * sizeof(float));
  for (std::uint64_t g = start; g < start + count; ++g) put(&flags_[slot(g)], 1);
  for (std::uint64_t g = start; g < start + count; ++g) put(states_.data() + slot(g) * D, D * sizeof(float));
  for (std::uint64_t g = start; g < start + count; ++g) put(&stream_of_[slot(g)], 4);
  const std::uint32_t crc = crc32(0, data.data(), data.size());
  put(&crc, 4);
  atomicWriteFile((fs::path(save_dir_) / chunkName(k)).string(), data.data(), data.size());
}

ReplayLoadReport ReplayBuffer::load(const std::string& dir, const ReplayMark* upto) {
  ReplayLoadReport rep;
  if (!fs::is_directory(dir)) throw DataError(dir + ": not a replay directory");
  std::map<std::uint64_t, fs::path> files;  // by chunk index
  for (const auto& e : fs::directory_iterator(dir)) {
    std::uint64_t k;
    if (parseChunkName(e.path().filename().string(), &k)) files[k] = e.path();
  }
  auto skip = [&](const fs::path& p, const std::string& why) {
    ++rep.chunks_skipped;
    std::cerr << "warning: replay: skipping chunk " << p.string() << ": " << why << " ("
              << rep.chunks_skipped << " skipped so far)" << std::endl;
  };
  const std::size_t A = config_.action_dim;
  // Streams whose steps continue without a gap since their last step read; after a gap (a
  // skipped or missing chunk) none does, so each stream's next step starts an episode.
  std::set<std::uint32_t> continuing;
  bool gap = false;
  bool have_prev = false;
  std::uint64_t prev_index = 0, prev_next = 0;
  last_loaded_chunk_ = last_loaded_steps_ = 0;
  for (const auto& [k, path] : files) {
    if (upto && k > upto->chunk) break;
    if (have_prev && k != prev_index + 1) gap = true;
    prev_index = k;
    have_prev = true;
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (data.size() < sizeof(ChunkHeader) + 4) {
      skip(path, "truncated (" + std::to_string(data.size()) + " bytes)");
      gap = true;
      continue;
    }
    ChunkHeader h;
    std::memcpy(&h, data.data(), sizeof h);
    if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version < 1 || h.version > kVersion) {
      skip(path, "not a replay chunk of version 1 to " + std::to_string(kVersion) + " (bad magic or version)");
      gap = true;
      continue;
    }
    if (h.version == 1) h.state_dim = 0;  // reserved in version 1
    if (h.image_size == 0 || h.image_size > 4096 || h.action_dim == 0 || h.action_dim > 4096 ||
        h.state_dim > 4096 || h.count > (1ull << 32)) {
      skip(path, "implausible header");
      gap = true;
      continue;
    }
    const std::size_t fb = static_cast<std::size_t>(h.image_size) * h.image_size * 3;
    const std::size_t stream_bytes = h.version >= 3 ? 4 : 0;
    const std::size_t expect = sizeof h + h.count * (fb + h.action_dim * 4 + 1 + h.state_dim * 4 + stream_bytes) + 4;
    if (h.count == 0 || data.size() != expect) {
      skip(path, "truncated or wrong size (" + std::to_string(data.size()) + " bytes, expected " +
                     std::to_string(expect) + ")");
      gap = true;
      continue;
    }
    std::uint32_t crc;
    std::memcpy(&crc, data.data() + data.size() - 4, 4);
    if (crc32(0, data.data(), data.size() - 4) != crc) {
      skip(path, "checksum mismatch");
      gap = true;
      continue;
    }
    if (static_cast<int>(h.image_size) != config_.image_size ||
        static_cast<int>(h.action_dim) != config_.action_dim)
      throw DataError(path.string() + ": chunk has image_size " + std::to_string(h.image_size) +
                      " and action_dim " + std::to_string(h.action_dim) + ", the buffer expects " +
                      std::to_string(config_.image_size) + " and " + std::to_string(config_.action_dim));
    // Ground truth: a chunk without any (older replay) loads as unknown; another size is refused.
    if (h.state_dim != 0 && static_cast<int>(h.state_dim) != config_.state_dim)
      throw DataError(path.string() + ": chunk keeps " + std::to_string(h.state_dim) +
                      " ground-truth values per step, the buffer expects " + std::to_string(config_.state_dim));
    if (rep.chunks_loaded > 0 && h.start != prev_next) gap = true;
    prev_next = h.start + h.count;
    std::uint64_t count = h.count;
    if (upto && k == upto->chunk) count = std::min(count, upto->steps);
    const std::uint8_t* frames = data.data() + sizeof h;
    const std::uint8_t* actions = frames + h.count * fb;
    const std::uint8_t* flags = actions + h.count * A * 4;
    const std::uint8_t* states = flags + h.count;
    const std::size_t D = h.state_dim;
    const std::uint8_t* streams = states + h.count * D * 4;  // version 3
    if (gap) continuing.clear();
    gap = false;
    std::vector<float> act(A), st(D);
    for (std::uint64_t i = 0; i < count; ++i) {
      std::memcpy(act.data(), actions + i * A * 4, A * sizeof(float));
      if (D > 0) std::memcpy(st.data(), states + i * D * 4, D * sizeof(float));
      std::uint32_t stream = 0;
      if (stream_bytes) std::memcpy(&stream, streams + i * 4, 4);
      const bool first = (flags[i] & 1) || !continuing.count(stream);
      continuing.insert(stream);
      appendStep(frames + i * fb, act.data(), first, flags[i] & 2, D > 0 ? st.data() : nullptr, stream);
    }
    ++rep.chunks_loaded;
    rep.steps += count;
    rep.steps_dropped += h.count - count;
    last_loaded_chunk_ = k;
    last_loaded_steps_ = count;
  }
  // Steps of chunk files beyond the mark (not read: counted from their headers).
  if (upto)
    for (auto it = files.upper_bound(upto->chunk); it != files.end(); ++it) {
      std::ifstream in(it->second, std::ios::binary);
      ChunkHeader h;
      if (in.read(reinterpret_cast<char*>(&h), sizeof h) && std::memcmp(h.magic, kMagic, 8) == 0 &&
          h.count <= (1ull << 32))
        rep.steps_dropped += h.count;
    }
  if (!save_dir_.empty()) chunk_origin_ = end_;  // loaded steps are on disk already
  return rep;
}

}  // namespace drs::core
