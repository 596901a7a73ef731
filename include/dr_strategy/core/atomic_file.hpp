#pragma once
// Crash-safe file writes: readers see the old file or the whole new one, never a part.
#include <cstddef>
#include <string>

namespace drs::core {

/// Writes `size` bytes to `path` via `path.tmp`, fsync and rename (then fsyncs the directory).
/// Throws DataError naming the file on failure (the old file, if any, is left untouched).
void atomicWriteFile(const std::string& path, const void* data, std::size_t size);
/// atomicWriteFile for a string.
inline void atomicWriteText(const std::string& path, const std::string& text) {
  atomicWriteFile(path, text.data(), text.size());
}

}  // namespace drs::core
