// drs replay: what a replay directory holds, stream by stream, and a check of sampled sequences.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"

namespace drs::tool {

int cmdReplay(const std::vector<std::string>& argv) {
  const tool::Args args(argv, {"data", "length", "samples", "seed", "world", "out"});
  const std::string dir = args.str("data");
  const long long length = args.integer("length", 16), samples = args.integer("samples", 1000);
  if (length < 1) args.fail("option --length expects >= 1, got " + std::to_string(length));
  if (samples < 1) args.fail("option --samples expects >= 1, got " + std::to_string(samples));
  core::ReplayConfig rc;
  if (!core::ReplayBuffer::probe(dir, &rc.image_size, &rc.action_dim, &rc.state_dim))
    throw core::DataError(dir + ": no replay chunks");
  rc.capacity = 100000000;  // memory grows with what is loaded, not with the capacity
  rc.chunk = 1000;
  core::ReplayBuffer rb(rc);
  const core::ReplayLoadReport rep = rb.load(dir);
  const std::vector<std::uint32_t> streams = rb.streams();
  std::cout << "replay " << dir << ": " << rb.size() << " steps in " << streams.size() << " streams from "
            << rep.chunks_loaded << " chunks (" << rep.chunks_skipped << " skipped)\n";
  for (std::uint32_t s : streams) {
    std::uint64_t starts = 0;
    for (std::uint64_t g = rb.begin(); g < rb.end(); ++g) starts += rb.stream(g) == s && rb.isFirst(g);
    std::cout << "  stream " << s << ": " << rb.streamSize(s) << " steps, " << starts << " episode starts\n";
  }
  // Sequences as the learner samples them. Each is checked against the stream ids and, where
  // the ground truth is kept, against the poses: a sequence that joined two senders' steps would
  // jump between their places.
  std::mt19937_64 rng(static_cast<std::uint64_t>(args.integer("seed", 0)));
  const int T = static_cast<int>(length);
  std::uint64_t crossing = 0;
  double max_move = 0, sum_move = 0;
  std::uint64_t moves = 0, still = 0;  // steps with a pose before them; those that did not move
  for (long long done = 0; done < samples;) {
    const int B = static_cast<int>(std::min<long long>(64, samples - done));
    const core::ReplayBatch b = rb.sample(B, T, rng);
    for (int i = 0; i < B; ++i) {
      bool crosses = false;
      for (int t = 1; t < T; ++t) {
        const std::size_t j = static_cast<std::size_t>(i) * T + t;
        crosses |= b.stream[j] != b.stream[j - 1];
        if (rc.state_dim >= 2 && !b.is_first[j]) {
          const float* p = &b.state[j * rc.state_dim];
          const float* q = &b.state[(j - 1) * rc.state_dim];
          const double move = std::hypot(p[0] - q[0], p[1] - q[1]);
          if (!std::isfinite(move)) continue;
          max_move = std::max(max_move, move);
          sum_move += move;
          ++moves;
          still += move < 1e-3;
        }
      }
      crossing += crosses;
    }
    done += B;
  }
  std::cout << "sampled " << samples << " sequences of " << T << " steps: " << crossing << " cross streams";
  const double still_share = moves ? static_cast<double>(still) / static_cast<double>(moves) : 0.0;
  if (rc.state_dim >= 2 && moves) {
    std::cout << "; largest move between consecutive steps (episode starts excepted) " << max_move
              << ", mean " << sum_move / static_cast<double>(moves) << "; " << 100 * still_share
              << "% of steps did not move (a zero action, or a move into a wall, which is rejected)";
  }
  std::cout << "\nstreams=" << streams.size() << " crossing=" << crossing << " still=" << still_share
            << " max_move=" << max_move << std::endl;
  if (args.has("world")) {  // where the steps were: the explorer's coverage
    if (rc.state_dim < 2) throw core::DataError(dir + ": the replay keeps no poses (state_dim " + std::to_string(rc.state_dim) + ")");
    auto env = sim::makeEnv(args.str("world"), sim::EnvOptions{});
    auto* world = dynamic_cast<sim::WorldEnv*>(env.get());
    if (!world) args.fail("--world " + args.str("world") + " has no map (rooms and mazes do)");
    std::vector<core::Pose2> visited;
    for (std::uint64_t g = rb.begin(); g < rb.end(); ++g) {
      const float* s = rb.state(g);
      if (std::isfinite(s[0]) && std::isfinite(s[1])) visited.push_back(core::Pose2{s[0], s[1], 0});
    }
    const std::string out = args.str("out", dir);
    std::filesystem::create_directories(out);
    writeVisited(*world, visited, out);
  }
  return 0;
}

}  // namespace drs::tool
