// drs bench sim: random-policy steps per second, rendering included, on the calling thread.
#include <chrono>
#include <iostream>
#include <random>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/sim/make_env.hpp"

namespace drs::tool {

int cmdBenchSim(const std::vector<std::string>& argv) {
  const tool::Args args(argv, {"world", "steps", "size", "seed"});
  sim::EnvOptions opt;
  opt.image_size = static_cast<int>(args.integer("size", 64));
  const long long steps = args.integer("steps", 20000);
  auto env = sim::makeEnv(args.str("world"), opt);
  std::mt19937 rng(static_cast<unsigned>(args.integer("seed", 0)));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> a(env->actionDim());
  env->reset(0);
  for (int i = 0; i < 200; ++i) {  // warm-up
    for (auto& v : a) v = u(rng);
    env->step(a);
  }
  std::uint64_t checksum = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    for (auto& v : a) v = u(rng);
    core::Observation o = env->step(a);
    checksum += o.image.data[o.image.data.size() / 2];
  }
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "world=" << env->name() << " size=" << opt.image_size << " steps=" << steps
            << " seconds=" << s << " checksum=" << checksum << "\n";
  std::cout << "steps_per_s=" << steps / s << std::endl;
  return 0;
}

}  // namespace drs::tool
