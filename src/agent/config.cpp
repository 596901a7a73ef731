#include "dr_strategy/agent/config.hpp"

#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "dr_strategy/core/yaml_checks.hpp"

namespace drs::agent {

namespace {

// Every field of the agent section is named once, in the `fields` overloads below. Three
// visitors walk them: Reader parses and checks a YAML section, Writer emits one, and Keys lists
// the names a section may hold (for YamlField::onlyKeys).

struct Keys {
  std::set<std::string> names;
  template <typename T>
  void any(const char* k, T&) { names.insert(k); }
  void pos(const char* k, int&) { names.insert(k); }
  void nonNeg(const char* k, int&) { names.insert(k); }
  void num(const char* k, double&, double, double) { names.insert(k); }
  void choice(const char* k, std::string&, std::initializer_list<const char*>) { names.insert(k); }
  template <typename S>
  void section(const char* k, S&) { names.insert(k); }
};

struct Reader {
  const core::YamlField& f;
  template <typename T>
  void any(const char* k, T& v) {
    if (f.has(k)) v = f[k].as<T>();
  }
  void pos(const char* k, int& v) {
    if (f.has(k)) v = core::positiveInt(f[k]);
  }
  void nonNeg(const char* k, int& v) {
    if (!f.has(k)) return;
    v = f[k].as<int>();
    if (v < 0) f[k].fail("expected an integer >= 0");
  }
  void num(const char* k, double& v, double lo, double hi) {
    if (!f.has(k)) return;
    v = f[k].as<double>();
    if (!(v >= lo && v <= hi)) f[k].fail("expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void choice(const char* k, std::string& v, std::initializer_list<const char*> allowed) {
    if (!f.has(k)) return;
    v = f[k].as<std::string>();
    const std::vector<std::string> names(allowed.begin(), allowed.end());
    for (const auto& a : names)
      if (v == a) return;
    std::string list = names[0];
    for (size_t i = 1; i < names.size(); ++i) list += (i + 1 == names.size() ? " or " : ", ") + names[i];
    f[k].fail("expected " + list);
  }
  template <typename S>
  void section(const char* k, S& s);
};

struct Writer {
  YAML::Node n;
  template <typename T>
  void any(const char* k, T& v) { n[k] = v; }
  void pos(const char* k, int& v) { n[k] = v; }
  void nonNeg(const char* k, int& v) { n[k] = v; }
  void num(const char* k, double& v, double, double) { n[k] = v; }
  void choice(const char* k, std::string& v, std::initializer_list<const char*>) { n[k] = v; }
  template <typename S>
  void section(const char* k, S& s);
};

template <typename V>
void fields(V& v, learn::OptimConfig& o) {
  v.num("lr", o.lr, 0, 1);
  v.num("eps", o.eps, 0, 1);
  v.num("clip", o.clip, 0, 1e9);
  v.num("wd", o.wd, 0, 1);
}

template <typename V>
void fields(V& v, ActorCriticConfig& c) {
  v.pos("layers", c.layers);
  v.pos("units", c.units);
  v.num("min_std", c.min_std, 1e-4, 1);
  v.choice("dist", c.dist, {"clipped", "truncated"});
  v.num("entropy", c.entropy, 0, 10);
  v.num("mean_bound", c.mean_bound, 0, 100);
  v.any("value_grad", c.value_grad);
  v.pos("slow_every", c.slow_every);
  v.any("side_by_side", c.side_by_side);
  v.section("actor_opt", c.actor_opt);
  v.section("critic_opt", c.critic_opt);
}

template <typename V>
void fields(V& v, ImagineConfig& c) {
  v.pos("horizon", c.horizon);
  v.num("discount", c.discount, 0, 1);
  v.num("lambda", c.lambda, 0, 1);
  v.nonNeg("starts", c.starts);
}

template <typename V>
void fields(V& v, LandmarkConfig& c) {
  v.pos("codes", c.codes);
  v.pos("code_dim", c.code_dim);
  v.pos("layers", c.layers);
  v.pos("units", c.units);
  v.num("decay", c.decay, 0, 1);
  v.num("eps", c.eps, 0, 1);
  v.num("commit", c.commit, 0, 100);
  v.pos("resample_every", c.resample_every);
  v.section("opt", c.opt);
}

template <typename V>
void fields(V& v, HighwayConfig& c) {
  v.pos("target_offset", c.target_offset);
  v.pos("knn", c.knn);
  v.num("knn_scale", c.knn_scale, 0, 1e3);
  v.nonNeg("knn_block", c.knn_block);
}

template <typename V>
void fields(V& v, ExplorerConfig& c) {
  v.pos("members", c.members);
  v.nonNeg("hidden", c.hidden);
  v.nonNeg("landmark_starts", c.landmark_starts);
  v.section("opt", c.opt);
}

template <typename V>
void fields(V& v, AchieverConfig& c) {
  v.pos("goal_offset", c.goal_offset);
  v.any("focused", c.focused);
  v.pos("td_layers", c.td_layers);
  v.pos("td_units", c.td_units);
  v.pos("positives", c.positives);
  v.nonNeg("negatives", c.negatives);
  v.choice("reward", c.reward, {"temporal_distance", "cosine", "deter"});
  v.any("td_replay", c.td_replay);
  v.any("td_imagined", c.td_imagined);
  v.choice("condition", c.condition, {"embed", "deter"});
  v.choice("goal_embed", c.goal_embed, {"encoder", "predicted"});
  v.any("value_grad", c.value_grad);
  v.num("reinforce", c.reinforce, 0, 1);
  v.num("replay_bc", c.replay_bc, 0, 1e6);
  v.num("distill", c.distill, 0, 1e6);
  v.pos("distill_starts", c.distill_starts);
  v.choice("planner", c.planner, {"policy", "cem", "gradient"});
  v.pos("plan_candidates", c.plan_candidates);
  v.pos("plan_iters", c.plan_iters);
  v.num("plan_lr", c.plan_lr, 1e-6, 100);
  v.any("plan_warm", c.plan_warm);
  v.choice("plan_target", c.plan_target, {"deter", "embed", "near_embed"});
  v.num("near_embed_distance", c.near_embed_distance, 0, 1e9);
  v.any("imagine_sample", c.imagine_sample);
  v.section("td_opt", c.td_opt);
}

template <typename V>
void fields(V& v, StrategyConfig& c) {
  v.any("strategic_explore", c.strategic_explore);
  v.any("strategic_achieve", c.strategic_achieve);
  v.pos("curious_every", c.curious_every);
  v.pos("highway_steps_train", c.highway_steps_train);
  v.pos("highway_steps_eval", c.highway_steps_eval);
  v.num("arrive_mse", c.arrive_mse, 0, 1e6);
  v.nonNeg("goal_warmup", c.goal_warmup);
  v.nonNeg("goal_headings", c.goal_headings);
  v.num("explore_noise", c.explore_noise, 0, 2);
  v.nonNeg("unstick", c.unstick);
  v.pos("unstick_steps", c.unstick_steps);
}

template <typename V>
void fields(V& v, RouteConfig& c) {
  v.choice("mode", c.mode, {"highway", "graph"});
  v.choice("planner", c.planner, {"cem", "gradient"});
  v.choice("goal", c.goal, {"latent", "replay", "node"});
  v.choice("finish", c.finish, {"achiever", "path"});
  v.pos("path_lookahead", c.path_lookahead);
  v.nonNeg("path_reach", c.path_reach);
  v.num("path_link", c.path_link, 0, 1e9);
  v.nonNeg("path_patience", c.path_patience);
  v.pos("nodes", c.nodes);
  v.pos("sequences", c.sequences);
  v.pos("min_edge", c.min_edge);
  v.nonNeg("iters", c.iters);
  v.nonNeg("warmup", c.warmup);
  v.any("explore", c.explore);
  v.pos("rebuild_every", c.rebuild_every);
  v.nonNeg("hop_patience", c.hop_patience);
}

template <typename V>
void fields(V& v, TrainConfig& c) {  // replay_chunk is replay.chunk now (learn::moveRenamedFields)
  v.nonNeg("seed_frames", c.seed_frames);
  v.pos("seed_repeat", c.seed_repeat);
  v.pos("train_every", c.train_every);
  v.nonNeg("eval_every", c.eval_every);
  v.pos("checkpoint_every", c.checkpoint_every);
  v.num("checkpoint_seconds", c.checkpoint_seconds, 0, 1e9);
  v.nonNeg("eval_trials", c.eval_trials);
  v.nonNeg("fidelity_every", c.fidelity_every);
}

template <typename V>
void fields(V& v, AgentConfig& c) {
  v.any("kind", c.kind);  // parseAgent applies it last (applyKind)
  v.section("actor_critic", c.ac);
  v.section("imagine", c.imagine);
  v.section("landmarks", c.landmarks);
  v.section("highway", c.highway);
  v.section("explorer", c.explorer);
  v.section("achiever", c.achiever);
  v.section("strategy", c.strategy);
  v.section("route", c.route);
  v.section("train", c.train);
}

template <typename S>
void Reader::section(const char* k, S& s) {
  if (!f.has(k)) return;
  core::YamlField g = f[k];
  Keys keys;
  fields(keys, s);
  g.onlyKeys(keys.names);
  Reader r{g};
  fields(r, s);
}

template <typename S>
void Writer::section(const char* k, S& s) {
  Writer w;
  fields(w, s);
  n[k] = w.n;
}

}  // namespace

AgentConfig parseAgent(const core::YamlField& f) {
  AgentConfig c;
  Keys keys;
  fields(keys, c);
  f.onlyKeys(keys.names);
  Reader r{f};
  fields(r, c);
  // Checks across fields; each fails only on a value the file set (the defaults pass).
  if (c.explorer.members < 2) f["explorer"]["members"].fail("disagreement needs at least 2 members");
  if (!c.achiever.td_imagined && !c.achiever.td_replay)
    f["achiever"]["td_imagined"].fail("false needs td_replay: true (the temporal distance would learn from nothing)");
  if (c.route.finish == "path" && c.route.goal == "latent")
    f["route"]["finish"].fail("path needs route.goal replay or node (the goal's replay state is where the path leads)");
  if (f.has("kind")) applyKind(c, c.kind);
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
    throw core::ConfigError("agent.kind", "unknown agent '" + kind +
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
  AgentConfig copy = c;  // the visitors take fields by reference
  Writer w;
  fields(w, copy);
  return w.n;
}

}  // namespace drs::agent
