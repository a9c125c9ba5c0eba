#pragma once
// Deliverables and project files are written under a unique temporary name in their own folder
// and renamed over the final name only once complete and on disk: a reader never sees a
// half-written file, and a failed write (disk full, cancelled run, crash) leaves none behind.
#include <cstdio>
#include <memory>
#include <string>

#include "common/error.h"

namespace umf {

class AtomicFile {
 public:
  /// Creates the temporary (O_EXCL, beside `path`). An existing file's permissions are kept.
  static Expected<std::unique_ptr<AtomicFile>> create(const std::string& path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary unless commit() succeeded.
  ~AtomicFile();

  /// The buffered stream on the temporary file.
  std::FILE* stream() const { return stream_; }
  const std::string& path() const { return path_; }
  const std::string& temporaryPath() const { return temporary_; }

  /// Flushes, fsyncs and closes the temporary (each checked), renames it to the final name and
  /// fsyncs the folder. On failure the temporary is removed and the old file left as it was.
  Expected<void> commit();

 private:
  AtomicFile() = default;
  std::string path_, temporary_;
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through an AtomicFile.
Expected<void> writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace umf
