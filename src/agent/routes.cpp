#include "dr_strategy/agent/routes.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <random>

#include <torch/torch.h>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/core/error.hpp"

namespace drs::agent {

void RouteGraph::build(const std::vector<float>& deters, const std::vector<std::uint8_t>& first, int B, int T, int D,
                       const RouteConfig& cfg, std::uint64_t seed) {
  const std::int64_t all = static_cast<std::int64_t>(B) * T;
  if (B <= 0 || T <= 0 || D <= 0 || deters.size() != static_cast<std::size_t>(all * D) || first.size() != static_cast<std::size_t>(all))
    throw core::InvalidInput("RouteGraph::build: deters must be B*T*D and first B*T values");
  if (cfg.warmup >= T)
    throw core::InvalidInput("RouteGraph::build: agent.route.warmup " + std::to_string(cfg.warmup) + " leaves nothing of sequences of " + std::to_string(T));
  const int W = cfg.warmup, U = T - W;  // steps kept per sequence
  const std::int64_t n = static_cast<std::int64_t>(B) * U;
  if (n < cfg.nodes) throw core::InvalidInput("RouteGraph::build: " + std::to_string(n) + " states for " +
                                        std::to_string(cfg.nodes) + " nodes (agent.route.nodes): too few");
  torch::NoGradGuard ng;
  auto x = torch::from_blob(const_cast<float*>(deters.data()), {B, T, D}, torch::kFloat32).slice(1, W).reshape({n, D}).contiguous();
  std::mt19937_64 rng(seed);
  const int K = cfg.nodes;
  // k-means++: each next centre drawn with probability proportional to the squared distance to
  // the nearest centre so far.
  std::vector<std::int64_t> picked{std::uniform_int_distribution<std::int64_t>(0, n - 1)(rng)};
  auto d2 = (x - x[picked[0]]).pow(2).sum(1);
  for (int k = 1; k < K; ++k) {
    auto w = d2.contiguous();
    if (w.sum().item<double>() > 0) {
      std::discrete_distribution<std::int64_t> pick(w.data_ptr<float>(), w.data_ptr<float>() + n);
      picked.push_back(pick(rng));
    } else {  // fewer distinct states than nodes: the rest are copies (their clusters stay empty)
      picked.push_back(std::uniform_int_distribution<std::int64_t>(0, n - 1)(rng));
    }
    d2 = torch::minimum(d2, (x - x[picked.back()]).pow(2).sum(1));
  }
  auto c = x.index_select(0, torch::tensor(picked, torch::kInt64)).clone();
  torch::Tensor assign;
  for (int i = 0; i <= cfg.iters; ++i) {
    assign = torch::cdist(x, c).argmin(1);
    if (i == cfg.iters) break;
    auto sums = torch::zeros_like(c).index_add_(0, assign, x);
    auto counts = torch::zeros({K}, x.options()).index_add_(0, assign, torch::ones({n}, x.options()));
    auto filled = counts > 0;  // an empty cluster keeps its centre
    c = torch::where(filled.unsqueeze(1), sums / counts.clamp_min(1).unsqueeze(1), c);
  }
  K_ = K;
  D_ = D;
  c = c.contiguous();
  centres_.assign(c.data_ptr<float>(), c.data_ptr<float>() + static_cast<std::size_t>(K) * D);

  std::vector<int> counts(static_cast<std::size_t>(K) * K, 0);
  auto a = assign.contiguous();
  const std::int64_t* ap = a.data_ptr<std::int64_t>();
  for (int b = 0; b < B; ++b)
    for (int t = 1; t < U; ++t) {
      const std::int64_t g = static_cast<std::int64_t>(b) * U + t;
      if (first[static_cast<std::size_t>(b) * T + W + t] || ap[g] == ap[g - 1]) continue;
      ++counts[ap[g - 1] * K + ap[g]];
    }
  adj_.assign(K, {});
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j)
      if (i != j && counts[static_cast<std::size_t>(i) * K + j] >= cfg.min_edge) adj_[i].push_back(j);
  routes();
}

void RouteGraph::routes() {
  const int K = K_;
  next_.assign(static_cast<std::size_t>(K) * K, -1);
  hops_.assign(static_cast<std::size_t>(K) * K, -1);
  for (int s = 0; s < K; ++s) {
    int* next = &next_[static_cast<std::size_t>(s) * K];
    int* hops = &hops_[static_cast<std::size_t>(s) * K];
    next[s] = s;
    hops[s] = 0;
    std::deque<int> q{s};
    while (!q.empty()) {
      const int u = q.front();
      q.pop_front();
      for (int v : adj_[u]) {
        if (hops[v] >= 0) continue;
        hops[v] = hops[u] + 1;
        next[v] = u == s ? v : next[u];
        q.push_back(v);
      }
    }
  }
}

int RouteGraph::edges() const {
  int e = 0;
  for (const auto& a : adj_) e += static_cast<int>(a.size());
  return e;
}

int RouteGraph::node(const float* deter) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < K_; ++k) {
    const float* c = centre(k);
    double d = 0;
    for (int i = 0; i < D_; ++i) d += (deter[i] - c[i]) * static_cast<double>(deter[i] - c[i]);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

int RouteGraph::nextHop(int from, int to) const { return next_[static_cast<std::size_t>(from) * K_ + to]; }

int RouteGraph::hops(int from, int to) const { return hops_[static_cast<std::size_t>(from) * K_ + to]; }

double RouteGraph::reachable() const {
  if (K_ == 0) return 0;
  const auto n = std::count_if(hops_.begin(), hops_.end(), [](int h) { return h >= 0; });
  return static_cast<double>(n) / hops_.size();
}

void RouteGraph::drop(int from, int to) {
  auto& out = adj_[static_cast<std::size_t>(from)];
  const auto it = std::find(out.begin(), out.end(), to);
  if (it == out.end()) return;
  out.erase(it);
  routes();
}

void RouteFollower::reset(const RouteGraph& graph) {
  graph_ = &graph;
  live_ = graph;
  to_ = -1;
  dropped_ = 0;
  watch_.restart();
}

int RouteFollower::hop(int here, int to) {
  if (to != to_) {  // a new target: every edge again
    if (dropped_ > 0) live_ = *graph_;
    to_ = to;
    dropped_ = 0;
    watch_.restart(live_.hops(here, to), here);
  }
  if (watch_.stalled(live_.hops(here, to), here, patience_)) {
    const int next = live_.nextHop(watch_.frontier, to);
    if (next >= 0 && next != watch_.frontier) {
      live_.drop(watch_.frontier, next);
      ++dropped_;
    }
    watch_.restart(live_.hops(here, to), here);  // progress is counted from here on
  }
  return live_.nextHop(here, to);
}

void NodePath::build(const std::vector<float>& embeds, int E, const std::vector<std::int64_t>& seq,
                     const std::vector<int>& step, const std::vector<std::uint8_t>& first, double link, int goal) {
  const int m = static_cast<int>(seq.size());
  if (E <= 0 || embeds.size() != static_cast<std::size_t>(m) * E || step.size() != seq.size() || first.size() != seq.size() ||
      goal < 0 || goal >= m)
    throw core::InvalidInput("NodePath::build: embeds must be m*E, seq / step / first m values and the goal a member");
  m_ = m;
  E_ = E;
  goal_ = goal;
  embeds_ = embeds;
  dropped_ = 0;
  watch_.restart();
  std::vector<std::vector<int>>& adj = adj_;
  adj.assign(m, {});
  {
    torch::NoGradGuard ng;
    auto x = torch::from_blob(embeds_.data(), {m, E}, torch::kFloat32);
    auto near = (torch::cdist(x, x) < link).to(torch::kUInt8).contiguous();
    const std::uint8_t* p = near.data_ptr<std::uint8_t>();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        if (i != j && p[static_cast<std::size_t>(i) * m + j]) adj[i].push_back(j);
  }
  // A move: the next step of the same window (the member list is in any order).
  std::vector<int> order(m);
  for (int i = 0; i < m; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return seq[a] != seq[b] ? seq[a] < seq[b] : step[a] < step[b]; });
  for (int k = 1; k < m; ++k) {
    const int a = order[k - 1], b = order[k];
    if (seq[a] == seq[b] && step[b] == step[a] + 1 && !first[b]) {
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  }
  paths();
}

void NodePath::paths() {
  next_.assign(m_, -1);
  hops_.assign(m_, -1);
  hops_[goal_] = 0;
  next_[goal_] = goal_;
  std::deque<int> q{goal_};
  while (!q.empty()) {
    const int u = q.front();
    q.pop_front();
    for (int v : adj_[u]) {
      if (hops_[v] >= 0) continue;
      hops_[v] = hops_[u] + 1;
      next_[v] = u;
      q.push_back(v);
    }
  }
}

NodePath::Step NodePath::toward(const float* embed, int lookahead) const {
  Step s;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m_; ++i) {
    const float* e = this->embed(i);
    double d = 0;
    for (int k = 0; k < E_; ++k) d += (e[k] - embed[k]) * static_cast<double>(e[k] - embed[k]);
    if (d < best) best = d, s.here = i;
  }
  if (s.here < 0) return s;
  s.hops = hops_[s.here];
  if (s.hops < 0) return s;
  s.subgoal = s.here;
  for (int k = 0; k < lookahead && hops_[s.subgoal] > 0; ++k) s.subgoal = next_[s.subgoal];
  return s;
}

NodePath::Step NodePath::follow(const float* embed, int lookahead, int patience) {
  Step s = toward(embed, lookahead);
  // The goal itself in sight: the last fraction is the planner's, no edge to blame.
  if (!watch_.stalled(s.hops, s.here, patience, s.subgoal == goal_)) return s;
  const int a = watch_.frontier, b = next_[a];
  if (b >= 0 && b != a) {
    auto cut = [&](int from, int to) {
      auto& out = adj_[static_cast<std::size_t>(from)];
      out.erase(std::remove(out.begin(), out.end(), to), out.end());
    };
    cut(a, b);
    cut(b, a);
    ++dropped_;
    paths();
  }
  watch_.restart();  // progress counts from the next step on, over the paths left
  return toward(embed, lookahead);
}

}  // namespace drs::agent
