#include "cairn/core/output_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "cairn/core/error.h"

namespace cairn {

OutputFile::OutputFile(std::string path)
    : path_(std::move(path)), temp_(path_ + ".tmp-" + std::to_string(::getpid())) {
  std::error_code ec;
  throwInputErrorUnless(!std::filesystem::is_directory(path_, ec),
                        path_ + ": is a directory, not a file to write");
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  throwInputErrorUnless(out_.good(), path_ + ": cannot open for writing");
}

OutputFile::~OutputFile() {
  if (committed_) return;
  out_.close();
  std::remove(temp_.c_str());
}

void OutputFile::commit() {
  out_.flush();
  const bool written = out_.good();
  out_.close();
  throwInputErrorUnless(written && !out_.fail(), path_ + ": write failed");
  throwInputErrorUnless(std::rename(temp_.c_str(), path_.c_str()) == 0,
                        path_ + ": cannot replace the file");
  committed_ = true;
}

}  // namespace cairn
