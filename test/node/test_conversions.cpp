// Plain gtest (no roscore): the image conversion every node applies to the images it takes
// (goal images, Experience from bags and the live topic), fed random and adversarial sizes,
// steps, encodings and lengths. Nothing may crash or allocate beyond the pixel limit.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <random>
#include <string>
#include <vector>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/node/conversions.hpp"

using namespace drs;
using namespace drs::node;

namespace {

sensor_msgs::Image message(std::uint32_t w, std::uint32_t h, std::uint32_t step, const std::string& enc,
                           std::size_t bytes) {
  sensor_msgs::Image m;
  m.width = w;
  m.height = h;
  m.step = step;
  m.encoding = enc;
  m.data.assign(bytes, 7);
  return m;
}

int channelsOf(const std::string& enc) {
  if (enc == "rgb8" || enc == "bgr8") return 3;
  if (enc == "rgba8" || enc == "bgra8") return 4;
  return enc == "mono8" ? 1 : 0;
}

// Caps the address space for the rest of the test binary: an allocation the size checks should
// have prevented then throws std::bad_alloc (a test failure) instead of swapping the machine.
void capMemory() {
  rlimit r{};
  r.rlim_cur = r.rlim_max = 1ull << 31;  // 2 GiB: far above 4096 x 4096 x 3, below a wrapped size
  setrlimit(RLIMIT_AS, &r);
}

// Either refused with InvalidInput or converted to width x height rgb8 within the pixel limit.
void expectSafe(const sensor_msgs::Image& m, int size = 0) {
  try {
    core::Image img = fromImageMsg(m, size);
    const std::uint64_t w = m.width, h = m.height, row = w * channelsOf(m.encoding);
    EXPECT_LE(w * h, kMaxImagePixels);
    EXPECT_GE(m.step, row);
    EXPECT_EQ(m.data.size(), static_cast<std::size_t>(m.step) * h);
    EXPECT_EQ(img.width, size > 0 ? size : static_cast<int>(w));
    EXPECT_EQ(img.data.size(), static_cast<std::size_t>(img.width) * img.height * 3);
  } catch (const core::InvalidInput&) {
  }
}

}  // namespace

TEST(Conversions, WrappingWidthIsRefusedBeforeAllocating) {
  capMemory();
  // The crafted goal of the issue: rgba8, width 2^30 + 1, step 4, 4 bytes (width x 4 wraps to 4).
  auto m = message((1u << 30) + 1, 1, 4, "rgba8", 4);
  EXPECT_THROW(fromImageMsg(m, 64), core::InvalidInput);
  // Every channel count with a width whose row wraps round to a small step.
  for (const char* enc : {"rgb8", "bgr8", "rgba8", "bgra8", "mono8"}) {
    const std::uint32_t ch = static_cast<std::uint32_t>(channelsOf(enc));
    const std::uint32_t w = static_cast<std::uint32_t>((1ull << 32) / ch + 1);
    EXPECT_THROW(fromImageMsg(message(w, 1, w * ch, enc, 16), 64), core::InvalidInput) << enc;
    EXPECT_THROW(fromImageMsg(message(1, w, ch, enc, 16), 64), core::InvalidInput) << enc;
  }
  // step x height wraps round in 32 bits.
  EXPECT_THROW(fromImageMsg(message(1, 1u << 20, 1u << 12, "mono8", 0x1000), 64), core::InvalidInput);
}

TEST(Conversions, ImagesAboveThePixelLimitAreRefused) {
  const std::uint32_t side = 4097;  // one past 4096 x 4096 in both directions
  auto m = message(side, side, side, "mono8", static_cast<std::size_t>(side) * side);
  try {
    fromImageMsg(m, 64);
    ADD_FAILURE() << "accepted " << side << "x" << side;
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(fromImageMsg(message(4096, 4096, 4096, "mono8", 4096ull * 4096), 64));
}

TEST(Conversions, PaddedRowsAreReadAndOtherLengthsRefused) {
  // 2x2 rgb8 with 2 bytes of padding per row: pixel (1, 1) is at 8 + 3.
  auto m = message(2, 2, 8, "rgb8", 16);
  for (int i = 0; i < 16; ++i) m.data[i] = static_cast<std::uint8_t>(i);
  core::Image img = fromImageMsg(m);
  ASSERT_EQ(img.width, 2);
  EXPECT_EQ(img.at(1, 1)[0], 11);
  EXPECT_EQ(img.at(0, 1)[2], 10);
  // 32x32 rgb8 with 4000 bytes (the case: more than step x height) and with fewer.
  EXPECT_THROW(fromImageMsg(message(32, 32, 96, "rgb8", 4000)), core::InvalidInput);
  EXPECT_THROW(fromImageMsg(message(32, 32, 96, "rgb8", 3071)), core::InvalidInput);
  EXPECT_THROW(fromImageMsg(message(32, 32, 95, "rgb8", 95 * 32)), core::InvalidInput);
  EXPECT_NO_THROW(fromImageMsg(message(32, 32, 96, "rgb8", 3072)));
  EXPECT_NO_THROW(fromImageMsg(message(32, 32, 100, "rgb8", 3200)));
}

TEST(Conversions, RandomAndAdversarialMessagesNeverCrash) {
  capMemory();
  std::mt19937_64 rng(15);
  const std::vector<std::string> encodings = {"rgb8", "bgr8", "rgba8", "bgra8", "mono8", "16UC1", "",
                                              "yuv422", "RGB8"};
  const std::vector<std::uint32_t> edges = {0u, 1u, 2u, 3u, 4u, 63u, 64u, 4095u, 4096u, 4097u, 65535u, 65536u,
                                            (1u << 30) + 1, (1u << 31), 0x55555556u, 0xFFFFFFFFu};
  auto pick = [&](std::uint32_t small_max) {
    switch (rng() % 3) {
      case 0: return edges[rng() % edges.size()];
      case 1: return static_cast<std::uint32_t>(rng() % (small_max + 1));
      default: return static_cast<std::uint32_t>(rng());
    }
  };
  int accepted = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::string enc = encodings[rng() % encodings.size()];
    const std::uint32_t w = pick(80), h = pick(80);
    const int ch = std::max(1, channelsOf(enc));
    std::uint32_t step;
    switch (rng() % 4) {
      case 0: step = w * ch; break;  // may wrap, as a careless client computes it
      case 1: step = w * ch + static_cast<std::uint32_t>(rng() % 9); break;
      case 2: step = static_cast<std::uint32_t>(rng() % 400); break;
      default: step = pick(400);
    }
    // Data of the size the fields imply (when small), of a near miss, or random.
    const std::uint64_t implied = static_cast<std::uint64_t>(step) * h;
    std::size_t bytes;
    switch (rng() % 3) {
      case 0: bytes = implied <= (1u << 20) ? static_cast<std::size_t>(implied) : rng() % 5000; break;
      case 1: bytes = implied <= (1u << 20) ? static_cast<std::size_t>(implied + (rng() % 5) - 2) : 4; break;
      default: bytes = rng() % 5000;
    }
    if (bytes > (1u << 20)) bytes = rng() % 5000;
    auto m = message(w, h, step, enc, bytes);
    expectSafe(m, (rng() % 2) ? 16 : 0);
    try {
      fromImageMsg(m, 16);
      ++accepted;
    } catch (const core::InvalidInput&) {
    }
  }
  EXPECT_GT(accepted, 50);  // the generator also produces valid images, which are converted
}
