#include "pipeline/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace pptrack {

bool MakeDirectories(const std::string& dir, std::string* error) {
  std::error_code ec;
  if (dir.empty() || fs::is_directory(dir, ec)) return true;
  fs::create_directories(dir, ec);
  if (!ec && fs::is_directory(dir, ec)) return true;
  // Name the part of the path that is in the way.
  fs::path p = fs::path(dir);
  std::string why = ec ? ec.message() : "not a directory";
  fs::path part;
  for (const auto& name : p) {
    part /= name;
    std::error_code e;
    if (fs::exists(part, e) && !fs::is_directory(part, e)) {
      why = part.string() + " is a file";
      break;
    }
  }
  *error = dir + ": cannot create the folder (" + why + ")";
  return false;
}

bool MakeParentDirectories(const std::string& path, std::string* error) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() || MakeDirectories(parent.string(), error);
}

std::string WriteError(const std::string& path, int errno_value) {
  return path + ": cannot write (" + (errno_value ? std::strerror(errno_value) : "stream error") +
         ")";
}

RecordFile::~RecordFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool RecordFile::Open(const std::string& path, std::string* error) {
  if (fd_ >= 0) ::close(fd_);
  path_ = path;
  error_.clear();
  size_ = 0;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    *error = path + ": cannot write (it is a folder)";
    fd_ = -1;
    return false;
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    *error = WriteError(path, errno);
    return false;
  }
  return true;
}

bool RecordFile::Write(std::string_view record, std::string* error) {
  if (fd_ < 0 && error_.empty()) error_ = path_ + ": cannot write (not open)";
  if (!error_.empty()) {
    *error = error_;
    return false;
  }
  std::size_t done = 0;
  while (done < record.size()) {
    const ssize_t n = ::write(fd_, record.data() + done, record.size() - done);
    if (n > 0) {
      done += std::size_t(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    error_ = WriteError(path_, n < 0 ? errno : ENOSPC);
    // Back to the last whole record: what is in the file stays valid.
    if (::ftruncate(fd_, size_) != 0 || ::lseek(fd_, size_, SEEK_SET) < 0)
      error_ += "; the file could not be cut back to its last whole record";
    *error = error_;
    return false;
  }
  size_ += static_cast<long long>(record.size());
  return true;
}

bool RecordFile::Close(std::string* error) {
  if (fd_ >= 0) {
    const int r = ::close(fd_);
    fd_ = -1;
    if (r != 0 && error_.empty()) error_ = WriteError(path_, errno);
  }
  if (error_.empty()) return true;
  *error = error_;
  return false;
}

bool WriteAtomically(const std::string& path_name,
                     const std::function<bool(const std::string& tmp, std::string* error)>& write,
                     std::string* error) {
  const fs::path path(path_name);
  const fs::path tmp =
      path.parent_path() / (path.stem().string() + ".partial" + path.extension().string());
  std::error_code ec;
  if (!write(tmp.string(), error)) {
    fs::remove(tmp, ec);
    return false;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    *error = path.string() + ": cannot rename from " + tmp.string() + " (" + ec.message() + ")";
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

bool WriteTextFile(const std::string& path, const std::string& text, std::string* error) {
  return WriteAtomically(
      path,
      [&](const std::string& tmp, std::string* e) {
        RecordFile f;
        return f.Open(tmp, e) && f.Write(text, e) && f.Close(e);
      },
      error);
}

bool NotAnInput(const std::string& out, const std::vector<std::string>& inputs,
                std::string* error) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    bool same = fs::exists(out, ec) && fs::exists(in, ec) && fs::equivalent(out, in, ec);
    if (!same && fs::is_directory(in, ec) && fs::path(out).extension() == ".pcd") {
      const fs::path parent = fs::path(out).has_parent_path() ? fs::path(out).parent_path() : ".";
      same = fs::exists(parent, ec) && fs::equivalent(parent, in, ec);
    }
    if (same) {
      *error = out + " is the input " + in + ": refusing to overwrite it";
      return false;
    }
  }
  return true;
}

std::unique_ptr<OutputLock> OutputLock::Acquire(const std::string& dir, std::string* error) {
  if (!MakeDirectories(dir, error)) return nullptr;
  std::unique_ptr<OutputLock> lock(new OutputLock);
  const std::string path = (fs::path(dir) / ".pptrack.lock").string();
  lock->fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock->fd_ < 0) {
    *error = WriteError(path, errno);
    return nullptr;
  }
  if (::flock(lock->fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock->fd_, pid, sizeof(pid) - 1, 0);
    std::string holder = n > 0 ? std::string(pid, std::size_t(n)) : std::string("unknown");
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    *error = dir + ": in use by another pptrack run (pid " + holder + ")";
    return nullptr;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock->fd_, 0) != 0 || ::pwrite(lock->fd_, pid.data(), pid.size(), 0) < 0) {
    *error = WriteError(path, errno);
    return nullptr;
  }
  return lock;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // the file stays: removing it would let two runs lock two files
}

}  // namespace pptrack
