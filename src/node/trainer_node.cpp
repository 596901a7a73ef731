#include "dr_strategy/node/trainer_node.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include <std_msgs/String.h>

#include "dr_strategy/agent/learner.hpp"
#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/node/bag_reader.hpp"
#include "dr_strategy/node/conversions.hpp"
#include "dr_strategy/node/params.hpp"

namespace drs {

namespace fs = std::filesystem;

TrainerParams TrainerParams::fromParams(const ros::NodeHandle& pnh) {
  TrainerParams p;
  p.bags = stringList(pnh, "bags");
  p.overrides = stringList(pnh, "set");
  pnh.param("topic", p.topic, p.topic);
  pnh.param("live", p.live, p.live);
  pnh.param("out", p.out, p.out);
  pnh.param("preset", p.preset, p.preset);
  pnh.param("agent", p.kind, p.kind);
  int seed = 0, updates = 0;
  pnh.param("seed", seed, seed);
  pnh.param("updates", updates, updates);
  pnh.param("threads", p.threads, p.threads);
  pnh.param("train_every", p.train_every, p.train_every);
  pnh.param("checkpoint_every", p.checkpoint_every, p.checkpoint_every);
  pnh.param("min_frames", p.min_frames, p.min_frames);
  pnh.param("exit_when_done", p.exit_when_done, !p.live);
  auto bad = [&](const char* n, const std::string& v, const char* want) {
    throw ConfigError(pnh.resolveName(n), std::string("expected ") + want + ", got " + v);
  };
  if (p.out.empty()) bad("out", "''", "a run directory");
  if (seed < 0) bad("seed", std::to_string(seed), ">= 0");
  if (updates < 0) bad("updates", std::to_string(updates), ">= 0");
  if (p.train_every < 0) bad("train_every", std::to_string(p.train_every), ">= 0");
  if (p.checkpoint_every < 1) bad("checkpoint_every", std::to_string(p.checkpoint_every), ">= 1");
  if (!p.live && p.bags.empty()) bad("bags", "none", "bag files (or ~live:=true)");
  for (const auto& b : p.bags)
    if (!fs::exists(b)) bad("bags", "'" + b + "'", "existing bag files");
  p.seed = static_cast<std::uint64_t>(seed);
  p.updates = updates;
  return p;
}

TrainerNode::TrainerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const TrainerParams& params)
    : params_(params), nh_(nh), pnh_(pnh) {
  checkpoint_pub_ = nh_.advertise<std_msgs::String>("checkpoint", 1, true);
  if (params_.live) sub_ = nh_.subscribe(params_.topic, 1000, &TrainerNode::onExperience, this);
}

void TrainerNode::onExperience(const dr_strategy::ExperienceConstPtr& msg) {
  std::lock_guard<std::mutex> l(queue_mutex_);
  queue_.push_back(msg);
}

bool TrainerNode::add(const dr_strategy::Experience& m, bool force_first) {
  if (!agent_) {
    // The first message fixes the action dimension; a run directory with a checkpoint resumes.
    const std::string cfg = params_.out + "/config.yaml", ckpt = params_.out + "/checkpoint.pt";
    learn::RunConfig run;
    agent::AgentConfig ac;
    const bool resume = fs::exists(cfg) && fs::exists(ckpt);
    if (resume) {
      std::tie(run, ac) = agent::storedConfigs(cfg, params_.overrides);
    } else {
      agent::TrainOptions o;
      o.preset = params_.preset;
      o.overrides = params_.overrides;
      o.kind = params_.kind;
      o.seed = params_.seed;
      std::tie(run, ac) = agent::runConfigs(o);
    }
    if (params_.threads > 0) run.threads = params_.threads;
    if (resume && run.world_model.action_dim != static_cast<int>(m.action.size()))
      throw ConfigError(cfg, "the run acts in " + std::to_string(run.world_model.action_dim) +
                                 " dimensions but the experience has " + std::to_string(m.action.size()));
    run.world_model.action_dim = static_cast<int>(m.action.size());
    agent_ = std::make_unique<agent::Agent>(run, ac);
    if (resume) {
      agent_->load(ckpt);
      ROS_INFO("trainer: resuming %s (%lld updates)", params_.out.c_str(), static_cast<long long>(agent_->updates()));
    }
    fs::create_directories(params_.out);
    atomicWriteText(cfg, agent_->configText());
    ReplayConfig rc;
    rc.capacity = run.replay.capacity;
    rc.image_size = run.world_model.image_size;
    rc.action_dim = run.world_model.action_dim;
    rc.chunk = std::min<std::uint64_t>(rc.capacity, static_cast<std::uint64_t>(ac.train.replay_chunk));
    rc.state_dim = 3 + static_cast<int>(m.joints.size());  // ground truth, for diagnostics only
    replay_ = std::make_unique<ReplayBuffer>(rc);
    image_size_ = run.world_model.image_size;
    train_every_ = params_.train_every > 0 ? params_.train_every : ac.train.train_every;
    length_ = run.world_model.length;
    ROS_INFO("trainer: %s agent, preset %s, %dpx, action dim %d, %d threads; run directory %s", ac.kind.c_str(),
             run.name.c_str(), image_size_, rc.action_dim, run.threads, params_.out.c_str());
  }
  try {
    if (static_cast<int>(m.action.size()) != replay_->config().action_dim)
      throw InvalidInput("action of " + std::to_string(m.action.size()) + " values, expected " +
                         std::to_string(replay_->config().action_dim));
    Image img = fromImageMsg(m.image, image_size_);
    WorldState truth{{m.pose.x, m.pose.y, m.pose.theta}, m.joints};
    replay_->add(img, m.action, m.is_first || force_first, m.is_last, stateVector(truth));
    return true;
  } catch (const InvalidInput& e) {
    ++refused_;
    ROS_WARN_THROTTLE(5.0, "trainer: experience refused (%llu so far): %s", static_cast<unsigned long long>(refused_),
                      e.what());
    return false;
  }
}

void TrainerNode::checkpoint() {
  const std::string path = params_.out + "/checkpoint.pt";
  agent_->save(path);
  std_msgs::String m;
  m.data = path;
  checkpoint_pub_.publish(m);
  ROS_INFO("trainer: checkpoint %s (%lld updates, %llu replay frames)", path.c_str(),
           static_cast<long long>(agent_->updates()), static_cast<unsigned long long>(replay_->size()));
}

int TrainerNode::run() {
  std::uint64_t bag_frames = 0;
  for (const std::string& b : params_.bags) {
    bool first = true;
    BagReadReport r = readExperienceBag(b, params_.topic, [&](const dr_strategy::Experience& m) {
      if (add(m, first)) ++bag_frames;
      first = false;
    });
    if (r.damaged || !r.indexed)
      ROS_WARN("trainer: %s: %s", b.c_str(), r.summary().c_str());
    else
      ROS_INFO("trainer: %s: %s", b.c_str(), r.summary().c_str());
  }
  if (!params_.bags.empty() && !agent_) {
    ROS_ERROR("trainer: the bags hold no %s experience", params_.topic.c_str());
    if (!params_.live) return 1;
  }
  // Bag budget: the paper's ratio (one update per train_every frames) unless ~updates says.
  const long long bag_updates = params_.updates > 0 ? params_.updates : static_cast<long long>(bag_frames / std::max(1, train_every_));
  const long long start = agent_ ? agent_->updates() : 0;
  long long done = 0, since_ckpt = 0;
  Progress progress("trainer", params_.live ? 0 : static_cast<std::uint64_t>(bag_updates), std::cout, 10.0);
  bool fresh_first = true;  // the first live message after bags starts a new stream
  while (ros::ok()) {
    std::deque<dr_strategy::ExperienceConstPtr> q;
    {
      std::lock_guard<std::mutex> l(queue_mutex_);
      q.swap(queue_);
    }
    for (const auto& m : q) {
      if (add(*m, fresh_first)) ++live_frames_;
      fresh_first = false;
    }
    const long long target = bag_updates + static_cast<long long>(live_frames_ / std::max(1, train_every_));
    const std::uint64_t min_frames = params_.min_frames > 0 ? params_.min_frames : 2 * std::max(1, length_);
    if (agent_ && done < target && replay_->size() >= min_frames) {
      agent::Metrics mt = agent_->update(*replay_);
      ++done;
      ++since_ckpt;
      char extra[160];
      std::snprintf(extra, sizeof extra, "upd %lld wm %.3g img %.3g | frames %llu", static_cast<long long>(start + done),
                    mt["wm/loss"], mt["wm/image"], static_cast<unsigned long long>(replay_->size()));
      progress.update(static_cast<std::uint64_t>(done), extra);
      if (since_ckpt >= params_.checkpoint_every) {
        checkpoint();
        since_ckpt = 0;
      }
      continue;
    }
    if (params_.exit_when_done && done >= bag_updates && q.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (agent_ && since_ckpt > 0) checkpoint();
  if (agent_) progress.update(static_cast<std::uint64_t>(done), "done", true);
  // Let the latched announcement reach subscribers before the node goes away.
  if (params_.exit_when_done) ros::Duration(1.0).sleep();
  return 0;
}

}  // namespace drs
