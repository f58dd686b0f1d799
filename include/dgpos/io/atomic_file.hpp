#pragma once
/// @file
/// Output that is never passed off as complete when it is not: data goes to "PATH.partial"
/// and is renamed to PATH only by Commit(). A writer destroyed without Commit() removes the
/// temporary file, so a failed run leaves no file under the final name.
#include <cstdio>
#include <string>

#include "dgpos/core/error.hpp"

namespace dgpos::io {

class AtomicFile {
 public:
  /// Opens PATH.partial for writing (binary). Check ok() / error().
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool ok() const { return f_ != nullptr && !failed_; }
  const Error& error() const { return error_; }
  std::FILE* file() { return f_; }
  void Write(const void* data, size_t n);
  void Write(const std::string& s) { Write(s.data(), s.size()); }
  /// Flush, close and rename to the final path. Returns an error when any write failed.
  Result<bool> Commit();

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
  bool committed_ = false;
  Error error_;
};

/// Whole string to PATH atomically.
Result<bool> WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace dgpos::io
