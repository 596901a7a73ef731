#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/replay.hpp"

namespace fs = std::filesystem;
using namespace drs;

namespace {

// A frame whose every byte encodes the step, so samples can be checked against their index.
drs::core::Image frameFor(std::uint64_t g, int size) {
  drs::core::Image im(size, size);
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>((g * 7 + i) % 251);
  return im;
}

core::ReplayConfig smallConfig(std::uint64_t capacity = 100, std::uint64_t chunk = 10) {
  core::ReplayConfig c;
  c.capacity = capacity;
  c.image_size = 4;
  c.action_dim = 2;
  c.chunk = chunk;
  return c;
}

void fill(core::ReplayBuffer& rb, std::uint64_t n, std::uint64_t offset = 0) {
  for (std::uint64_t g = offset; g < offset + n; ++g)
    rb.add(frameFor(g, rb.config().image_size), {static_cast<float>(g), -static_cast<float>(g)},
           g % 25 == 0, g % 25 == 24);
}

std::string tempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("drs_test_replay_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

// Identifies the step a frame was made for by its first byte's residue (frames differ by step).
std::uint64_t stepOf(const std::uint8_t* f, std::uint64_t lo, std::uint64_t hi, int size) {
  for (std::uint64_t g = lo; g < hi; ++g)
    if (std::equal(f, f + size * size * 3, frameFor(g, size).data.begin())) return g;
  return UINT64_MAX;
}

}  // namespace

TEST(Replay, RejectsBadConfigAndInputs) {
  auto c = smallConfig();
  c.chunk = 200;
  EXPECT_THROW(core::ReplayBuffer{c}, drs::core::ConfigError);
  c = smallConfig();
  c.capacity = 0;
  EXPECT_THROW(core::ReplayBuffer{c}, drs::core::ConfigError);
  core::ReplayBuffer rb(smallConfig());
  EXPECT_THROW(rb.add(frameFor(0, 5), {0.f, 0.f}, true, false), drs::core::InvalidInput);
  EXPECT_THROW(rb.add(frameFor(0, 4), {0.f}, true, false), drs::core::InvalidInput);
  EXPECT_THROW(rb.add(frameFor(0, 4), {0.f, NAN}, true, false), drs::core::InvalidInput);
  EXPECT_EQ(rb.size(), 0u);
  std::mt19937_64 rng(1);
  EXPECT_THROW(rb.sample(2, 3, rng), drs::core::InvalidInput);
}

TEST(Replay, CapacityDropsOldestFirst) {
  core::ReplayBuffer rb(smallConfig(100));
  fill(rb, 250);
  EXPECT_EQ(rb.size(), 100u);
  EXPECT_EQ(rb.begin(), 150u);
  EXPECT_EQ(rb.end(), 250u);
  EXPECT_THROW(rb.frame(149), drs::core::InvalidInput);
  for (std::uint64_t g = 150; g < 250; ++g) {
    EXPECT_TRUE(std::equal(rb.frame(g), rb.frame(g) + rb.frameBytes(), frameFor(g, 4).data.begin()));
    EXPECT_EQ(rb.action(g)[0], static_cast<float>(g));
    EXPECT_EQ(rb.isFirst(g), g % 25 == 0);
    EXPECT_EQ(rb.isLast(g), g % 25 == 24);
  }
}

TEST(Replay, SequencesAreContiguousAndInBounds) {
  core::ReplayBuffer rb(smallConfig(100));
  fill(rb, 237);
  std::mt19937_64 rng(3);
  std::set<std::uint64_t> starts;
  for (int rep = 0; rep < 50; ++rep) {
    auto b = rb.sample(8, 20, rng);
    ASSERT_EQ(b.frames.size(), 8u * 20 * 48);
    for (int i = 0; i < 8; ++i) {
      starts.insert(b.start[i]);
      ASSERT_GE(b.start[i], rb.begin());
      ASSERT_LE(b.start[i] + 20, rb.end());
      for (int t = 0; t < 20; ++t) {
        const std::uint64_t g = b.start[i] + t;
        const std::size_t j = i * 20 + t;
        ASSERT_EQ(stepOf(b.frames.data() + j * 48, g, g + 1, 4), g);
        ASSERT_EQ(b.actions[j * 2], static_cast<float>(g));
        ASSERT_EQ(b.is_first[j], g % 25 == 0);
      }
    }
  }
  // Starts cover the whole valid range [137, 217], including both ends.
  EXPECT_EQ(*starts.begin(), 137u);
  EXPECT_EQ(*starts.rbegin(), 217u);
}

TEST(Replay, PairsStayInBoundsWithRequestedGap) {
  core::ReplayBuffer rb(smallConfig(100));
  fill(rb, 180);
  std::mt19937_64 rng(5);
  auto pairs = rb.samplePairs(2000, 0, 15, rng);
  std::set<int> ks;
  for (auto [a, b] : pairs) {
    ASSERT_GE(a, rb.begin());
    ASSERT_LT(b, rb.end());
    ASSERT_LE(a, b);
    ks.insert(static_cast<int>(b - a));
  }
  EXPECT_EQ(ks.size(), 16u);
  EXPECT_THROW(rb.samplePairs(1, 0, 100, rng), drs::core::InvalidInput);
}

TEST(Replay, SaveLoadRoundTripsBitForBit) {
  const std::string dir = tempDir("roundtrip");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fill(rb, 47);
    // 4 completed chunks are on disk before any flush; the open one only after flush().
    int files = 0;
    for (auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".drsr";
    EXPECT_EQ(files, 4);
    rb.flush();
  }
  core::ReplayBuffer a(smallConfig(1000, 10));
  fill(a, 47);
  core::ReplayBuffer b(smallConfig(1000, 10));
  auto rep = b.load(dir);
  EXPECT_EQ(rep.chunks_loaded, 5);
  EXPECT_EQ(rep.chunks_skipped, 0);
  EXPECT_EQ(rep.steps, 47u);
  ASSERT_EQ(b.size(), 47u);
  for (std::uint64_t g = 0; g < 47; ++g) {
    EXPECT_EQ(0, std::memcmp(a.frame(g), b.frame(g), a.frameBytes()));
    EXPECT_EQ(0, std::memcmp(a.action(g), b.action(g), 2 * sizeof(float)));
    EXPECT_EQ(a.isFirst(g), b.isFirst(g));
    EXPECT_EQ(a.isLast(g), b.isLast(g));
  }
  fs::remove_all(dir);
}

TEST(Replay, CorruptAndTruncatedChunksAreSkippedAndCounted) {
  const std::string dir = tempDir("corrupt");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fill(rb, 50);
  }
  {  // flip one byte in chunk 1, truncate chunk 3
    std::fstream f(fs::path(dir) / core::ReplayBuffer::chunkName(1), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    char c = 0x5a;
    f.write(&c, 1);
  }
  fs::resize_file(fs::path(dir) / core::ReplayBuffer::chunkName(3), 77);
  std::ofstream(fs::path(dir) / "chunk_000000004.drsr.tmp") << "leftover temp file is ignored";
  core::ReplayBuffer b(smallConfig(1000, 10));
  auto rep = b.load(dir);
  EXPECT_EQ(rep.chunks_loaded, 3);
  EXPECT_EQ(rep.chunks_skipped, 2);
  ASSERT_EQ(b.size(), 30u);
  // Loaded: chunks 0, 2, 4 = original steps 0-9, 20-29, 40-49, contiguous in the buffer.
  const std::uint64_t orig[3] = {0, 20, 40};
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 10; ++i) {
      const std::uint64_t g = c * 10 + i, o = orig[c] + i;
      EXPECT_EQ(0, std::memcmp(b.frame(g), frameFor(o, 4).data.data(), 48));
      // A step after a gap starts an episode so no sequence joins unrelated frames silently.
      EXPECT_EQ(b.isFirst(g), o % 25 == 0 || (i == 0 && c > 0)) << g;
    }
  fs::remove_all(dir);
}

TEST(Replay, MismatchedChunkThrowsNamingFile) {
  const std::string dir = tempDir("mismatch");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fill(rb, 10);
  }
  auto c = smallConfig(1000, 10);
  c.action_dim = 3;
  core::ReplayBuffer b(c);
  try {
    b.load(dir);
    FAIL() << "expected DataError";
  } catch (const drs::core::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("chunk_000000000.drsr"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("action_dim 2"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Replay, ContinuesNumberingInAnExistingDirectory) {
  const std::string dir = tempDir("append");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fill(rb, 20);
  }
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.load(dir);
    rb.setSaveDir(dir);
    fill(rb, 15, 20);
    rb.flush();
  }
  core::ReplayBuffer b(smallConfig(1000, 10));
  auto rep = b.load(dir);
  EXPECT_EQ(rep.chunks_loaded, 4);
  ASSERT_EQ(b.size(), 35u);
  for (std::uint64_t g = 0; g < 35; ++g) EXPECT_EQ(0, std::memcmp(b.frame(g), frameFor(g, 4).data.data(), 48));
  EXPECT_FALSE(b.isFirst(20));  // the second session continued the same stream
  fs::remove_all(dir);
}

TEST(Replay, LoadBeyondCapacityKeepsNewest) {
  const std::string dir = tempDir("cap");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fill(rb, 60);
  }
  core::ReplayBuffer b(smallConfig(25, 10));
  b.load(dir);
  EXPECT_EQ(b.size(), 25u);
  EXPECT_EQ(0, std::memcmp(b.frame(b.begin()), frameFor(35, 4).data.data(), 48));
  fs::remove_all(dir);
}

namespace {

// Standard CRC-32 (zlib's), bit by bit: the checksum of a hand-made chunk file.
std::uint32_t crc32Ref(const std::vector<std::uint8_t>& d) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (auto b : d) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}

std::vector<float> truthFor(std::uint64_t g) {
  return {0.5f * static_cast<float>(g), -1.0f * static_cast<float>(g), 0.01f * static_cast<float>(g)};
}

}  // namespace

// Ground truth rides beside each step: it survives save and load, a truncated chunk does not
// take it out of step with the frames, and a step added without it reads as unknown (NaN).
TEST(Replay, GroundTruthSurvivesSaveLoadAndTruncatedChunks) {
  const auto dir = tempDir("truth");
  auto c = smallConfig(100, 10);
  c.state_dim = 3;
  {
    core::ReplayBuffer rb(c);
    rb.setSaveDir(dir);
    for (std::uint64_t g = 0; g < 30; ++g)
      rb.add(frameFor(g, 4), {0.f, 0.f}, g == 0, false, g == 7 ? std::vector<float>{} : truthFor(g));
    auto b = rb.gather({5}, 4);
    ASSERT_EQ(b.state_dim, 3);
    EXPECT_FLOAT_EQ(b.state[0 * 3 + 0], 2.5f);
    EXPECT_TRUE(std::isnan(b.state[2 * 3 + 1])) << "step 7 was added without ground truth";
  }
  // Cut the middle chunk short: its steps are skipped, the others keep their own truth.
  const fs::path mid = fs::path(dir) / core::ReplayBuffer::chunkName(1);
  fs::resize_file(mid, fs::file_size(mid) - 9);
  int S = 0, A = 0, D = -1;
  ASSERT_TRUE(core::ReplayBuffer::probe(dir, &S, &A, &D));
  EXPECT_EQ(D, 3);
  core::ReplayBuffer back(c);
  auto rep = back.load(dir);
  EXPECT_EQ(rep.chunks_skipped, 1);
  ASSERT_EQ(back.size(), 20u);
  for (std::uint64_t i = 0; i < back.size(); ++i) {
    const std::uint64_t g = back.begin() + i, orig = i < 10 ? i : i + 10;
    EXPECT_EQ(stepOf(back.frame(g), 0, 30, 4), orig);
    const float* s = back.state(g);
    if (orig == 7) {
      EXPECT_TRUE(std::isnan(s[0]));
    } else {
      EXPECT_FLOAT_EQ(s[0], truthFor(orig)[0]);
      EXPECT_FLOAT_EQ(s[1], truthFor(orig)[1]);
      EXPECT_FLOAT_EQ(s[2], truthFor(orig)[2]);
    }
  }
  // A buffer that keeps a different number of values refuses the chunks, naming the file.
  auto other = c;
  other.state_dim = 5;
  core::ReplayBuffer wrong(other);
  EXPECT_THROW(wrong.load(dir), drs::core::DataError);
  fs::remove_all(dir);
}

// Replay written before ground truth was kept (chunk version 1) still loads; its steps have no
// ground truth, and a buffer without a state channel reads both versions.
TEST(Replay, VersionOneChunksLoadWithoutGroundTruth) {
  const auto dir = tempDir("v1");
  fs::create_directories(dir);
  const std::uint64_t n = 6;
  std::vector<std::uint8_t> d;
  auto put = [&](const void* p, std::size_t k) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    d.insert(d.end(), b, b + k);
  };
  const char magic[8] = {'D', 'R', 'S', 'R', 'E', 'P', 'L', '1'};
  const std::uint32_t version = 1, size = 4, adim = 2, reserved = 0;
  const std::uint64_t start = 0;
  put(magic, 8);
  put(&version, 4);
  put(&size, 4);
  put(&adim, 4);
  put(&reserved, 4);
  put(&start, 8);
  put(&n, 8);
  for (std::uint64_t g = 0; g < n; ++g) put(frameFor(g, 4).data.data(), 48);
  for (std::uint64_t g = 0; g < n; ++g) {
    const float a[2] = {static_cast<float>(g), 0.f};
    put(a, 8);
  }
  for (std::uint64_t g = 0; g < n; ++g) {
    const std::uint8_t f = g == 0 ? 1 : 0;
    put(&f, 1);
  }
  const std::uint32_t crc = crc32Ref(d);
  put(&crc, 4);
  {
    std::ofstream f(fs::path(dir) / core::ReplayBuffer::chunkName(0), std::ios::binary);
    f.write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size()));
  }
  int S = 0, A = 0, D = -1;
  ASSERT_TRUE(core::ReplayBuffer::probe(dir, &S, &A, &D));
  EXPECT_EQ(D, 0);
  auto c = smallConfig(100, 10);
  c.state_dim = 3;
  core::ReplayBuffer rb(c);
  auto rep = rb.load(dir);
  EXPECT_EQ(rep.chunks_loaded, 1);
  ASSERT_EQ(rb.size(), n);
  EXPECT_EQ(stepOf(rb.frame(3), 0, n, 4), 3u);
  EXPECT_FLOAT_EQ(rb.action(3)[0], 3.f);
  EXPECT_TRUE(std::isnan(rb.state(3)[0]));
  EXPECT_EQ(rb.streams(), std::vector<std::uint32_t>{0});  // written before streams: one stream, 0
  core::ReplayBuffer plain(smallConfig(100, 10));
  plain.load(dir);
  EXPECT_EQ(plain.size(), n);
  EXPECT_THROW(plain.state(0), drs::core::InvalidInput);
  fs::remove_all(dir);
}

namespace {

// Steps of `streams` senders interleaved one by one, as a trainer receives them from several
// actors: step k of stream s has action {k, s} and a frame that encodes (s, k). No step is
// marked is_first by its sender.
void fillInterleaved(core::ReplayBuffer& rb, int streams, std::uint64_t per_stream) {
  for (std::uint64_t k = 0; k < per_stream; ++k)
    for (int s = 0; s < streams; ++s)
      rb.add(frameFor(1000 * s + k, rb.config().image_size), {static_cast<float>(k), static_cast<float>(s)}, false,
             false, {}, static_cast<std::uint32_t>(10 + s));
}

// Every sequence of `b` is consecutive steps of one stream (actions {k, s}: k counts up by one,
// s is constant and matches the batch's stream ids).
void expectWithinStreams(const drs::core::ReplayBatch& b) {
  for (int i = 0; i < b.batch; ++i) {
    const std::size_t j0 = static_cast<std::size_t>(i) * b.length;
    const float s = b.actions[j0 * 2 + 1], k0 = b.actions[j0 * 2];
    for (int t = 0; t < b.length; ++t) {
      const std::size_t j = j0 + t;
      ASSERT_EQ(b.actions[j * 2 + 1], s) << "sequence " << i << " crosses streams at t=" << t;
      ASSERT_EQ(b.actions[j * 2], k0 + static_cast<float>(t)) << "sequence " << i << " skips a step at t=" << t;
      ASSERT_EQ(b.stream[j], static_cast<std::uint32_t>(10 + s));
      ASSERT_EQ(stepOf(b.frames.data() + j * 48, 1000 * static_cast<std::uint64_t>(s) + static_cast<std::uint64_t>(k0) + t,
                       1000 * static_cast<std::uint64_t>(s) + static_cast<std::uint64_t>(k0) + t + 1, 4),
                1000 * static_cast<std::uint64_t>(s) + static_cast<std::uint64_t>(k0) + t);
    }
  }
}

}  // namespace

// Three senders interleaved step by step: a sampled sequence never crosses from one to another
// (with one stream for all, almost every window of 8 would), every sender's first step starts an
// episode, and sampling covers every stream.
TEST(ReplayStreams, SampledSequencesNeverCrossStreams) {
  core::ReplayBuffer rb(smallConfig(1000, 10));
  fillInterleaved(rb, 3, 40);
  EXPECT_EQ(rb.streams(), (std::vector<std::uint32_t>{10, 11, 12}));
  EXPECT_EQ(rb.streamSize(11), 40u);
  EXPECT_EQ(rb.windows(8), 3u * 33);
  for (std::uint64_t g = rb.begin(); g < rb.end(); ++g) EXPECT_EQ(rb.isFirst(g), g < 3) << g;
  std::mt19937_64 rng(7);
  std::set<float> seen_streams, seen_k0;
  for (int rep = 0; rep < 100; ++rep) {
    const auto b = rb.sample(8, 8, rng);
    expectWithinStreams(b);
    for (int i = 0; i < 8; ++i) {
      seen_streams.insert(b.actions[i * 8 * 2 + 1]);
      seen_k0.insert(b.actions[i * 8 * 2]);
    }
  }
  EXPECT_EQ(seen_streams.size(), 3u);
  EXPECT_EQ(*seen_k0.begin(), 0.f);
  EXPECT_EQ(*seen_k0.rbegin(), 32.f);  // the last window of a stream: steps 32..39
  // gather follows the start's stream; a start too close to its stream's end is refused.
  const std::uint64_t g5 = 3 * 5 + 1;  // step 5 of stream 11
  expectWithinStreams(rb.gather({g5}, 8));
  EXPECT_THROW(rb.gather({3 * 35 + 1}, 8), drs::core::InvalidInput);
  // Pairs lie in one stream, k steps apart in it.
  for (auto [a, b] : rb.samplePairs(500, 0, 15, rng)) {
    ASSERT_EQ(rb.stream(a), rb.stream(b));
    ASSERT_EQ(rb.action(b)[0] - rb.action(a)[0], static_cast<float>((b - a) / 3));
  }
}

// A stream shorter than a sequence is never sampled from; none long enough is an error that says so.
TEST(ReplayStreams, ShortStreamsAreNotSampled) {
  core::ReplayBuffer rb(smallConfig(1000, 10));
  fillInterleaved(rb, 2, 5);
  EXPECT_EQ(rb.windows(8), 0u);
  std::mt19937_64 rng(1);
  try {
    rb.sample(2, 8, rng);
    FAIL() << "sampled 8 steps from streams of 5";
  } catch (const drs::core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no stream holds 8 steps (10 steps in 2 streams)"), std::string::npos) << e.what();
  }
  for (int k = 0; k < 20; ++k)
    rb.add(frameFor(5000 + k, 4), {static_cast<float>(k), 7.f}, k == 0, false, {}, 3);
  EXPECT_EQ(rb.windows(8), 13u);
  for (int rep = 0; rep < 20; ++rep) {
    const auto b = rb.sample(4, 8, rng);
    for (auto s : b.stream) ASSERT_EQ(s, 3u);
  }
}

// One stream samples exactly as replay did before streams: a uniform start in [begin, end - T]
// from the same draws (runs stay bit-for-bit reproducible across the change).
TEST(ReplayStreams, OneStreamDrawsTheSameStartsAsBefore) {
  core::ReplayBuffer rb(smallConfig(100));
  fill(rb, 237);
  std::mt19937_64 a(11), b(11);
  std::uniform_int_distribution<std::uint64_t> before(rb.begin(), rb.end() - 20);
  for (int rep = 0; rep < 20; ++rep) {
    const auto batch = rb.sample(4, 20, a);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(batch.start[i], before(b));
  }
}

// The ring drops the oldest steps whatever their stream; what stays is still sampled per stream.
TEST(ReplayStreams, CapacityDropsOldestAcrossStreams) {
  core::ReplayBuffer rb(smallConfig(50, 10));
  fillInterleaved(rb, 3, 40);  // 120 steps: the newest 50 stay
  EXPECT_EQ(rb.size(), 50u);
  std::uint64_t held = 0;
  for (auto s : rb.streams()) held += rb.streamSize(s);
  EXPECT_EQ(held, 50u);
  EXPECT_EQ(rb.windows(8), 50u - 3 * 7);
  std::mt19937_64 rng(3);
  for (int rep = 0; rep < 50; ++rep) {
    const auto b = rb.sample(8, 8, rng);
    expectWithinStreams(b);
    for (auto g : b.start) ASSERT_GE(g, rb.begin());
  }
}

// Streams survive save and load; after a missing chunk every stream starts an episode again.
TEST(ReplayStreams, StreamsSurviveSaveLoadAndGapsStartEpisodesInEach) {
  const auto dir = tempDir("streams");
  {
    core::ReplayBuffer rb(smallConfig(1000, 10));
    rb.setSaveDir(dir);
    fillInterleaved(rb, 3, 40);  // 12 chunks of 10 steps
  }
  {
    core::ReplayBuffer b(smallConfig(1000, 10));
    b.load(dir);
    ASSERT_EQ(b.size(), 120u);
    EXPECT_EQ(b.streams(), (std::vector<std::uint32_t>{10, 11, 12}));
    for (std::uint64_t g = 0; g < 120; ++g) {
      EXPECT_EQ(b.stream(g), 10 + g % 3);
      EXPECT_EQ(b.isFirst(g), g < 3) << g;
    }
    std::mt19937_64 rng(5);
    for (int rep = 0; rep < 20; ++rep) expectWithinStreams(b.sample(8, 8, rng));
  }
  fs::remove(fs::path(dir) / core::ReplayBuffer::chunkName(5));  // steps 50..59
  core::ReplayBuffer c(smallConfig(1000, 10));
  c.load(dir);
  ASSERT_EQ(c.size(), 110u);
  for (std::uint64_t g = 50; g < 53; ++g) EXPECT_TRUE(c.isFirst(g)) << g;  // each stream's step after the gap
  EXPECT_FALSE(c.isFirst(53));
  fs::remove_all(dir);
}
