#pragma once
/// @file
/// An output file that appears only when it was written completely: the bytes go to a temporary
/// file next to the target ("<path>.tmp-<pid>") that commit() renames onto `path`. A failed or
/// abandoned write (an exception before commit()) removes the temporary file and leaves an
/// existing `path` as it was.

#include <fstream>
#include <string>

namespace cairn {

class OutputFile {
 public:
  /// Opens the temporary file. @throws InputError naming `path` when it cannot be created (a
  /// missing directory, no permission) or `path` is a directory.
  explicit OutputFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The stream to write (binary mode).
  std::ofstream& stream() { return out_; }
  /// Flushes, closes and renames the temporary file onto the target.
  /// @throws InputError naming the target when a write or the rename failed.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace cairn
