#pragma once
// Replay buffer of uint8 frames, actions and episode flags, with chunked persistence. No torch.
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// Sizes of a replay buffer.
struct ReplayConfig {
  std::uint64_t capacity = 1000000;  ///< steps kept in memory; the oldest are dropped first
  int image_size = 64;               ///< frames are image_size x image_size x 3 bytes
  int action_dim = 2;                ///< floats per action
  std::uint64_t chunk = 1000;        ///< steps per chunk file on disk (<= capacity)
  /// Floats of ground truth per step (stateVector(): x, y, yaw, then the world's joints); 0 =
  /// none. Diagnostics, except the yaw a world model with compass on reads.
  int state_dim = 0;
};

/// The ground truth of a world as replay stores it: x, y, yaw, then the joints.
std::vector<float> stateVector(const WorldState& s);

/// A batch of B contiguous sequences of T steps, batch-major: element (b, t) is at b * T + t.
struct ReplayBatch {
  int batch = 0;                      ///< B
  int length = 0;                     ///< T
  int image_size = 0;                 ///< frames are image_size^2 x 3 bytes (HWC, rgb8)
  int action_dim = 0;                 ///< floats per action
  std::vector<std::uint8_t> frames;   ///< B * T * image_size^2 * 3
  std::vector<float> actions;         ///< B * T * action_dim; action (b, t) led to frame (b, t)
  std::vector<std::uint8_t> is_first; ///< B * T; 1 where an episode starts (the model resets)
  std::vector<std::uint8_t> is_last;  ///< B * T; 1 where an episode ends
  int state_dim = 0;                  ///< floats of ground truth per step (0: none kept)
  std::vector<float> state;           ///< B * T * state_dim; NaN where the step's truth is unknown
  std::vector<std::uint64_t> start;   ///< B global step indices of each sequence's first step
  std::vector<std::uint32_t> stream;  ///< B * T; the stream of each step (one per sequence)
};

/// What loading a replay directory found.
struct ReplayLoadReport {
  int chunks_loaded = 0;   ///< chunk files read
  int chunks_skipped = 0;  ///< truncated or corrupt chunk files skipped with a warning
  std::uint64_t steps = 0; ///< steps read from disk (before dropping beyond capacity)
  std::uint64_t steps_dropped = 0;  ///< steps on disk beyond the mark load() was given, not read
};

/// Where a saved replay stream ends (what a checkpoint covers): every chunk file before
/// `chunk`, and the first `steps` steps of chunk file `chunk` (0: none of it).
struct ReplayMark {
  std::uint64_t chunk = 0;  ///< index of the chunk file that holds the end
  std::uint64_t steps = 0;  ///< steps of that chunk file within the mark
};

/// Ring buffer of steps. Step g (a global index counted from the first step this buffer got) holds
/// the frame observed at g, the action that led to it (zeros at an episode start) and flags.
///
/// Streams: every step belongs to a stream (a stream id: one sender of experience, e.g. one actor
/// feeding a trainer; 0 unless add() says otherwise). Steps of several streams may interleave in
/// global order; a stream's own steps, in the order they were added, are its trajectory.
///
/// Contract:
/// - add() copies the frame; frames must be image_size^2 rgb8 and actions action_dim finite
///   floats, otherwise InvalidInput is thrown and nothing is stored. With state_dim > 0 it also
///   keeps the step's ground truth (state_dim floats, or unknown = NaN when none is given).
/// - Valid global indices are [begin(), end()); size() = end() - begin() <= capacity.
/// - Sampling never returns a step outside [begin(), end()). A sampled sequence (and a sampled
///   pair) lies within one stream: T consecutive steps of that stream, whatever the other
///   streams added in between. Sequences may span an episode boundary of their stream: is_first
///   marks it and the world model resets its state there.
/// - The first step a stream adds to this buffer (by add() or load()) is stored as is_first.
/// - With a save directory set, every `chunk` new steps are written at once as the next chunk
///   file, atomically (temp file + fsync + rename), so a crash loses at most the open chunk;
///   flush() also writes the open chunk (rewritten whole when it completes).
/// - Not thread-safe: one writer, and sampling from the same thread (or external locking).
class ReplayBuffer {
 public:
  /// Throws ConfigError for a zero capacity, bad sizes, or chunk > capacity.
  explicit ReplayBuffer(const ReplayConfig& config);

  /// Appends one step to `stream`. `action` is the action that led to `frame` (zeros if
  /// is_first). `state`: the step's ground truth (stateVector(); empty = unknown), at most
  /// state_dim values are kept (missing ones are NaN).
  void add(const Image& frame, const std::vector<float>& action, bool is_first, bool is_last,
           const std::vector<float>& state = {}, std::uint32_t stream = 0);
  /// Appends one step from raw bytes (image_size^2 * 3), action_dim floats and, if not null,
  /// state_dim floats of ground truth.
  void add(const std::uint8_t* frame, const float* action, bool is_first, bool is_last,
           const float* state = nullptr, std::uint32_t stream = 0);

  /// Steps held in memory.
  std::uint64_t size() const { return end_ - begin_; }
  /// First valid global index.
  std::uint64_t begin() const { return begin_; }
  /// One past the last valid global index (= total steps ever added or loaded).
  std::uint64_t end() const { return end_; }
  /// The configuration.
  const ReplayConfig& config() const { return config_; }
  /// Bytes per stored frame.
  std::size_t frameBytes() const { return frame_bytes_; }

  /// Pointer to the frame of global step g; throws InvalidInput if g is not held.
  const std::uint8_t* frame(std::uint64_t g) const;
  /// Pointer to the action of global step g; throws InvalidInput if g is not held.
  const float* action(std::uint64_t g) const;
  /// Flags of global step g; throws InvalidInput if g is not held.
  bool isFirst(std::uint64_t g) const;
  /// True if step g ends an episode.
  bool isLast(std::uint64_t g) const;
  /// The state_dim floats of ground truth of step g (NaN: unknown); throws InvalidInput if g is
  /// not held or state_dim is 0.
  const float* state(std::uint64_t g) const;
  /// The stream of step g; throws InvalidInput if g is not held.
  std::uint32_t stream(std::uint64_t g) const;
  /// Ids of the streams with steps held, ascending.
  std::vector<std::uint32_t> streams() const;
  /// Steps of `stream` held (0 for an unknown stream).
  std::uint64_t streamSize(std::uint32_t stream) const;
  /// The sequences of `length` steps sampling can pick from: over every stream, its steps held
  /// minus length - 1 (none for a shorter stream).
  std::uint64_t windows(int length) const;

  /// B sequences of T consecutive steps of one stream, uniformly over windows(T) (a stream is
  /// picked in proportion to its windows). Throws InvalidInput if B, T < 1 or no stream holds
  /// T steps.
  ReplayBatch sample(int batch, int length, std::mt19937_64& rng) const;
  /// The sequences starting at the given global indices: each the start and the next T - 1
  /// steps of its stream (a single stream: start + T <= end()). Throws InvalidInput if a start
  /// is not held or its stream holds fewer than T steps from it.
  ReplayBatch gather(const std::vector<std::uint64_t>& starts, int length) const;
  /// `n` pairs (t, t') of global indices, t' the step k steps after t in t's stream, k uniform
  /// in [min_k, max_k], both held: the focused-sampling pairs "a state and one k steps later in
  /// the same stream".
  std::vector<std::pair<std::uint64_t, std::uint64_t>> samplePairs(int n, int min_k, int max_k,
                                                                   std::mt19937_64& rng) const;

  /// Writes chunks of steps added from now on to `dir` (created if needed), numbered after the
  /// chunks already there. Does not load them.
  void setSaveDir(const std::string& dir);
  /// Writes the open (incomplete) chunk too; a later save of the same chunk replaces it.
  /// Returns where the saved stream now ends (the save directory holds every step added).
  ReplayMark flush();
  /// Appends every chunk file in `dir` in file order (the oldest dropped beyond capacity), or,
  /// with `upto`, only the steps before that mark (the steps after it are counted as dropped).
  /// Truncated or corrupt chunks are skipped with a warning on stderr and counted; the step
  /// after a gap (skipped or missing chunk), in each stream, is marked is_first. Steps keep their
  /// stream ids (chunks written before streams existed, versions 1 and 2, load as stream 0). A
  /// valid chunk with another image size or action dimension throws DataError naming the file.
  ReplayLoadReport load(const std::string& dir, const ReplayMark* upto = nullptr);
  /// After load(dir, &mark): deletes the chunk files of `dir` beyond `mark` and saves the steps
  /// added from now on after the mark (the mark's chunk file is rewritten with the steps it
  /// kept and the new ones), so that the directory never holds steps the mark does not cover.
  void resumeSaving(const std::string& dir, const ReplayMark& mark);

  /// Image size, action dimension and (if not null) ground-truth floats per step of the first
  /// valid chunk in `dir`; false if none. Chunks written before ground truth was kept have 0.
  static bool probe(const std::string& dir, int* image_size, int* action_dim, int* state_dim = nullptr);
  /// Chunk file name for chunk index k ("chunk_000000012.drsr").
  static std::string chunkName(std::uint64_t k);
  /// Parses a chunk file name; false if `name` is not one.
  static bool parseChunkName(const std::string& name, std::uint64_t* k);

 private:
  std::size_t slot(std::uint64_t g) const { return static_cast<std::size_t>(g % config_.capacity); }
  void check(std::uint64_t g) const;
  void appendStep(const std::uint8_t* frame, const float* action, bool is_first, bool is_last,
                  const float* state, std::uint32_t stream);
  /// The global index of the first step of window `u` (< windows(length)), streams in id order.
  std::uint64_t windowStart(std::uint64_t u, int length) const;
  /// The steps of g's stream from g on (g is held): its stream's index list and g's position.
  std::pair<const std::deque<std::uint64_t>*, std::size_t> streamPosition(std::uint64_t g) const;
  void writeChunk(std::uint64_t k, std::uint64_t start, std::uint64_t count) const;

  ReplayConfig config_;
  std::size_t frame_bytes_;
  std::uint64_t begin_ = 0, end_ = 0;
  static constexpr std::size_t kBlock = 1024;  ///< steps per frame block
  std::uint8_t* framePtr(std::size_t s) { return blocks_[s / kBlock].data() + (s % kBlock) * frame_bytes_; }
  const std::uint8_t* framePtr(std::size_t s) const {
    return blocks_[s / kBlock].data() + (s % kBlock) * frame_bytes_;
  }
  std::vector<std::vector<std::uint8_t>> blocks_;
  std::vector<float> actions_;
  std::vector<float> states_;        ///< state_dim floats per slot
  std::vector<std::uint8_t> flags_;  ///< bit 0 is_first, bit 1 is_last
  std::vector<std::uint32_t> stream_of_;  ///< stream id per slot
  /// Per stream ever added: the global indices of its steps held, ascending (empty once dropped).
  std::map<std::uint32_t, std::deque<std::uint64_t>> members_;
  std::string save_dir_;
  std::uint64_t next_chunk_ = 0;    ///< file index of the open chunk
  std::uint64_t chunk_origin_ = 0;  ///< global index where the open chunk starts
  std::uint64_t last_loaded_chunk_ = 0, last_loaded_steps_ = 0;  ///< the last chunk file load() read
};

}  // namespace drs::core
