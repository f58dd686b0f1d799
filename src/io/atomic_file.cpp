#include "dgpos/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>

namespace dgpos::io {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".partial") {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    failed_ = true;
    error_ = Error{path_, 0, "", std::string("cannot create: ") + std::strerror(errno)};
  } else {
    static thread_local char buf[1 << 16];
    std::setvbuf(f_, buf, _IOFBF, sizeof buf);
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    if (f_) std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::Write(const void* data, size_t n) {
  if (!f_ || failed_) return;
  if (std::fwrite(data, 1, n, f_) != n) {
    failed_ = true;
    error_ = Error{path_, 0, "", std::string("write failed: ") + std::strerror(errno)};
  }
}

Result<bool> AtomicFile::Commit() {
  if (!f_) return error_;
  if (std::fflush(f_) != 0 && !failed_) {
    failed_ = true;
    error_ = Error{path_, 0, "", std::string("write failed: ") + std::strerror(errno)};
  }
  std::fclose(f_);
  f_ = nullptr;
  committed_ = true;
  if (failed_) {
    std::remove(tmp_.c_str());
    return error_;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    return Error{path_, 0, "", std::string("cannot rename: ") + std::strerror(errno)};
  }
  return true;
}

Result<bool> WriteFileAtomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  if (!f.ok()) return f.error();
  f.Write(content);
  return f.Commit();
}

}  // namespace dgpos::io
