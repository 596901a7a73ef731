#include "dr_strategy/node/trainer_node.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>

#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/core/stop_signals.hpp"
#include "dr_strategy/node/agent_viz.hpp"
#include "dr_strategy/node/bag_reader.hpp"
#include "dr_strategy/node/conversions.hpp"
#include "dr_strategy/node/params.hpp"

namespace drs::node {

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
    throw core::ConfigError(pnh.resolveName(n), std::string("expected ") + want + ", got " + v);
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
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (params_.live) sub_ = nh_.subscribe(params_.topic, 1000, &TrainerNode::onExperience, this);
}

void TrainerNode::onExperience(const ros::MessageEvent<const dr_strategy::Experience>& event) {
  std::lock_guard<std::mutex> l(queue_mutex_);
  queue_.emplace_back(event.getPublisherName(), event.getMessage());
}

void TrainerNode::open(int action_dim, int state_dim, const std::string& world) {
  run_dir_ = std::make_unique<agent::RunDir>(params_.out, std::cout);
  auto [run, ac] = run_dir_->configs(agent::RunSpec{params_.preset, params_.kind, params_.seed, params_.overrides});
  if (params_.threads > 0) run.threads = params_.threads;
  const bool resume = run_dir_->resuming();
  if (!resume) run.world_model.action_dim = action_dim;
  agent_ = std::make_unique<agent::Agent>(run, ac);
  core::ReplayConfig rc;
  rc.capacity = run.replay.capacity;
  rc.image_size = run.world_model.image_size;
  rc.action_dim = run.world_model.action_dim;
  rc.chunk = run.replay.chunk;
  // Ground truth (diagnostics only): as the run's replay chunks keep it, else as the messages do.
  int image_size = 0, chunk_action_dim = 0, chunk_state_dim = 0;
  rc.state_dim = resume && core::ReplayBuffer::probe(run_dir_->files().replayDir(), &image_size, &chunk_action_dim,
                                               &chunk_state_dim) && chunk_state_dim > 0
                     ? chunk_state_dim
                     : state_dim;
  replay_ = std::make_unique<core::ReplayBuffer>(rc);
  core::RunState identity;
  identity.world = world;
  identity.kind = ac.kind;
  identity.seed = params_.seed;
  std::ostringstream log;
  state_ = run_dir_->start(resume ? nullptr : &identity, *agent_, replay_.get(), log);
  checkpointed_frames_ = state_.frames;
  if (resume) ROS_INFO("trainer: %s", log.str().c_str());
  // Senders of this session get streams after those of the replay it resumed.
  const std::vector<std::uint32_t> held = replay_->streams();
  next_stream_ = held.empty() ? 0 : held.back() + 1;
  image_size_ = run.world_model.image_size;
  train_every_ = params_.train_every > 0 ? params_.train_every : ac.train.train_every;
  checkpoint_seconds_ = ac.train.checkpoint_seconds;
  length_ = run.world_model.length;
  ROS_INFO("trainer: %s agent, preset %s, %dpx, action dim %d, %d threads; run directory %s", ac.kind.c_str(),
           run.name.c_str(), image_size_, rc.action_dim, run.threads, params_.out.c_str());
}

bool TrainerNode::add(const dr_strategy::Experience& m, const std::string& sender) {
  // A new run takes its action dimension, ground-truth size and world name from the first message.
  if (!agent_)
    open(static_cast<int>(m.action.size()), 3 + static_cast<int>(m.joints.size()), m.world.empty() ? "experience" : m.world);
  try {
    if (static_cast<int>(m.action.size()) != replay_->config().action_dim)
      throw core::InvalidInput("action of " + std::to_string(m.action.size()) + " values, expected " +
                         std::to_string(replay_->config().action_dim));
    core::Image img = fromImageMsg(m.image, image_size_);
    core::WorldState truth{{m.pose.x, m.pose.y, m.pose.theta}, m.joints};
    auto [it, is_new] = senders_.try_emplace(sender);
    Sender& s = it->second;
    if (is_new) {
      s.stream = next_stream_++;
      ROS_INFO("trainer: experience from %s into replay stream %u", sender.empty() ? "(unnamed)" : sender.c_str(), s.stream);
    }
    // A lost message (a gap in the sender's frame count) must not join its neighbours.
    const bool gap = s.frames > 0 && m.frame != s.last_frame + 1;
    replay_->add(img, m.action, m.is_first || gap, m.is_last, core::stateVector(truth), s.stream);
    ++s.frames;
    s.last_frame = m.frame;
    ++state_.frames;
    return true;
  } catch (const core::InvalidInput& e) {
    ++refused_;
    ROS_WARN_THROTTLE(5.0, "trainer: experience refused (%llu so far): %s", static_cast<unsigned long long>(refused_),
                      e.what());
    return false;
  }
}

void TrainerNode::checkpoint() {
  run_dir_->checkpoint(*agent_, replay_.get(), state_);
  checkpointed_frames_ = state_.frames;
  std_msgs::String m;
  m.data = run_dir_->files().checkpointPath();
  checkpoint_pub_.publish(m);
  // After a shutdown rosconsole prints nothing: the last checkpoint is reported on stdout.
  std::ostringstream line;
  line << "trainer: checkpoint " << m.data << " (" << agent_->updates() << " updates, " << replay_->size()
       << " replay frames)";
  if (ros::ok())
    ROS_INFO("%s", line.str().c_str());
  else
    std::cout << line.str() << std::endl;
}

void TrainerNode::publishDiagnostics() {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_diag_).count();
  if (dt < 1.0) return;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  const std::int64_t updates = agent_ ? agent_->updates() : 0;
  std::uint64_t frames = 0, new_frames = 0;
  std::vector<std::pair<std::string, std::string>> kv;
  for (auto& [name, s] : senders_) {
    if (name.rfind("bag ", 0) == 0) continue;  // bags were read before: not a rate
    frames += s.frames;
    new_frames += s.frames - s.frames_at_diag;
  }
  kv.push_back({"updates", std::to_string(updates)});
  kv.push_back({"updates per second", num(static_cast<double>(updates - updates_at_diag_) / dt)});
  kv.push_back({"replay frames", std::to_string(replay_ ? replay_->size() : 0)});
  kv.push_back({"replay streams", std::to_string(replay_ ? replay_->streams().size() : 0)});
  kv.push_back({"live frames", std::to_string(frames)});
  kv.push_back({"live frames per second", num(static_cast<double>(new_frames) / dt)});
  kv.push_back({"refused", std::to_string(refused_)});
  for (auto& [name, s] : senders_) {
    if (name.rfind("bag ", 0) == 0) continue;
    kv.push_back({"frames from " + name, std::to_string(s.frames)});
    kv.push_back({"frames per second from " + name, num(static_cast<double>(s.frames - s.frames_at_diag) / dt)});
    kv.push_back({"stream of " + name, std::to_string(s.stream)});
    s.frames_at_diag = s.frames;
  }
  const std::string message = !agent_ ? "waiting for experience" : agent_->updates() > 0 ? "learning" : "collecting";
  diagnostics_pub_.publish(AgentViz::diagnostics(ros::this_node::getName(), "trainer", message, kv, ros::Time::now()));
  last_diag_ = now;
  updates_at_diag_ = updates;
}

int TrainerNode::run() {
  // SIGINT ends ros::ok(); SIGTERM (systemd, docker, a supervisor) stops here: both checkpoint.
  core::StopSignals sigterm({SIGTERM});
  auto stopping = [] { return !ros::ok() || core::StopSignals::requested(); };
  // A resumed run's replay holds the bags it read before its checkpoint: they are not read again.
  std::set<std::string> read_before;
  std::int64_t stored_target = -1;
  const core::RunDirectory files(params_.out);
  if (files.resumable()) {
    const core::RunState st = files.readState();
    read_before.insert(st.sources.begin(), st.sources.end());
    stored_target = st.update_target;
  }
  std::uint64_t bag_frames = 0;
  std::vector<std::string> new_bags;
  for (const std::string& b : params_.bags) {
    const std::string id = fs::absolute(b).lexically_normal().string();
    if (read_before.count(id)) {
      ROS_INFO("trainer: %s: already in the run's replay (read before its checkpoint); not read again", b.c_str());
      continue;
    }
    // Each bag's senders are streams of their own (a bag is a recording of its own time).
    BagReadReport r = readExperienceBag(b, params_.topic, [&](const dr_strategy::Experience& m, const std::string& caller) {
      if (add(m, "bag " + id + " " + caller)) ++bag_frames;
    });
    if (r.damaged || !r.indexed)
      ROS_WARN("trainer: %s: %s", b.c_str(), r.summary().c_str());
    else
      ROS_INFO("trainer: %s: %s", b.c_str(), r.summary().c_str());
    new_bags.push_back(id);
    if (stopping()) break;
  }
  if (!new_bags.empty() && !agent_) {
    ROS_ERROR("trainer: the bags hold no %s experience", params_.topic.c_str());
    if (!params_.live) return 1;
  }
  if (!agent_ && files.resumable()) open(0, 0, "");  // nothing new read: continue the stored run
  const std::int64_t start = agent_ ? agent_->updates() : 0;
  // Bag budget (absolute update count): the paper's ratio (one update per train_every frames)
  // unless ~updates says; a resumed run whose bags were all read keeps the budget it had.
  std::int64_t bag_target = start + (params_.updates > 0 ? params_.updates : static_cast<std::int64_t>(bag_frames / std::max(1, train_every_)));
  if (new_bags.empty() && stored_target >= 0) bag_target = stored_target;
  if (agent_) {
    state_.sources.insert(state_.sources.end(), new_bags.begin(), new_bags.end());
    state_.update_target = bag_target;
    // The bags' frames are in replay/ from here on: a kill no longer needs them read again.
    if (!new_bags.empty()) checkpoint();
  }
  std::int64_t since_ckpt = 0;
  core::Progress progress("trainer", params_.live ? 0 : static_cast<std::uint64_t>(std::max<std::int64_t>(0, bag_target)),
                    std::cout, 10.0, static_cast<std::uint64_t>(std::max<std::int64_t>(0, start)));
  last_diag_ = std::chrono::steady_clock::now();
  updates_at_diag_ = start;
  while (!stopping()) {
    std::deque<std::pair<std::string, dr_strategy::ExperienceConstPtr>> q;
    {
      std::lock_guard<std::mutex> l(queue_mutex_);
      q.swap(queue_);
    }
    for (const auto& [sender, m] : q)
      if (add(*m, sender)) ++live_frames_;
    publishDiagnostics();
    const std::int64_t target = bag_target + static_cast<std::int64_t>(live_frames_ / std::max(1, train_every_));
    const std::uint64_t min_frames = params_.min_frames > 0 ? params_.min_frames : 2 * std::max(1, length_);
    if (agent_ && agent_->updates() < target && replay_->size() >= min_frames && replay_->windows(length_) > 0) {
      agent::Metrics mt = agent_->update(*replay_);
      ++since_ckpt;
      char extra[160];
      std::snprintf(extra, sizeof extra, "upd %lld wm %.3g img %.3g | frames %llu",
                    static_cast<long long>(agent_->updates()), mt["wm/loss"], mt["wm/image"],
                    static_cast<unsigned long long>(replay_->size()));
      progress.update(static_cast<std::uint64_t>(agent_->updates()), extra);
      if (since_ckpt >= params_.checkpoint_every || run_dir_->checkpointDue(checkpoint_seconds_)) {
        checkpoint();
        since_ckpt = 0;
      }
      continue;
    }
    if (params_.exit_when_done && (!agent_ || agent_->updates() >= bag_target) && q.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (agent_ && (since_ckpt > 0 || state_.frames != checkpointed_frames_)) checkpoint();
  if (core::StopSignals::requested() || !ros::ok())
    std::cout << "trainer: stopped (" << (core::StopSignals::requested() ? core::StopSignals::name() : "shutdown")
              << "); checkpoint written, restart on the same ~out to resume" << std::endl;
  if (agent_) progress.update(static_cast<std::uint64_t>(agent_->updates()), "done", true);
  // Let the latched announcement reach subscribers before the node goes away.
  if (params_.exit_when_done && ros::ok()) ros::Duration(1.0).sleep();
  return 0;
}

}  // namespace drs::node
