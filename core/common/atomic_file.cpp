#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace umf {
namespace {

std::string folderOf(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string reason() {
  return std::strerror(errno);
}

}  // namespace

Expected<std::unique_ptr<AtomicFile>> AtomicFile::create(const std::string& path) {
  std::unique_ptr<AtomicFile> file(new AtomicFile);
  file->path_ = path;
  const std::string name = std::filesystem::path(path).filename().string();
  std::string pattern = folderOf(path) + "/." + name + ".tmp-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = ::mkstemp(buffer.data());  // O_CREAT | O_EXCL, mode 0600
  if (fd < 0) return fail(ErrorCode::WriteFailed, "cannot create a file here: " + reason(), path);
  file->temporary_ = buffer.data();
  struct stat existing {};
  const mode_t mode = ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0644;
  ::fchmod(fd, mode);  // mkstemp made it 0600
  file->stream_ = ::fdopen(fd, "wb");
  if (!file->stream_) {
    ::close(fd);
    return fail(ErrorCode::WriteFailed, "cannot open a stream: " + reason(), path);
  }
  return file;
}

AtomicFile::~AtomicFile() {
  if (stream_) std::fclose(stream_);
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

Expected<void> AtomicFile::commit() {
  if (!stream_) return fail(ErrorCode::WriteFailed, "already closed", path_);
  std::FILE* stream = stream_;
  stream_ = nullptr;
  const bool written = std::fflush(stream) == 0 && !std::ferror(stream);
  const std::string write_error = written ? "" : reason();
  const bool synced = written && ::fsync(::fileno(stream)) == 0;
  const bool closed = std::fclose(stream) == 0;
  if (!written) return fail(ErrorCode::WriteFailed, "write failed (" + write_error + ")", path_);
  if (!synced || !closed)
    return fail(ErrorCode::WriteFailed, "cannot flush to disk: " + reason(), path_);
  if (::rename(temporary_.c_str(), path_.c_str()) != 0)
    return fail(ErrorCode::WriteFailed, "cannot rename into place: " + reason(), path_);
  committed_ = true;
  // Make the rename itself durable.
  const int folder = ::open(folderOf(path_).c_str(), O_RDONLY | O_DIRECTORY);
  if (folder < 0) return fail(ErrorCode::WriteFailed, "cannot open the folder to sync", path_);
  const bool folder_synced = ::fsync(folder) == 0;
  const bool folder_closed = ::close(folder) == 0;
  if (!folder_synced || !folder_closed)
    return fail(ErrorCode::WriteFailed, "cannot sync the folder: " + reason(), path_);
  return {};
}

Expected<void> writeFileAtomically(const std::string& path, const std::string& bytes) {
  auto file = AtomicFile::create(path);
  if (!file) return tl::unexpected(file.error());
  if (!bytes.empty() &&
      std::fwrite(bytes.data(), 1, bytes.size(), (*file)->stream()) != bytes.size())
    return fail(ErrorCode::WriteFailed, "write failed (" + reason() + ")", path);
  return (*file)->commit();
}

}  // namespace umf
