#pragma once
// A graph of the places the replay has been, for goal mode's way to the goal (agent.route, a
// departure from the paper): nodes are k-means centres of the replay's posterior deters, and an
// edge i -> j says that the replay stepped from a state nearest i to one nearest j at least
// min_edge times. A goal is then reached hop by hop: the planner drives towards the next node's
// centre on a shortest route from the current state's node to the goal's, where a 15-step search
// straight at the goal cannot see past a wall. Torch-free interface; the centres are found with
// torch inside.
#include <cstdint>
#include <vector>

namespace drs::agent {

struct RouteConfig;

/// The graph and its all-pairs shortest routes (breadth first: every edge one hop).
class RouteGraph {
 public:
  /// Builds from `deters` [B * T * D] row-major (B sequences of T steps) and `first` [B * T] (1
  /// where a sequence starts an episode: no edge into it): cfg.nodes centres (k-means++ then
  /// cfg.iters Lloyd rounds, seeded), edges of cfg.min_edge or more transitions. The first
  /// cfg.warmup steps of every sequence are left out: the posterior, started from zeros at the
  /// window's start, has not taken the context in yet.
  void build(const std::vector<float>& deters, const std::vector<std::uint8_t>& first, int B, int T, int D,
             const RouteConfig& cfg, std::uint64_t seed);
  /// True before build().
  bool empty() const { return K_ == 0; }
  /// Number of nodes.
  int nodes() const { return K_; }
  /// Number of directed edges.
  int edges() const;
  /// The node whose centre is nearest `deter` [D] (L2).
  int node(const float* deter) const;
  /// The next node on a shortest route from `from` to `to`: `to` itself if they are equal or
  /// adjacent, -1 if `to` cannot be reached from `from`.
  int nextHop(int from, int to) const;
  /// Hops of a shortest route (0 if equal, -1 if unreachable).
  int hops(int from, int to) const;
  /// The centre of node `i` [D].
  const float* centre(int i) const { return &centres_[static_cast<std::size_t>(i) * D_]; }
  /// Share of ordered node pairs with a route (1: strongly connected).
  double reachable() const;
  /// Removes the edge `from` -> `to` (if there is one) and plans the routes again without it.
  void drop(int from, int to);

 private:
  void routes();  // next_ and hops_ from adj_

  int K_ = 0, D_ = 0;
  std::vector<float> centres_;         // [K, D]
  std::vector<std::vector<int>> adj_;  // out-neighbours
  std::vector<int> next_, hops_;       // [K, K]
};

/// Progress along a way of hops to a target, for dropping the hop that is not made: the fewest
/// hops left seen since the last restart, where that was (the frontier: where the way stopped,
/// wherever the agent has been pushed back to since) and the steps since.
struct StallWatch {
  int best = -1, frontier = -1, since = 0;
  /// Progress counts from a way of `hops` hops at `here` (-1, -1: from the next step's).
  void restart(int hops = -1, int here = -1) { best = hops, frontier = here, since = 0; }
  /// Counts one step, `hops` left (-1: no way) at `here`: true when `patience` (> 0) steps in a
  /// row have not come nearer than the best (the frontier's hop is then the one not made).
  /// `exempt`: a step that does not come nearer but does not count either.
  bool stalled(int hops, int here, int patience, bool exempt = false) {
    if (hops >= 0 && (best < 0 || hops < best)) {
      restart(hops, here);
      return false;
    }
    if (exempt) since = 0;
    return !exempt && patience > 0 && ++since >= patience && frontier >= 0;
  }
};

/// The way to one target over a graph, dropping hops that are not made (agent.route.hop_patience):
/// a replay edge says the robot once stepped from one node to the next, not that the planner can
/// drive it there from anywhere in the node. When `patience` steps pass without the agent entering
/// a node fewer hops from the target than any it was in since the target was set (or since the last
/// drop), the hop out of the nearest of them (the frontier, where the way stopped; the agent may
/// have been pushed back since) is dropped, for this target only, and the route planned again
/// without it. A new target, or reset(), starts from the whole graph.
class RouteFollower {
 public:
  /// patience 0: never drops (the graph's own routes).
  explicit RouteFollower(int patience = 0) : patience_(patience) {}
  /// Follows `graph` (kept by the caller, unchanged) from now on, with every edge.
  void reset(const RouteGraph& graph);
  /// One step of the way from node `here` to node `to`: the node to drive towards (`to` if equal or
  /// adjacent, -1 if no route is left), after counting this step and dropping a hop if it is due.
  int hop(int here, int to);
  /// Hops left from `here` to `to` over the edges not dropped (-1: none).
  int hops(int here, int to) const { return live_.hops(here, to); }
  /// Edges dropped for the current target.
  int dropped() const { return dropped_; }

 private:
  const RouteGraph* graph_ = nullptr;
  RouteGraph live_;  // the graph less the dropped edges
  int patience_;
  int to_ = -1, dropped_ = 0;
  StallWatch watch_;
};

/// The last leg inside the goal's node (agent.route.finish path). A node of deters can span most
/// of a room (the deters of one room are alike), so the achiever may take over several units
/// from the goal, beyond its planner's sight. The replay states of the node (and of the nodes next
/// to it: the node's own are cut into pieces) make a finer graph:
/// a state is joined to the next step of its window (a move the robot made) and to every state
/// whose frame the encoder embeds within `link` (L2: the same place seen again). A path over it
/// from the state that looks most like the current frame to the goal's state gives a subgoal a
/// few states ahead, near enough for the embedding to steer by.
class NodePath {
 public:
  /// `embeds` [m * E] the member states' embeddings; `seq` and `step` [m] their window and step
  /// in it; `first` [m] 1 where a state starts an episode (no move into it); `goal` the member
  /// the paths lead to.
  void build(const std::vector<float>& embeds, int E, const std::vector<std::int64_t>& seq, const std::vector<int>& step,
             const std::vector<std::uint8_t>& first, double link, int goal);
  bool empty() const { return m_ == 0; }
  int members() const { return m_; }
  struct Step {
    int here = -1;     ///< the member whose frame is nearest the query
    int hops = -1;     ///< states from it to the goal's along the path (-1: not connected)
    int subgoal = -1;  ///< the member `lookahead` states further along (the goal's at most)
  };
  /// The way from the frame embedded as `embed` [E].
  Step toward(const float* embed, int lookahead) const;
  /// toward(), counting this step: when `patience` steps (> 0) pass without the nearest state
  /// being fewer states from the goal's than any since build() or the last drop, the edge out of
  /// the nearest of them (the frontier: a look-alike link to a place the robot cannot drive to
  /// straight, or a move it cannot repeat) is dropped and the paths found again without it.
  /// Steps whose subgoal is the goal's state do not count (the goal is then in the planner's sight).
  Step follow(const float* embed, int lookahead, int patience);
  /// Edges dropped by follow() since build().
  int dropped() const { return dropped_; }
  /// The member the paths lead to.
  int goal() const { return goal_; }
  /// Member `i`'s embedding [E].
  const float* embed(int i) const { return &embeds_[static_cast<std::size_t>(i) * E_]; }

 private:
  void paths();  // next_ and hops_ from adj_ (breadth-first from the goal)

  int m_ = 0, E_ = 0, goal_ = -1;
  std::vector<float> embeds_;            // [m, E]
  std::vector<std::vector<int>> adj_;    // [m]: moves and links, both ways
  std::vector<int> next_, hops_;         // [m]: the neighbour one state nearer the goal, and states to it
  int dropped_ = 0;
  StallWatch watch_;  // follow()'s progress
};

}  // namespace drs::agent
