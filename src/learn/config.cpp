#include "dr_strategy/learn/config.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/yaml_checks.hpp"
#include "dr_strategy/core/yaml_path.hpp"

#ifndef DRS_CONFIG_DIR
#define DRS_CONFIG_DIR "config"
#endif

namespace drs::learn {

namespace fs = std::filesystem;

namespace {

double nonNegative(const core::YamlField& f) {
  double v = f.as<double>();
  if (!(v >= 0)) f.fail("expected a number >= 0");
  return v;
}

double unitInterval(const core::YamlField& f) {
  double v = f.as<double>();
  if (!(v >= 0 && v <= 1)) f.fail("expected a number in [0, 1]");
  return v;
}

std::vector<int> kernelList(const core::YamlField& f) {
  auto v = f.as<std::vector<int>>();
  if (v.empty()) f.fail("expected a non-empty list of kernel sizes");
  for (int k : v)
    if (k < 2 || k > 9) f.fail("kernel sizes must be in [2, 9]");
  return v;
}

std::string text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

void setPath(YAML::Node node, const std::vector<std::string>& keys, std::size_t i,
             const YAML::Node& value, const std::string& where) {
  if (!node.IsMap() || !node[keys[i]].IsDefined())
    throw core::ConfigError(where, "no field '" + keys[i] + "' to override");
  if (i + 1 == keys.size())
    node[keys[i]] = value;
  else
    setPath(node[keys[i]], keys, i + 1, value, where);
}

// Adds to `node` every field of `defaults` it lacks, recursively through maps.
void fillMissing(YAML::Node node, const YAML::Node& defaults) {
  if (!node.IsMap() || !defaults.IsMap()) return;
  for (const auto& kv : defaults) {
    const auto key = kv.first.as<std::string>();
    if (!node[key].IsDefined())
      node[key] = YAML::Clone(kv.second);
    else
      fillMissing(node[key], kv.second);
  }
}

// Fields renamed since runs were first stored: {old path, new path}.
struct Rename {
  std::vector<std::string> from, to;
};
const std::vector<Rename>& renames() {
  static const std::vector<Rename> r{{{"agent", "train", "replay_chunk"}, {"replay", "chunk"}}};
  return r;
}

}  // namespace

void moveRenamedFields(YAML::Node root, const std::string& where, std::ostream* log) {
  if (!root.IsMap()) return;
  for (const auto& r : renames()) {
    const YAML::Node old_value = core::findPath(root, r.from);
    if (!old_value.IsDefined()) continue;
    const YAML::Node new_value = core::findPath(root, r.to);
    if (new_value.IsDefined() && text(new_value) != text(old_value))
      throw core::ConfigError(where, core::joinDotted(r.from) + " (" + text(old_value) + ") and " + core::joinDotted(r.to) + " (" +
                                   text(new_value) + ") disagree; " + core::joinDotted(r.to) +
                                   " is the one field now: delete " + core::joinDotted(r.from) +
                                   " and keep the value the run should use in " + core::joinDotted(r.to));
    static std::mutex told_mutex;
    static std::set<std::string> told;  // once per file and field in a process (configs load more than once)
    std::lock_guard<std::mutex> lock(told_mutex);
    if (log && told.insert(where + " " + core::joinDotted(r.from)).second)
      *log << "warning: " << where << ": " << core::joinDotted(r.from) << " is deprecated, read as " << core::joinDotted(r.to) << " ("
           << text(old_value) << ")" << std::endl;
    YAML::Node parent = root;
    for (std::size_t i = 0; i + 1 < r.to.size(); ++i) {
      if (!parent[r.to[i]].IsDefined()) parent[r.to[i]] = YAML::Node(YAML::NodeType::Map);
      parent.reset(parent[r.to[i]]);
    }
    parent[r.to.back()] = YAML::Clone(old_value);
    YAML::Node old_parent = core::findPath(root, std::vector<std::string>(r.from.begin(), r.from.end() - 1));
    old_parent.remove(r.from.back());
  }
}

int WorldModelConfig::encoderOutSide() const {
  int s = image_size;
  for (int k : encoder.kernels) s = (s - k) / 2 + 1;
  return s;
}

int WorldModelConfig::embedDim() const {
  const int s = encoderOutSide();
  return (encoder.depth << (encoder.kernels.size() - 1)) * s * s;
}

int WorldModelConfig::decoderOutSide() const {
  int s = 1;
  for (int k : decoder.kernels) s = (s - 1) * 2 + k;
  return s;
}

void WorldModelConfig::validate(const std::string& where) const {
  int s = image_size;
  for (std::size_t i = 0; i < encoder.kernels.size(); ++i) {
    s = (s - encoder.kernels[i]) / 2 + 1;
    if (s < 1)
      throw core::ConfigError(where + ": world_model.encoder.kernels",
                        "image_size " + std::to_string(image_size) + " is too small for " +
                            std::to_string(encoder.kernels.size()) + " stride-2 convs");
  }
  if (decoderOutSide() != image_size)
    throw core::ConfigError(where + ": world_model.decoder.kernels",
                      "decoder output is " + std::to_string(decoderOutSide()) + "x" +
                          std::to_string(decoderOutSide()) + ", image_size is " +
                          std::to_string(image_size));
  if (decoder.kind != "conv_transpose" && decoder.kind != "subpixel")
    throw core::ConfigError(where + ": world_model.decoder.kind",
                      "expected conv_transpose or subpixel, got '" + decoder.kind + "'");
  if (decoder.kind == "subpixel")
    for (int k : decoder.kernels)
      if (k > 6)
        throw core::ConfigError(where + ": world_model.decoder.kernels",
                          "subpixel layers cover kernels up to 6, got " + std::to_string(k));
  if (kl.balance < 0 || kl.balance > 1)
    throw core::ConfigError(where + ": world_model.kl.balance",
                      "expected a number in [0, 1], got " + std::to_string(kl.balance));
}

WorldModelConfig parseWorldModel(const core::YamlField& f) {
  f.onlyKeys({"image_size", "action_dim", "encoder", "decoder", "rssm", "embed_head", "kl",
               "loss_scales", "opt", "batch", "length", "compass", "compass_dropout"});
  WorldModelConfig c;
  c.image_size = core::positiveInt(f["image_size"]);
  if (f.has("action_dim")) c.action_dim = f["action_dim"].as<int>();
  if (f.has("compass")) c.compass = f["compass"].as<bool>();
  if (f.has("compass_dropout")) c.compass_dropout = unitInterval(f["compass_dropout"]);
  {
    auto e = f["encoder"];
    e.onlyKeys({"depth", "kernels", "frames"});
    c.encoder.depth = core::positiveInt(e["depth"]);
    c.encoder.kernels = kernelList(e["kernels"]);
    if (e.has("frames")) {
      c.encoder.frames = e["frames"].as<int>();
      if (c.encoder.frames != 1 && c.encoder.frames != 2)
        e["frames"].fail("expected 1 or 2, got " + std::to_string(c.encoder.frames));
    }
  }
  {
    auto d = f["decoder"];
    d.onlyKeys({"depth", "kernels", "kind", "linear_start", "channels"});
    c.decoder.depth = core::positiveInt(d["depth"]);
    c.decoder.kernels = kernelList(d["kernels"]);
    c.decoder.kind = d["kind"].as<std::string>();
    if (d.has("linear_start")) c.decoder.linear_start = d["linear_start"].as<bool>();
    if (d.has("channels")) {
      c.decoder.channels = d["channels"].as<std::vector<int>>();
      if (!c.decoder.channels.empty() && c.decoder.channels.size() + 1 != c.decoder.kernels.size())
        d["channels"].fail("expected one channel count per layer but the last (" +
                           std::to_string(c.decoder.kernels.size() - 1) + "), or [] for depth's");
      for (int ch : c.decoder.channels)
        if (ch < 1) d["channels"].fail("expected positive channel counts");
    }
  }
  {
    auto r = f["rssm"];
    r.onlyKeys({"deter", "hidden", "stoch", "classes", "update_bias", "discrete"});
    c.rssm.deter = core::positiveInt(r["deter"]);
    c.rssm.hidden = core::positiveInt(r["hidden"]);
    c.rssm.stoch = core::positiveInt(r["stoch"]);
    c.rssm.classes = core::positiveInt(r["classes"]);
    c.rssm.update_bias = r["update_bias"].as<double>();
    if (r.has("discrete")) c.rssm.discrete = r["discrete"].as<bool>();
  }
  {
    auto h = f["embed_head"];
    h.onlyKeys({"layers", "units", "grad"});
    c.embed_head.layers = h["layers"].as<int>();
    if (c.embed_head.layers < 0) h["layers"].fail("expected an integer >= 0");
    c.embed_head.units = core::positiveInt(h["units"]);
    c.embed_head_grad = h["grad"].as<bool>();
  }
  {
    auto k = f["kl"];
    k.onlyKeys({"free", "balance", "scale", "free_avg", "overshoot", "overshoot_scale"});
    c.kl.free = nonNegative(k["free"]);
    c.kl.balance = unitInterval(k["balance"]);
    c.kl.scale = nonNegative(k["scale"]);
    c.kl.free_avg = k["free_avg"].as<bool>();
    if (k.has("overshoot")) c.kl.overshoot = core::positiveInt(k["overshoot"]);
    if (k.has("overshoot_scale")) c.kl.overshoot_scale = nonNegative(k["overshoot_scale"]);
  }
  {
    auto s = f["loss_scales"];
    s.onlyKeys({"image", "embed", "prior_image", "prior_embed", "inverse", "compass"});
    c.image_scale = nonNegative(s["image"]);
    c.embed_scale = nonNegative(s["embed"]);
    if (s.has("prior_image")) c.prior_image_scale = nonNegative(s["prior_image"]);
    if (s.has("prior_embed")) c.prior_embed_scale = nonNegative(s["prior_embed"]);
    if (s.has("inverse")) c.inverse_scale = nonNegative(s["inverse"]);
    if (s.has("compass")) c.compass_scale = nonNegative(s["compass"]);
  }
  {
    auto o = f["opt"];
    o.onlyKeys({"lr", "eps", "clip", "wd"});
    c.opt.lr = nonNegative(o["lr"]);
    if (c.opt.lr <= 0) o["lr"].fail("expected a number > 0");
    c.opt.eps = nonNegative(o["eps"]);
    c.opt.clip = nonNegative(o["clip"]);
    c.opt.wd = nonNegative(o["wd"]);
    if (c.opt.wd >= 1) o["wd"].fail("expected a number in [0, 1)");
  }
  c.batch = core::positiveInt(f["batch"]);
  c.length = core::positiveInt(f["length"]);
  if (c.length < 2) f["length"].fail("expected at least 2 steps");
  if (c.kl.overshoot >= c.length)
    f["kl"]["overshoot"].fail("expected fewer steps than a sequence's length (" + std::to_string(c.length) + ")");
  c.validate(f.file());
  return c;
}

YAML::Node toYaml(const WorldModelConfig& c) {
  YAML::Node n;
  n["image_size"] = c.image_size;
  n["action_dim"] = c.action_dim;
  n["compass"] = c.compass;
  n["compass_dropout"] = c.compass_dropout;
  n["encoder"]["depth"] = c.encoder.depth;
  n["encoder"]["kernels"] = c.encoder.kernels;
  n["encoder"]["frames"] = c.encoder.frames;
  n["decoder"]["depth"] = c.decoder.depth;
  n["decoder"]["kernels"] = c.decoder.kernels;
  n["decoder"]["kind"] = c.decoder.kind;
  n["decoder"]["linear_start"] = c.decoder.linear_start;
  n["decoder"]["channels"] = c.decoder.channels;
  n["rssm"]["deter"] = c.rssm.deter;
  n["rssm"]["hidden"] = c.rssm.hidden;
  n["rssm"]["stoch"] = c.rssm.stoch;
  n["rssm"]["classes"] = c.rssm.classes;
  n["rssm"]["update_bias"] = c.rssm.update_bias;
  n["rssm"]["discrete"] = c.rssm.discrete;
  n["embed_head"]["layers"] = c.embed_head.layers;
  n["embed_head"]["units"] = c.embed_head.units;
  n["embed_head"]["grad"] = c.embed_head_grad;
  n["kl"]["free"] = c.kl.free;
  n["kl"]["balance"] = c.kl.balance;
  n["kl"]["scale"] = c.kl.scale;
  n["kl"]["free_avg"] = c.kl.free_avg;
  n["kl"]["overshoot"] = c.kl.overshoot;
  n["kl"]["overshoot_scale"] = c.kl.overshoot_scale;
  n["loss_scales"]["image"] = c.image_scale;
  n["loss_scales"]["embed"] = c.embed_scale;
  n["loss_scales"]["prior_image"] = c.prior_image_scale;
  n["loss_scales"]["prior_embed"] = c.prior_embed_scale;
  n["loss_scales"]["inverse"] = c.inverse_scale;
  n["loss_scales"]["compass"] = c.compass_scale;
  n["opt"]["lr"] = c.opt.lr;
  n["opt"]["eps"] = c.opt.eps;
  n["opt"]["clip"] = c.opt.clip;
  n["opt"]["wd"] = c.opt.wd;
  n["batch"] = c.batch;
  n["length"] = c.length;
  for (auto k : {"encoder", "decoder"}) n[k]["kernels"].SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

std::string resolvePresetPath(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  fs::path p = fs::path(DRS_CONFIG_DIR) / (name_or_path + ".yaml");
  if (fs::is_regular_file(p)) return p.string();
  std::string known;
  if (fs::is_directory(DRS_CONFIG_DIR))
    for (const auto& e : fs::directory_iterator(DRS_CONFIG_DIR))
      if (e.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + e.path().stem().string();
  throw core::ConfigError(name_or_path, "no such preset file or preset name (known in " +
                                      std::string(DRS_CONFIG_DIR) + ": " + known + ")");
}

RunConfig loadRunConfig(const std::string& name_or_path, const std::vector<std::string>& overrides,
                        const YAML::Node& defaults) {
  const std::string path = resolvePresetPath(name_or_path);
  core::YamlField file = core::YamlField::loadFile(path);
  YAML::Node root = YAML::Clone(file.node());
  // The package's presets hold only their differences from defaults.yaml beside them.
  const fs::path dir = fs::path(DRS_CONFIG_DIR), base = dir / "defaults.yaml";
  std::error_code ec;  // equivalent() is false (not a throw) for a path that does not exist
  if (fs::equivalent(fs::absolute(path).parent_path(), dir, ec) && !fs::equivalent(path, base, ec)) {
    if (!root.IsMap()) file.fail("expected a map of fields (an empty preset is {})");
    fillMissing(root, core::YamlField::loadFile(base.string()).node());
  }
  moveRenamedFields(root, path, &std::cerr);  // a run stored before a rename
  fillMissing(root, defaults);
  for (const auto& o : overrides) {
    auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw core::ConfigError(path, "override '" + o + "' is not of the form a.b.c=value");
    for (const auto& r : renames())
      if (o.substr(0, eq) == core::joinDotted(r.from))
        throw core::ConfigError(path, "override " + core::joinDotted(r.from) + " is now " + core::joinDotted(r.to) + " (--set " +
                                    core::joinDotted(r.to) + "=" + o.substr(eq + 1) + ")");
    const std::vector<std::string> keys = core::splitDotted(o.substr(0, eq));
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw core::ConfigError(path, "override '" + o + "': value is not valid YAML");
    }
    setPath(root, keys, 0, value, path + ": override " + o.substr(0, eq));
  }
  core::YamlField f(root, path, "");
  RunConfig c;
  c.name = name_or_path;
  c.root = root;
  for (const auto& k : f.keys())
    if (!f[k].isMap() && k != "device" && k != "threads" && k != "seed")
      f[k].fail("unknown top-level field '" + k + "' (known: device, threads, seed, and sections)");
  c.device = f["device"].as<std::string>();
  if (c.device.rfind("cpu", 0) != 0 && c.device.rfind("cuda", 0) != 0)
    f["device"].fail("expected cpu or cuda[:index]");
  c.threads = core::positiveInt(f["threads"]);
  c.seed = static_cast<std::uint64_t>(f["seed"].as<int>());
  c.world_model = parseWorldModel(f["world_model"]);
  {
    auto r = f["replay"];
    r.onlyKeys({"capacity", "chunk"});
    c.replay.capacity = static_cast<std::uint64_t>(r["capacity"].as<double>());
    if (c.replay.capacity < 1) r["capacity"].fail("expected a positive number");
    c.replay.chunk = static_cast<std::uint64_t>(core::positiveInt(r["chunk"]));
    if (c.replay.chunk > c.replay.capacity) r["chunk"].fail("must not exceed replay.capacity");
  }
  {
    auto t = f["train_wm"];
    t.onlyKeys({"log_every", "checkpoint_every", "eval_sequences", "eval_context", "eval_horizon", "holdout",
                "fidelity_every"});
    c.train_wm.log_every = core::positiveInt(t["log_every"]);
    c.train_wm.checkpoint_every = core::positiveInt(t["checkpoint_every"]);
    c.train_wm.eval_sequences = core::positiveInt(t["eval_sequences"]);
    c.train_wm.eval_context = core::positiveInt(t["eval_context"]);
    c.train_wm.eval_horizon = core::positiveInt(t["eval_horizon"]);
    c.train_wm.holdout = t["holdout"].as<double>();
    if (!(c.train_wm.holdout > 0 && c.train_wm.holdout < 1)) t["holdout"].fail("expected a number in (0, 1)");
    if (t.has("fidelity_every")) {
      c.train_wm.fidelity_every = t["fidelity_every"].as<int>();
      if (c.train_wm.fidelity_every < 0) t["fidelity_every"].fail("expected >= 0");
    }
  }
  return c;
}

std::string dumpRunConfig(const RunConfig& c) {
  YAML::Node root = YAML::Clone(c.root);
  root["world_model"] = toYaml(c.world_model);
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::vector<std::string> architectureDiff(const WorldModelConfig& a, const WorldModelConfig& b) {
  std::vector<std::string> out;
  YAML::Node x = toYaml(a), y = toYaml(b);
  const char* fields[][2] = {{"image_size", nullptr},  {"action_dim", nullptr},
                             {"compass", nullptr},
                             {"encoder", "depth"},     {"encoder", "kernels"},
                             {"encoder", "frames"},
                             {"decoder", "depth"},     {"decoder", "kernels"},
                             {"decoder", "kind"},      {"rssm", "deter"},
                             {"rssm", "hidden"},       {"rssm", "stoch"},
                             {"rssm", "classes"},      {"rssm", "discrete"},
                             {"embed_head", "layers"},
                             {"embed_head", "units"}};
  for (const auto& f : fields) {
    YAML::Node u = f[1] ? x[f[0]][f[1]] : x[f[0]];
    YAML::Node v = f[1] ? y[f[0]][f[1]] : y[f[0]];
    if (text(u) != text(v))
      out.push_back(std::string("world_model.") + f[0] + (f[1] ? std::string(".") + f[1] : "") + ": " +
                    text(u) + " vs " + text(v));
  }
  return out;
}

}  // namespace drs::learn
