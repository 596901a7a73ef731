// The route graph (src/agent/routes.cpp) on synthetic 2-D "deters": a U-shaped corridor whose two
// arm ends are near each other but joined only through the bottom, and an island never reached.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/agent/routes.hpp"
#include "dr_strategy/core/error.hpp"

using namespace drs;
using namespace drs::agent;

namespace {

// A point along the U at arc length s in [0, 24]: up the left arm (x = 0) from y = 10 to 0, across
// the bottom to x = 4, up the right arm to y = 10.
std::pair<float, float> onU(double s) {
  if (s <= 10) return {0.0f, static_cast<float>(10 - s)};
  if (s <= 14) return {static_cast<float>(s - 10), 0.0f};
  return {4.0f, static_cast<float>(s - 14)};
}

struct Walks {
  std::vector<float> deters;
  std::vector<std::uint8_t> first;
  int B = 0, T = 0;
  void add(const std::vector<std::pair<float, float>>& seq) {
    T = static_cast<int>(seq.size());
    ++B;
    for (size_t t = 0; t < seq.size(); ++t) {
      deters.push_back(seq[t].first);
      deters.push_back(seq[t].second);
      first.push_back(t == 0);
    }
  }
};

// Walks there and back along the U in steps of 0.2 (sequences of 40 steps), and an island at
// (20, 20) visited by sequences of its own.
Walks uWalks() {
  Walks w;
  for (int k = 0; k < 24; ++k) {
    std::vector<std::pair<float, float>> seq;
    const double s0 = k;                    // starts along the U
    const double dir = k % 2 ? -1.0 : 1.0;  // there and back
    for (int t = 0; t < 40; ++t) {
      double s = s0 + dir * 0.2 * t;
      s = std::fmod(std::fabs(s), 48.0);
      if (s > 24) s = 48 - s;
      seq.push_back(onU(s));
    }
    w.add(seq);
  }
  for (int k = 0; k < 2; ++k) {
    std::vector<std::pair<float, float>> seq;
    for (int t = 0; t < 40; ++t) seq.push_back({20.0f + 0.05f * (t % 5), 20.0f});
    w.add(seq);
  }
  return w;
}

RouteConfig cfg12() {
  RouteConfig c;
  c.mode = "graph";
  c.nodes = 13;
  c.min_edge = 2;
  c.iters = 20;
  return c;
}

}  // namespace

TEST(RouteGraph, RoutesGoAroundTheWallNotAcrossIt) {
  Walks w = uWalks();
  RouteGraph g;
  EXPECT_TRUE(g.empty());
  g.build(w.deters, w.first, w.B, w.T, 2, cfg12(), 1);
  ASSERT_EQ(g.nodes(), 13);
  const float left_top[2] = {0, 10}, right_top[2] = {4, 10}, island[2] = {20, 20};
  const int a = g.node(left_top), b = g.node(right_top), c = g.node(island);
  ASSERT_NE(a, b);
  // The arm ends are 4 apart, 24 along the corridor: the route walks the corridor.
  EXPECT_GE(g.hops(a, b), 4);
  EXPECT_EQ(g.hops(a, a), 0);
  EXPECT_EQ(g.nextHop(a, a), a);
  // Hop by hop from the left arm's end: down the left arm, across, up the right arm; each hop a
  // neighbour (centres under 4 apart) and one hop nearer.
  int at = a, steps = 0;
  double lowest = 10;
  while (at != b && steps++ < 20) {
    const int next = g.nextHop(at, b);
    ASSERT_GE(next, 0);
    EXPECT_EQ(g.hops(next, b), g.hops(at, b) - 1);
    const float* p = g.centre(at);
    const float* q = g.centre(next);
    EXPECT_LT(std::hypot(p[0] - q[0], p[1] - q[1]), 4.0);
    lowest = std::min(lowest, static_cast<double>(q[1]));
    at = next;
  }
  EXPECT_EQ(at, b);
  EXPECT_LT(lowest, 1.5);  // it went down to the bottom
  // The island is its own node, and nothing leads there or back.
  EXPECT_NE(c, a);
  EXPECT_EQ(g.nextHop(a, c), -1);
  EXPECT_EQ(g.hops(c, a), -1);
  EXPECT_LT(g.reachable(), 1.0);
}

TEST(RouteGraph, OneStrayTransitionMakesNoEdgeAndEpisodeStartsNone) {
  Walks w = uWalks();
  // One walk that jumps from the left arm's end to the right arm's once, mid-sequence.
  std::vector<std::pair<float, float>> jump;
  for (int t = 0; t < 20; ++t) jump.push_back({0, 10});
  for (int t = 0; t < 20; ++t) jump.push_back({4, 10});
  w.add(jump);
  RouteGraph strict, loose;
  strict.build(w.deters, w.first, w.B, w.T, 2, cfg12(), 1);
  RouteConfig c = cfg12();
  c.min_edge = 1;
  loose.build(w.deters, w.first, w.B, w.T, 2, c, 1);
  const float left_top[2] = {0, 10}, right_top[2] = {4, 10};
  EXPECT_GE(strict.hops(strict.node(left_top), strict.node(right_top)), 4);
  EXPECT_EQ(loose.hops(loose.node(left_top), loose.node(right_top)), 1);
  EXPECT_GT(loose.edges(), strict.edges());

  // The same jump across an episode start (a reset, not a step) makes no edge at any min_edge.
  Walks r = uWalks();
  r.add(jump);
  r.first[static_cast<size_t>(r.B - 1) * r.T + 20] = 1;
  RouteGraph reset;
  reset.build(r.deters, r.first, r.B, r.T, 2, c, 1);
  EXPECT_GE(reset.hops(reset.node(left_top), reset.node(right_top)), 4);
}

TEST(RouteGraph, RefusesTooFewStatesAndMisshapenInputAndTakesAStillReplay) {
  RouteGraph g;
  RouteConfig c = cfg12();
  std::vector<float> d(2 * 10, 0.0f);
  std::vector<std::uint8_t> f(10, 0);
  EXPECT_THROW(g.build(d, f, 1, 10, 2, c, 1), core::InvalidInput);  // 10 states for 13 nodes
  EXPECT_THROW(g.build(d, f, 2, 10, 2, c, 1), core::InvalidInput);  // not B * T * D
  Walks w = uWalks();
  c.warmup = w.T;
  EXPECT_THROW(g.build(w.deters, w.first, w.B, w.T, 2, c, 1), core::InvalidInput);  // nothing left after the warm-up
  // An agent that never moved: every state the same. A graph of copies, no edges, no crash.
  std::vector<float> still(2 * 40 * 2, 1.0f);
  std::vector<std::uint8_t> f2(2 * 40, 0);
  c.warmup = 5;
  g.build(still, f2, 2, 40, 2, c, 1);
  EXPECT_EQ(g.nodes(), 13);
  EXPECT_EQ(g.edges(), 0);
  const float p[2] = {1, 1};
  ASSERT_GE(g.node(p), 0);
  EXPECT_NEAR(g.reachable(), 1.0 / 13, 1e-12);  // each node reaches only itself
  EXPECT_EQ(g.nextHop(g.node(p), g.node(p)), g.node(p));
}

namespace {

// The U with one stray jump from the left arm's end to the right arm's (min_edge 1): an edge
// across the wall that no driving can follow.
RouteGraph shortcutGraph() {
  Walks w = uWalks();
  std::vector<std::pair<float, float>> jump;
  for (int t = 0; t < 20; ++t) jump.push_back({0, 10});
  for (int t = 0; t < 20; ++t) jump.push_back({4, 10});
  w.add(jump);
  RouteConfig c = cfg12();
  c.min_edge = 1;
  RouteGraph g;
  g.build(w.deters, w.first, w.B, w.T, 2, c, 1);
  return g;
}

// A driver on the U: a hop is made after `per_hop` steps unless it crosses the wall (from one arm
// to the other above the bottom), which is never made; with `bounce`, `per_hop` steps against the
// wall push the agent back to the node it came from. Returns the steps to reach `to` (-1: not
// within `limit`) and the lowest centre it passed.
struct Drive {
  int steps = -1;
  double lowest = 10;
};
Drive drive(const RouteGraph& g, RouteFollower& f, int from, int to, int per_hop, int limit, bool bounce = false) {
  Drive d;
  int at = from, came_from = -1, tried = -1, waited = 0;
  for (int t = 1; t <= limit; ++t) {
    const int next = f.hop(at, to);
    if (next < 0) return d;
    if (next != tried) tried = next, waited = 0;
    const float* p = g.centre(at);
    const float* q = g.centre(next);
    const bool wall = std::fabs(p[0] - q[0]) > 2 && p[1] > 1.5f && q[1] > 1.5f;
    if (wall && bounce && came_from >= 0 && ++waited >= per_hop) {
      std::swap(at, came_from);
      tried = -1;
    } else if (!wall && ++waited >= per_hop) {
      came_from = at;
      at = next;
      d.lowest = std::min(d.lowest, static_cast<double>(q[1]));
      if (at == to) {
        d.steps = t;
        return d;
      }
    }
  }
  return d;
}

}  // namespace

TEST(RouteFollower, DropsAHopThatIsNotMadeAndGoesAroundTheWall) {
  const RouteGraph g = shortcutGraph();
  const float left_top[2] = {0, 10}, right_top[2] = {4, 10};
  const int a = g.node(left_top), b = g.node(right_top);
  ASSERT_EQ(g.hops(a, b), 1);  // the stray jump is the shortest route

  // Without patience the route keeps trying the jump: never there.
  RouteFollower stubborn(0);
  stubborn.reset(g);
  EXPECT_EQ(drive(g, stubborn, a, b, 3, 400).steps, -1);
  EXPECT_EQ(stubborn.dropped(), 0);

  // With patience 5 and hops that take 3 steps each: only the jump is dropped (a hop being made is
  // progress), and the way goes down the arm, across the bottom and up.
  RouteFollower f(5);
  f.reset(g);
  const Drive d = drive(g, f, a, b, 3, 400);
  EXPECT_GT(d.steps, 0);
  EXPECT_LT(d.lowest, 1.5);
  EXPECT_EQ(f.dropped(), 1);
  EXPECT_GE(f.hops(a, b), 4);
  EXPECT_EQ(g.hops(a, b), 1);  // the graph itself is unchanged

  // A new target starts from the whole graph again; so does reset().
  EXPECT_GE(f.hop(b, a), 0);
  EXPECT_EQ(f.dropped(), 0);
  EXPECT_EQ(f.hops(a, b), 1);
  EXPECT_GE(drive(g, f, a, b, 3, 400).steps, 0);
  ASSERT_EQ(f.dropped(), 1);
  f.reset(g);
  EXPECT_EQ(f.dropped(), 0);
  EXPECT_EQ(f.hop(a, b), b);

  // Slower than the patience, every hop is dropped in turn until no route is left: -1, the
  // caller's cue to drive straight at the target.
  RouteFollower impatient(2);
  impatient.reset(g);
  EXPECT_EQ(drive(g, impatient, a, b, 10, 400).steps, -1);
  EXPECT_GE(impatient.dropped(), 1);
  EXPECT_EQ(impatient.hop(a, b), -1);
}

// Pushed back from the wall to the node below it, the agent is in a node farther from the target
// when its patience runs out: the hop dropped is still the one not made (the jump out of the
// frontier node), not the good edge from where it was pushed back to.
TEST(RouteFollower, DropsTheFrontiersHopWhenPushedBack) {
  const RouteGraph g = shortcutGraph();
  const float left_top[2] = {0, 10}, right_top[2] = {4, 10};
  const int a = g.node(left_top), b = g.node(right_top);
  int below = -1;  // the left arm's node one hop under the top
  for (int i = 0; i < g.nodes(); ++i)
    if (g.hops(i, b) == 2 && g.nextHop(i, b) == a) below = i;
  ASSERT_GE(below, 0);
  RouteFollower f(9);
  f.reset(g);
  const Drive d = drive(g, f, below, b, 3, 400, /*bounce=*/true);
  EXPECT_GT(d.steps, 0);
  EXPECT_LT(d.lowest, 1.5);
  EXPECT_EQ(f.dropped(), 1);
  EXPECT_GE(f.hops(a, b), 4);       // the jump is gone
  EXPECT_EQ(f.hops(below, a), 1);   // the edge up the arm is kept
}

// NodePath: two walks along a line (embeddings [x, 0] and [x, 3]) from x = 0 to 9, the second
// starting an episode half way (no move into x = 5). Paths lead to the goal's state (the first
// walk's x = 9) along moves, and across to the other walk only where frames are within `link`.
TEST(NodePath, LeadsAlongMovesAndAcrossLookAlikeFramesToTheGoal) {
  std::vector<float> e;
  std::vector<std::int64_t> seq;
  std::vector<int> step;
  std::vector<std::uint8_t> first;
  for (int w = 0; w < 2; ++w)
    for (int x = 9; x >= 0; --x) {  // in any order
      e.insert(e.end(), {static_cast<float>(x), 3.0f * w});
      seq.push_back(w);
      step.push_back(x);
      first.push_back(w == 1 && x == 5);
    }
  const int goal = 0;  // the first walk's x = 9
  auto at = [](float x, float y) { return std::vector<float>{x, y}; };

  NodePath alone;
  alone.build(e, 2, seq, step, first, /*link=*/0.5, goal);  // no frame within 0.5 of another
  EXPECT_EQ(alone.members(), 20);
  NodePath::Step s = alone.toward(at(0.1f, 0.2f).data(), 3);
  EXPECT_EQ(s.hops, 9);
  EXPECT_EQ(alone.embed(s.here)[0], 0.0f);
  EXPECT_EQ(alone.embed(s.subgoal)[0], 3.0f);  // three moves on
  EXPECT_EQ(alone.embed(s.subgoal)[1], 0.0f);
  s = alone.toward(at(8.0f, 0.0f).data(), 3);
  EXPECT_EQ(s.hops, 1);
  EXPECT_EQ(s.subgoal, goal);  // never past the goal
  EXPECT_EQ(alone.goal(), goal);
  EXPECT_EQ(alone.toward(at(2.0f, 3.0f).data(), 3).hops, -1);  // the other walk: not joined

  NodePath linked;
  linked.build(e, 2, seq, step, first, /*link=*/3.5, goal);  // x and the other walk's x look alike
  s = linked.toward(at(2.0f, 3.0f).data(), 1);
  EXPECT_GE(s.hops, 1);
  EXPECT_LT(s.hops, 9);  // across, then along: the links are shortcuts as well
  EXPECT_NE(s.subgoal, s.here);

  EXPECT_THROW(alone.build(e, 2, seq, step, first, 0.5, 20), core::InvalidInput);  // the goal not a member
  EXPECT_THROW(alone.build({1.0f}, 2, {0}, {0}, {0}, 0.5, 0), core::InvalidInput);  // misshapen
}

// NodePath::follow: a walk along a line ([x, 0], x = 0..9, the goal at 9) and a look-alike pair:
// a state that looks like x = 2 whose window's next step looks like x = 8.5 (a shortcut the
// robot cannot drive). Stuck at x = 2, follow() drops the shortcut after `patience` steps and
// leads along the walk; patience 0 never drops.
TEST(NodePath, FollowDropsAnEdgeNotMadeWithinPatience) {
  std::vector<float> e;
  std::vector<std::int64_t> seq;
  std::vector<int> step;
  std::vector<std::uint8_t> first;
  for (int x = 0; x < 10; ++x) {
    e.insert(e.end(), {static_cast<float>(x), 0.0f});
    seq.push_back(0);
    step.push_back(x);
    first.push_back(x == 0);
  }
  for (float x : {2.0f, 8.5f}) {
    e.insert(e.end(), {x, 1.2f});
    seq.push_back(1);
    step.push_back(x < 5 ? 0 : 1);
    first.push_back(x < 5);
  }
  const int goal = 9;
  const std::vector<float> at2{2.0f, 0.0f}, at3{3.0f, 0.0f};

  NodePath p;
  p.build(e, 2, seq, step, first, /*link=*/1.5, goal);
  EXPECT_EQ(p.toward(at2.data(), 1).hops, 3);  // x = 2, the look-alike, its next step, the goal
  for (int k = 0; k < 3; ++k) EXPECT_EQ(p.follow(at2.data(), 1, /*patience=*/3).hops, 3);
  EXPECT_EQ(p.dropped(), 0);
  const NodePath::Step s = p.follow(at2.data(), 1, 3);  // the third step without progress
  EXPECT_EQ(p.dropped(), 1);
  EXPECT_EQ(s.hops, 7);  // along the walk
  EXPECT_EQ(p.embed(s.subgoal)[0], 3.0f);
  EXPECT_EQ(p.embed(s.subgoal)[1], 0.0f);
  EXPECT_EQ(p.follow(at3.data(), 1, 3).hops, 6);  // progress again: nothing dropped
  EXPECT_EQ(p.dropped(), 1);

  for (int k = 0; k < 10; ++k) EXPECT_EQ(p.follow(std::vector<float>{8.0f, 0.0f}.data(), 1, 3).subgoal, goal);
  EXPECT_EQ(p.dropped(), 1);  // the goal in sight: no edge dropped however long it takes

  NodePath never;
  never.build(e, 2, seq, step, first, 1.5, goal);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(never.follow(at2.data(), 1, 0).hops, 3);
  EXPECT_EQ(never.dropped(), 0);
  p.build(e, 2, seq, step, first, 1.5, goal);  // a new build: every edge again
  EXPECT_EQ(p.dropped(), 0);
  EXPECT_EQ(p.toward(at2.data(), 1).hops, 3);
}
