#pragma once
/// @file Result files that stay valid whatever happens to the disk or the run: whole records
/// or nothing, checked writes whose errors name the file and the system's reason, an output
/// folder that one run at a time may write into, and no output that is one of the inputs.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pptrack {

/// @brief Creates `dir` and its parents; false + *error ("DIR: cannot create the folder (Not a
/// directory)") when a part of the path is a file or cannot be made.
bool MakeDirectories(const std::string& dir, std::string* error);

/// @brief Creates the folder the file `path` goes into (nothing for a bare file name).
bool MakeParentDirectories(const std::string& path, std::string* error);

/// @brief "PATH: cannot write (REASON)" with errno's text, or "stream error" without one.
std::string WriteError(const std::string& path, int errno_value);

/// @brief A text file written in whole records (a JSON line, a frame's CSV rows): each Write
/// goes to the file at once (a killed run keeps every record before it). A write that fails —
/// a full disk, an I/O error — is undone back to the end of the last whole record, so the file
/// stays valid; the error names the file and the system's reason, and every later Write fails
/// with it.
class RecordFile {
 public:
  RecordFile() = default;
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  ~RecordFile();
  /// @brief Creates (truncates) `path`; false + *error when it cannot.
  bool Open(const std::string& path, std::string* error);
  bool is_open() const { return fd_ >= 0; }
  /// @brief Appends one record; false + *error when it could not be written whole.
  bool Write(std::string_view record, std::string* error);
  /// @brief Closes the file, checking the close; false + *error when it failed now or before.
  bool Close(std::string* error);
  /// @brief True once a write failed: the file holds the records before it.
  bool failed() const { return !error_.empty(); }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_, error_;
  long long size_ = 0;  // bytes of whole records
};

/// @brief Writes a result file under a temporary name beside it (`NAME.partial.EXT`) with
/// `write(tmp, error)` and renames it, so a run killed while writing leaves the previous file or
/// none, never a truncated one. False + *error (naming the file) when writing or renaming fails;
/// the temporary file is then removed.
bool WriteAtomically(const std::string& path,
                     const std::function<bool(const std::string& tmp, std::string* error)>& write,
                     std::string* error);

/// @brief `text` as the whole of `path`, written atomically and checked; false + *error.
bool WriteTextFile(const std::string& path, const std::string& text, std::string* error);

/// @brief False + *error ("OUT is the input IN: refusing to overwrite it") when the output
/// `out` is an existing file that is one of `inputs` (the same inode), or would be read as one
/// of them: a `.pcd` file directly in an input folder.
bool NotAnInput(const std::string& out, const std::vector<std::string>& inputs, std::string* error);

/// @brief An output folder one run at a time writes into: a lock file `DIR/.pptrack.lock`
/// held (flock) for the lock's lifetime, with the holder's pid in it. The system releases it
/// when the process ends, however it ends.
class OutputLock {
 public:
  /// @brief nullptr + *error ("DIR: in use by another pptrack run (pid N)") when another
  /// process holds it, or when the folder cannot be made.
  static std::unique_ptr<OutputLock> Acquire(const std::string& dir, std::string* error);
  ~OutputLock();

 private:
  OutputLock() = default;
  int fd_ = -1;
};

}  // namespace pptrack
