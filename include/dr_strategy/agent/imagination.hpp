#pragma once
// What an agent update hands its policies: the batch's posterior states and the imagination
// starts drawn from them (the world model frozen meanwhile). Torch inside: only the agent's own
// sources include this and the policy headers.
#include <torch/torch.h>

#include "dr_strategy/learn/rssm.hpp"

namespace drs::agent {

/// One update's batch as the policies see it (every tensor detached from the world model).
struct ImagineBatch {
  learn::RssmImpl& rssm;         ///< the dynamics the policies imagine with
  const learn::RssmState& flat;  ///< [B T] posterior states of the batch
  const torch::Tensor& embed;    ///< [B, T, E] encoder embeddings
  const torch::Tensor& action;   ///< [B, T, A] the replay's actions (action t led to state t)
  const learn::RssmState& start; ///< [n] imagination starts, a subset of `flat`
  const torch::Tensor& sel;      ///< [n] the starts' indices into the flattened batch
  std::int64_t B, T;             ///< batch size and sequence length
  int horizon;                   ///< imagination steps H
};

/// Rows `idx` [n] of a flattened [N, ...] state: [n, ...].
inline learn::RssmState selectRows(const learn::RssmState& s, const torch::Tensor& idx) {
  return {s.logits.index_select(0, idx), s.stoch.index_select(0, idx), s.deter.index_select(0, idx)};
}

}  // namespace drs::agent
