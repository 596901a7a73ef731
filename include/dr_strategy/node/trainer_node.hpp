#pragma once
// TrainerNode: learns from dr_strategy/Experience (bags and/or the live `experience` topic):
// world model, landmarks and every policy (they learn in imagination), with atomic checkpoints
// announced on `checkpoint` so serving dr_strategy nodes reload them.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "dr_strategy/Experience.h"
#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/replay.hpp"

namespace drs::node {

/// The node's parameters as a plain struct (read from ~ params by fromParams).
struct TrainerParams {
  std::vector<std::string> bags;       ///< ~bags: bag files (a list, or one space-separated string)
  std::string topic = "experience";    ///< ~topic: Experience topic (live and in bags)
  bool live = true;                    ///< ~live: also learn from the live topic
  std::string out;                     ///< ~out: run directory (config.yaml + checkpoint.pt); resumed
  std::string preset = "cpu";          ///< ~preset (new run)
  std::string kind = "drstrategy";     ///< ~agent (new run)
  std::uint64_t seed = 0;              ///< ~seed (new run)
  int threads = 0;                     ///< ~threads (0 = the preset's)
  std::vector<std::string> overrides;  ///< ~set
  long long updates = 0;               ///< ~updates: bag updates (0 = bag frames / train_every)
  int train_every = 0;                 ///< ~train_every: live frames per update (0 = the preset's)
  int checkpoint_every = 200;          ///< ~checkpoint_every: updates between checkpoints
  int min_frames = 0;                  ///< ~min_frames: replay frames before learning (0 = 2 x length)
  bool exit_when_done = false;         ///< ~exit_when_done: exit after the bag updates (offline)
  /// Reads the private parameters; throws ConfigError on a bad value.
  static TrainerParams fromParams(const ros::NodeHandle& pnh);
};

/// The trainer. Single learner thread (run()); the live subscriber only queues messages. Its
/// run directory (agent::RunDir) holds the replay it received, so a restart after any kill
/// resumes networks and replay, and skips the bags that replay already holds.
///
/// Senders: every publisher of live experience (its caller id), and every caller id recorded in
/// each bag, feeds its own replay stream, so a sampled sequence never crosses from one sender to
/// another; a sender's first message starts an episode, and so does a message after a gap in its
/// `frame` count (messages lost on the way). A restarted trainer gives every sender a new stream.
/// Once a second it publishes /diagnostics: updates, updates per second, replay frames and
/// streams, and frames and frames per second from each sender.
class TrainerNode {
 public:
  TrainerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const TrainerParams& params);
  /// Reads the bags, then trains until the budget is done (offline) or shutdown (live).
  int run();

 private:
  /// What the trainer knows of one sender of experience.
  struct Sender {
    std::uint32_t stream = 0;      ///< its replay stream
    std::uint64_t frames = 0;      ///< messages stored from it (this session)
    std::uint64_t last_frame = 0;  ///< `frame` of its last stored message
    std::uint64_t frames_at_diag = 0;  ///< `frames` at the last diagnostics
  };

  void onExperience(const ros::MessageEvent<const dr_strategy::Experience>& event);
  /// Opens the run directory: resumes it, or starts a new run acting in `action_dim` dimensions
  /// whose messages carry `state_dim` floats of ground truth (pose and joints).
  void open(int action_dim, int state_dim, const std::string& world);
  /// Adds one message of `sender` to its replay stream (opening the run on the first); false if
  /// refused.
  bool add(const dr_strategy::Experience& m, const std::string& sender);
  void checkpoint();
  /// Publishes /diagnostics if a second has passed since the last.
  void publishDiagnostics();

  TrainerParams params_;
  ros::NodeHandle nh_, pnh_;
  ros::Subscriber sub_;
  ros::Publisher checkpoint_pub_, diagnostics_pub_;
  std::mutex queue_mutex_;
  std::deque<std::pair<std::string, dr_strategy::ExperienceConstPtr>> queue_;  ///< (sender, message)
  std::unique_ptr<agent::RunDir> run_dir_;
  core::RunState state_;                      ///< frames received (all sessions), bags read, bag budget
  std::uint64_t checkpointed_frames_ = 0;
  std::unique_ptr<agent::Agent> agent_;
  std::unique_ptr<core::ReplayBuffer> replay_;
  int image_size_ = 0, train_every_ = 10, length_ = 0;
  double checkpoint_seconds_ = 60;
  std::uint64_t live_frames_ = 0, refused_ = 0;
  std::map<std::string, Sender> senders_;  ///< by caller id (bags: "bag PATH CALLERID")
  std::uint32_t next_stream_ = 0;          ///< the stream the next new sender gets
  std::chrono::steady_clock::time_point last_diag_{};
  std::int64_t updates_at_diag_ = 0;
};

}  // namespace drs::node
