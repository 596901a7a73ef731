#include "dr_strategy/agent/config.hpp"

#include <set>

#include "dr_strategy/core/yaml_checks.hpp"

namespace drs::agent {

namespace {

template <typename T>
void read(const YamlField& f, const char* key, T& v) {
  if (f.has(key)) v = f[key].as<T>();
}
void readPos(const YamlField& f, const char* key, int& v) {
  if (!f.has(key)) return;
  v = positiveInt(f[key]);
}
void readNonNeg(const YamlField& f, const char* key, int& v) {
  if (!f.has(key)) return;
  v = f[key].as<int>();
  if (v < 0) f[key].fail("expected an integer >= 0");
}
void readNum(const YamlField& f, const char* key, double& v, double lo, double hi) {
  if (!f.has(key)) return;
  v = f[key].as<double>();
  if (!(v >= lo && v <= hi)) f[key].fail("expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
void readOpt(const YamlField& f, const char* key, learn::OptimConfig& o) {
  if (!f.has(key)) return;
  YamlField g = f[key];
  g.onlyKeys({"lr", "eps", "clip", "wd"});
  readNum(g, "lr", o.lr, 0, 1);
  readNum(g, "eps", o.eps, 0, 1);
  readNum(g, "clip", o.clip, 0, 1e9);
  readNum(g, "wd", o.wd, 0, 1);
}
YAML::Node opt(const learn::OptimConfig& o) {
  YAML::Node n;
  n["lr"] = o.lr;
  n["eps"] = o.eps;
  n["clip"] = o.clip;
  n["wd"] = o.wd;
  return n;
}

}  // namespace

AgentConfig parseAgent(const YamlField& f) {
  AgentConfig c;
  f.onlyKeys({"kind", "actor_critic", "imagine", "landmarks", "highway", "explorer", "achiever",
               "strategy", "train"});
  if (f.has("actor_critic")) {
    YamlField g = f["actor_critic"];
    g.onlyKeys({"layers", "units", "min_std", "entropy", "mean_bound", "value_grad", "slow_every", "side_by_side",
                "actor_opt", "critic_opt"});
    readPos(g, "layers", c.ac.layers);
    readPos(g, "units", c.ac.units);
    readNum(g, "min_std", c.ac.min_std, 1e-4, 1);
    readNum(g, "entropy", c.ac.entropy, 0, 10);
    readNum(g, "mean_bound", c.ac.mean_bound, 0, 100);
    read(g, "value_grad", c.ac.value_grad);
    readPos(g, "slow_every", c.ac.slow_every);
    read(g, "side_by_side", c.ac.side_by_side);
    readOpt(g, "actor_opt", c.ac.actor_opt);
    readOpt(g, "critic_opt", c.ac.critic_opt);
  }
  if (f.has("imagine")) {
    YamlField g = f["imagine"];
    g.onlyKeys({"horizon", "discount", "lambda", "starts"});
    readPos(g, "horizon", c.imagine.horizon);
    readNum(g, "discount", c.imagine.discount, 0, 1);
    readNum(g, "lambda", c.imagine.lambda, 0, 1);
    readNonNeg(g, "starts", c.imagine.starts);
  }
  if (f.has("landmarks")) {
    YamlField g = f["landmarks"];
    g.onlyKeys({"codes", "code_dim", "layers", "units", "decay", "eps", "commit", "resample_every", "opt"});
    readPos(g, "codes", c.landmarks.codes);
    readPos(g, "code_dim", c.landmarks.code_dim);
    readPos(g, "layers", c.landmarks.layers);
    readPos(g, "units", c.landmarks.units);
    readNum(g, "decay", c.landmarks.decay, 0, 1);
    readNum(g, "eps", c.landmarks.eps, 0, 1);
    readNum(g, "commit", c.landmarks.commit, 0, 100);
    readPos(g, "resample_every", c.landmarks.resample_every);
    readOpt(g, "opt", c.landmarks.opt);
  }
  if (f.has("highway")) {
    YamlField g = f["highway"];
    g.onlyKeys({"target_offset", "knn", "knn_scale", "knn_block"});
    readPos(g, "target_offset", c.highway.target_offset);
    readPos(g, "knn", c.highway.knn);
    readNum(g, "knn_scale", c.highway.knn_scale, 0, 1e3);
    readNonNeg(g, "knn_block", c.highway.knn_block);
  }
  if (f.has("explorer")) {
    YamlField g = f["explorer"];
    g.onlyKeys({"members", "hidden", "landmark_starts", "opt"});
    readPos(g, "members", c.explorer.members);
    if (c.explorer.members < 2) g["members"].fail("disagreement needs at least 2 members");
    readNonNeg(g, "hidden", c.explorer.hidden);
    readNonNeg(g, "landmark_starts", c.explorer.landmark_starts);
    readOpt(g, "opt", c.explorer.opt);
  }
  if (f.has("achiever")) {
    YamlField g = f["achiever"];
    g.onlyKeys({"goal_offset", "focused", "td_layers", "td_units", "positives", "negatives", "reward",
                "td_replay", "td_imagined", "condition", "goal_embed", "value_grad", "reinforce", "replay_bc", "td_opt"});
    readPos(g, "goal_offset", c.achiever.goal_offset);
    read(g, "focused", c.achiever.focused);
    readPos(g, "td_layers", c.achiever.td_layers);
    readPos(g, "td_units", c.achiever.td_units);
    readPos(g, "positives", c.achiever.positives);
    readNonNeg(g, "negatives", c.achiever.negatives);
    read(g, "reward", c.achiever.reward);
    if (c.achiever.reward != "temporal_distance" && c.achiever.reward != "cosine" && c.achiever.reward != "deter")
      g["reward"].fail("expected temporal_distance, cosine or deter");
    read(g, "td_replay", c.achiever.td_replay);
    read(g, "td_imagined", c.achiever.td_imagined);
    if (!c.achiever.td_imagined && !c.achiever.td_replay)
      g["td_imagined"].fail("false needs td_replay: true (the temporal distance would learn from nothing)");
    read(g, "condition", c.achiever.condition);
    read(g, "value_grad", c.achiever.value_grad);
    readNum(g, "reinforce", c.achiever.reinforce, 0, 1);
    readNum(g, "replay_bc", c.achiever.replay_bc, 0, 1e6);
    if (c.achiever.condition != "embed" && c.achiever.condition != "deter")
      g["condition"].fail("expected embed or deter");
    read(g, "goal_embed", c.achiever.goal_embed);
    if (c.achiever.goal_embed != "encoder" && c.achiever.goal_embed != "predicted")
      g["goal_embed"].fail("expected encoder or predicted");
    readOpt(g, "td_opt", c.achiever.td_opt);
  }
  if (f.has("strategy")) {
    YamlField g = f["strategy"];
    g.onlyKeys({"strategic_explore", "strategic_achieve", "curious_every", "highway_steps_train",
                 "highway_steps_eval", "arrive_mse", "goal_warmup", "explore_noise"});
    read(g, "strategic_explore", c.strategy.strategic_explore);
    read(g, "strategic_achieve", c.strategy.strategic_achieve);
    readPos(g, "curious_every", c.strategy.curious_every);
    readPos(g, "highway_steps_train", c.strategy.highway_steps_train);
    readPos(g, "highway_steps_eval", c.strategy.highway_steps_eval);
    readNum(g, "arrive_mse", c.strategy.arrive_mse, 0, 1e6);
    readNonNeg(g, "goal_warmup", c.strategy.goal_warmup);
    readNum(g, "explore_noise", c.strategy.explore_noise, 0, 2);
  }
  if (f.has("train")) {
    YamlField g = f["train"];
    g.onlyKeys({"seed_frames", "train_every", "eval_every", "checkpoint_every", "checkpoint_seconds", "eval_trials",
                "fidelity_every"});  // replay_chunk is replay.chunk now (learn::moveRenamedFields)
    readNonNeg(g, "seed_frames", c.train.seed_frames);
    readPos(g, "train_every", c.train.train_every);
    readNonNeg(g, "eval_every", c.train.eval_every);
    readPos(g, "checkpoint_every", c.train.checkpoint_every);
    readNum(g, "checkpoint_seconds", c.train.checkpoint_seconds, 0, 1e9);
    readNonNeg(g, "eval_trials", c.train.eval_trials);
    readNonNeg(g, "fidelity_every", c.train.fidelity_every);
  }
  if (f.has("kind")) applyKind(c, f["kind"].as<std::string>());
  return c;
}

void applyKind(AgentConfig& c, const std::string& kind) {
  c.kind = kind;
  if (kind == "drstrategy") return;
  if (kind == "lexa") {
    // Explorer + achiever with goals drawn at random from the batch; achiever only at test time.
    c.strategy.strategic_explore = false;
    c.strategy.strategic_achieve = false;
    c.achiever.focused = false;
  } else if (kind == "lexa_explore") {
    // LEXA whose exploration first drives the achiever to a goal picked from replay, then explores.
    c.strategy.strategic_explore = false;
    c.strategy.strategic_achieve = false;
    c.achiever.focused = false;
  } else if (kind == "no_strategic_explore") {
    c.strategy.strategic_explore = false;
  } else if (kind == "no_strategic_achieve") {
    c.strategy.strategic_achieve = false;
  } else if (kind == "no_focused") {
    c.achiever.focused = false;
  } else {
    throw ConfigError("agent.kind", "unknown agent '" + kind +
                                        "' (known: drstrategy, lexa, lexa_explore, no_strategic_explore, "
                                        "no_strategic_achieve, no_focused)");
  }
}

YAML::Node savedConfig(const learn::RunConfig& run, const AgentConfig& c) {
  YAML::Node root = YAML::Clone(run.root);
  root["seed"] = run.seed;  // the run's own (train-achiever's --seed), not the one its root was loaded with
  root["world_model"] = learn::toYaml(run.world_model);
  root["agent"] = toYaml(c);
  return root;
}

YAML::Node toYaml(const AgentConfig& c) {
  YAML::Node n;
  n["kind"] = c.kind;
  YAML::Node ac;
  ac["layers"] = c.ac.layers;
  ac["units"] = c.ac.units;
  ac["min_std"] = c.ac.min_std;
  ac["entropy"] = c.ac.entropy;
  ac["mean_bound"] = c.ac.mean_bound;
  ac["value_grad"] = c.ac.value_grad;
  ac["side_by_side"] = c.ac.side_by_side;
  ac["slow_every"] = c.ac.slow_every;
  ac["actor_opt"] = opt(c.ac.actor_opt);
  ac["critic_opt"] = opt(c.ac.critic_opt);
  n["actor_critic"] = ac;
  YAML::Node im;
  im["horizon"] = c.imagine.horizon;
  im["discount"] = c.imagine.discount;
  im["lambda"] = c.imagine.lambda;
  im["starts"] = c.imagine.starts;
  n["imagine"] = im;
  YAML::Node lm;
  lm["codes"] = c.landmarks.codes;
  lm["code_dim"] = c.landmarks.code_dim;
  lm["layers"] = c.landmarks.layers;
  lm["units"] = c.landmarks.units;
  lm["decay"] = c.landmarks.decay;
  lm["eps"] = c.landmarks.eps;
  lm["commit"] = c.landmarks.commit;
  lm["resample_every"] = c.landmarks.resample_every;
  lm["opt"] = opt(c.landmarks.opt);
  n["landmarks"] = lm;
  YAML::Node hw;
  hw["target_offset"] = c.highway.target_offset;
  hw["knn"] = c.highway.knn;
  hw["knn_scale"] = c.highway.knn_scale;
  hw["knn_block"] = c.highway.knn_block;
  n["highway"] = hw;
  YAML::Node ex;
  ex["members"] = c.explorer.members;
  ex["hidden"] = c.explorer.hidden;
  ex["landmark_starts"] = c.explorer.landmark_starts;
  ex["opt"] = opt(c.explorer.opt);
  n["explorer"] = ex;
  YAML::Node ach;
  ach["goal_offset"] = c.achiever.goal_offset;
  ach["focused"] = c.achiever.focused;
  ach["td_layers"] = c.achiever.td_layers;
  ach["td_units"] = c.achiever.td_units;
  ach["positives"] = c.achiever.positives;
  ach["negatives"] = c.achiever.negatives;
  ach["reward"] = c.achiever.reward;
  ach["td_replay"] = c.achiever.td_replay;
  ach["td_imagined"] = c.achiever.td_imagined;
  ach["condition"] = c.achiever.condition;
  ach["goal_embed"] = c.achiever.goal_embed;
  ach["value_grad"] = c.achiever.value_grad;
  ach["reinforce"] = c.achiever.reinforce;
  ach["replay_bc"] = c.achiever.replay_bc;
  ach["td_opt"] = opt(c.achiever.td_opt);
  n["achiever"] = ach;
  YAML::Node st;
  st["strategic_explore"] = c.strategy.strategic_explore;
  st["strategic_achieve"] = c.strategy.strategic_achieve;
  st["curious_every"] = c.strategy.curious_every;
  st["highway_steps_train"] = c.strategy.highway_steps_train;
  st["highway_steps_eval"] = c.strategy.highway_steps_eval;
  st["arrive_mse"] = c.strategy.arrive_mse;
  st["goal_warmup"] = c.strategy.goal_warmup;
  st["explore_noise"] = c.strategy.explore_noise;
  n["strategy"] = st;
  YAML::Node tr;
  tr["seed_frames"] = c.train.seed_frames;
  tr["train_every"] = c.train.train_every;
  tr["eval_every"] = c.train.eval_every;
  tr["checkpoint_every"] = c.train.checkpoint_every;
  tr["fidelity_every"] = c.train.fidelity_every;
  tr["checkpoint_seconds"] = c.train.checkpoint_seconds;
  tr["eval_trials"] = c.train.eval_trials;
  n["train"] = tr;
  return n;
}

}  // namespace drs::agent
