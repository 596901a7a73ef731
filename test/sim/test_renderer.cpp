#include <gtest/gtest.h>

#include <cmath>

#include "dr_strategy/sim/renderer.hpp"

using namespace drs;
using namespace drs::sim;

namespace {
SceneBox box(double x0, double y0, double z0, double x1, double y1, double z1, Color c, BoxKind k) {
  SceneBox b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  b.color = c;
  b.kind = k;
  return b;
}
const Color kRed{1, 0, 0}, kBlue{0, 0, 1}, kGreen{0, 1, 0};
}  // namespace

TEST(Renderer, TopDownPutsKnownColoursAtKnownPlaces) {
  // Red floor on x < 0, blue floor on x > 0, a green box over the top-right quadrant.
  std::vector<SceneBox> boxes = {box(-1, -1, -0.1, 0, 1, 0, kRed, BoxKind::Floor),
                                 box(0, -1, -0.1, 1, 1, 0, kBlue, BoxKind::Floor),
                                 box(0.5, 0.5, 0, 1, 1, 0.5, kGreen, BoxKind::Wall)};
  Renderer r(32, 32, boxes, Color{0, 0, 0}, FloorStyle{});
  core::Image img = r.topDown(0, 0, 1, 1);
  ASSERT_EQ(img.width, 32);
  EXPECT_EQ(img.at(4, 16)[0], 255);   // left: red
  EXPECT_EQ(img.at(4, 16)[2], 0);
  EXPECT_EQ(img.at(20, 28)[2], 255);  // right, bottom: blue
  EXPECT_EQ(img.at(28, 3)[1], 255);   // right, top (+y is up): green box drawn over the floor
  EXPECT_EQ(img.at(28, 3)[2], 0);
  // A window outside the scene shows the clear colour.
  core::Image away = r.topDown(10, 10, 1, 1);
  EXPECT_EQ(away.at(16, 16)[0] + away.at(16, 16)[1] + away.at(16, 16)[2], 0);
}

TEST(Renderer, CheckerFloorAlternatesByTile) {
  std::vector<SceneBox> boxes = {box(0, 0, -0.1, 4, 4, 0, Color{1, 1, 1}, BoxKind::Floor)};
  Renderer r(40, 40, boxes, Color{0, 0, 0}, FloorStyle{1.0, 0.5});
  core::Image img = r.topDown(2, 2, 2, 2);  // 10 pixels per tile
  int a = img.at(5, 35)[0], b = img.at(15, 35)[0], c = img.at(15, 25)[0];
  EXPECT_NE(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(std::max(a, b), 255);
  EXPECT_NEAR(std::min(a, b), 127, 2);
}

TEST(Renderer, FirstPersonLooksAlongYaw) {
  // A red wall 2 units east, a blue wall 2 units north.
  std::vector<SceneBox> boxes = {box(2, -5, 0, 3, 5, 2, kRed, BoxKind::Wall),
                                 box(-5, 2, 0, 5, 3, 2, kBlue, BoxKind::Wall)};
  Renderer r(32, 32, boxes, Color{0, 0, 0}, FloorStyle{});
  core::Image east = r.firstPerson(0, 0, 0.5, 0.0, 60);
  EXPECT_GT(east.at(16, 16)[0], 150);
  EXPECT_EQ(east.at(16, 16)[2], 0);
  core::Image north = r.firstPerson(0, 0, 0.5, M_PI / 2, 60);
  EXPECT_GT(north.at(16, 16)[2], 150);
  EXPECT_EQ(north.at(16, 16)[0], 0);
  // Two renderers (two GL contexts) interleave without disturbing each other.
  Renderer other(16, 16, {box(-1, -1, -0.1, 1, 1, 0, kGreen, BoxKind::Floor)}, Color{0, 0, 0}, FloorStyle{});
  EXPECT_EQ(other.topDown(0, 0, 1, 1).at(8, 8)[1], 255);
  EXPECT_EQ(r.firstPerson(0, 0, 0.5, 0.0, 60).data, east.data);
}

TEST(Renderer, SupersamplingShowsMovesSmallerThanAPixel) {
  // Red floor left of x = 0, blue right; a 16-pixel window 2 units wide (a pixel = 0.125 units).
  std::vector<SceneBox> boxes = {box(-5, -5, -0.1, 0, 5, 0, kRed, BoxKind::Floor),
                                 box(0, -5, -0.1, 5, 5, 0, kBlue, BoxKind::Floor)};
  auto edgeColumns = [&](int k, double cx) {
    Renderer r(16, 16, boxes, Color{0, 0, 0}, FloorStyle{}, k);
    core::Image img = r.topDown(cx, 0, 1, 1);
    EXPECT_EQ(img.width, 16);
    EXPECT_EQ(img.height, 16);
    std::vector<int> red;
    for (int x = 0; x < 16; ++x) red.push_back(img.at(x, 8)[0]);
    return red;
  };
  // The edge sits at x = 0 in the world; moving the window by 0.06 units (half a pixel) moves
  // it by half a pixel. With 1 sample per pixel the image may not change at all; with 2 x 2
  // samples the edge pixel turns half red.
  auto a2 = edgeColumns(2, 0.0), b2 = edgeColumns(2, 0.0625);
  EXPECT_NE(a2, b2);
  bool blended = false;
  for (int v : b2) blended |= v > 60 && v < 195;
  EXPECT_TRUE(blended) << "an edge pixel averages red and blue";
  // The image keeps its size and its colours away from the edge.
  EXPECT_EQ(a2.front(), 255);
  EXPECT_EQ(a2.back(), 0);
  EXPECT_THROW(Renderer(16, 16, boxes, Color{0, 0, 0}, FloorStyle{}, 9), std::exception);
}
