#include "swan/io/output.hpp"

#include <fcntl.h>     // AT_FDCWD, open
#include <stdio.h>     // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc)
#include <sys/file.h>  // flock
#include <sys/stat.h>  // mkdir
#include <unistd.h>    // close

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>
#include <utility>

#include "io/params_text_internal.hpp"

namespace fs = std::filesystem;

namespace swan {
namespace {

std::string Quoted(const fs::path& p) {
  std::string out(1, '\'');
  out += p.string();
  out += '\'';
  return out;
}

std::string ErrnoText(int err) { return std::strerror(err); }

/// Creates a fresh directory kTempPrefix + 6 random characters in `parent`, mode 0777 less the
/// umask; returns its path or throws IoError.
fs::path MakeTempDir(const fs::path& parent, const char* what) {
  static constexpr std::string_view kChars = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device seed;
  std::mt19937 gen(seed());
  std::uniform_int_distribution<std::size_t> pick(0, kChars.size() - 1);
  int err = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name(OutputDir::kTempPrefix);
    for (int k = 0; k < 6; ++k) name += kChars[pick(gen)];
    const fs::path path = parent / name;
    if (::mkdir(path.c_str(), 0777) == 0) return path;
    err = errno;
    if (err != EEXIST) break;
  }
  throw IoError("cannot create " + std::string(what) + " in " + Quoted(parent) + ": " + ErrnoText(err));
}

/// Opens `dir` and takes its exclusive lock; -1 when it cannot be opened, or when `wait` is false
/// and another process holds the lock.
int LockDir(const fs::path& dir, bool wait) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return -1;
  if (::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Removes every temporary sibling in `parent` left by a run that died: it holds the marker (so
/// SWAN made it and its owner got as far as locking it) and its lock is free (so no process holds
/// it). A failure to list or remove is ignored: cleaning up debris is a courtesy.
void RemoveAbandonedTemps(const fs::path& parent) {
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(OutputDir::kTempPrefix, 0) != 0 || !it->is_directory(ec) || it->is_symlink(ec)) continue;
    const int fd = LockDir(it->path(), false);
    if (fd < 0) continue;
    std::error_code ignored;
    if (fs::exists(it->path() / std::string(OutputDir::kMarkerFile), ignored)) fs::remove_all(it->path(), ignored);
    ::close(fd);
  }
}

/// Throws IoError unless `dir` is absent, an empty directory or an earlier SWAN output.
void CheckReplaceable(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw IoError("cannot inspect output directory " + Quoted(dir) + ": " + ec.message());
  }
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st)) {
    throw IoError("output path " + Quoted(dir) + " is a symbolic link; give the real directory");
  }
  if (!fs::is_directory(st)) {
    throw IoError("output path " + Quoted(dir) + " exists and is not a directory; refusing to replace it");
  }
  const bool marked = fs::exists(dir / std::string(OutputDir::kMarkerFile), ec);
  const bool empty = !marked && fs::is_empty(dir, ec);
  if (!marked && !empty) {
    throw IoError("output directory " + Quoted(dir) + " exists and is not a SWAN output (no " +
                  std::string(OutputDir::kMarkerFile) + " marker); refusing to replace it");
  }
}

}  // namespace

// ---- OutputDir -------------------------------------------------------------------------------

OutputDir::OutputDir(fs::path dir) {
  if (dir.empty()) throw IoError("output directory path is empty");
  std::error_code ec;
  fs::path abs = fs::absolute(dir, ec);
  if (ec) throw IoError("cannot resolve output directory " + Quoted(dir) + ": " + ec.message());
  abs = abs.lexically_normal();
  if (!abs.has_filename()) abs = abs.parent_path();  // "out/" → "out"
  if (abs == abs.root_path() || !abs.has_filename()) {
    throw IoError("cannot use " + Quoted(dir) + " as an output directory");
  }
  dir_ = abs;
  CheckReplaceable(dir_);

  try {
    // Missing parents one by one, outermost first, so that exactly these are removed on failure.
    const fs::path parent = dir_.parent_path();
    std::vector<fs::path> missing;
    for (fs::path p = parent; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
      missing.push_back(p);
      if (p == p.root_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0777) == 0) {
        made_parents_.push_back(*it);
      } else if (errno != EEXIST) {
        const int err = errno;
        throw IoError("cannot create the parent directory " + Quoted(*it) + ": " + ErrnoText(err));
      }
    }
    if (!fs::is_directory(parent, ec)) {
      throw IoError("cannot create the parent directory " + Quoted(parent) + ": " +
                    std::make_error_code(std::errc::not_a_directory).message());
    }
    RemoveAbandonedTemps(parent);
    temp_ = MakeTempDir(parent, "a temporary output directory");
    lock_fd_ = LockDir(temp_, true);
    if (lock_fd_ < 0) {
      const int err = errno;
      throw IoError("cannot lock the temporary output directory " + Quoted(temp_) + ": " + ErrnoText(err));
    }
    std::ofstream marker(temp_ / std::string(kMarkerFile));
    marker << "This directory was written by swan; it is replaced whole by the next run.\n";
    marker.close();
    if (!marker) throw IoError("cannot write into the temporary output directory " + Quoted(temp_));
  } catch (...) {
    Abandon();
    throw;
  }
}

OutputDir::~OutputDir() {
  if (!committed_) Abandon();
}

void OutputDir::Abandon() noexcept {
  std::error_code ec;
  if (!temp_.empty()) fs::remove_all(temp_, ec);  // nothing sensible to do about a failure here
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  // Innermost first; a parent that something else has filled meanwhile stays.
  for (auto it = made_parents_.rbegin(); it != made_parents_.rend(); ++it) fs::remove(*it, ec);
  made_parents_.clear();
}

fs::path OutputDir::PathOf(std::string_view file_name) const {
  return (committed_ ? dir_ : temp_) / fs::path(file_name);
}

void OutputDir::Commit() {
  if (committed_) return;
  std::error_code ec;
  // Another run may create or replace DIR at any moment: a rename that never overwrites while DIR
  // is absent, the exchange when it exists, and around again when the other run's move got in
  // between our check and our rename.
  for (int attempt = 0;; ++attempt) {
    CheckReplaceable(dir_);  // the world may have changed during the run
    if (renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_NOREPLACE) == 0) break;
    int err = errno;
    if (err == EEXIST) {
      if (renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) == 0) {
        // Atomic swap: DIR has the new content, temp_ the old, which goes below.
        committed_ = true;
        fs::remove_all(temp_, ec);
        break;
      }
      err = errno;
      if (err == ENOENT && attempt < 100) continue;  // DIR vanished in between: try again
    }
    if (err != EINVAL && err != ENOSYS && err != ENOTSUP) {
      throw IoError("cannot move the output into " + Quoted(dir_) + ": " + ErrnoText(err));
    }
    CommitWithoutRenameat2();
    break;
  }
  committed_ = true;
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
}

void OutputDir::CommitWithoutRenameat2() {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir_, ec))) {
    fs::rename(temp_, dir_, ec);
    if (ec) throw IoError("cannot move the output into " + Quoted(dir_) + ": " + ec.message());
    return;
  }
  // Old aside, new in (rolled back on failure), old removed.
  const fs::path parent = dir_.parent_path();
  const fs::path old = MakeTempDir(parent, "a directory for the previous output");
  fs::rename(dir_, old, ec);  // replaces the empty placeholder
  if (ec) {
    std::error_code ignored;
    fs::remove(old, ignored);
    throw IoError("cannot move the previous output " + Quoted(dir_) + " aside: " + ec.message());
  }
  fs::rename(temp_, dir_, ec);
  if (ec) {
    std::error_code ignored;
    fs::rename(old, dir_, ignored);
    throw IoError("cannot move the output into " + Quoted(dir_) + ": " + ec.message());
  }
  fs::remove_all(old, ec);
}

// ---- CsvWriter -------------------------------------------------------------------------------

namespace {
constexpr std::size_t kCsvBufferBytes = std::size_t{1} << 16;
}

CsvWriter::CsvWriter(const fs::path& path, std::vector<std::string> header) : path_(path), header_(std::move(header)) {
  if (header_.empty()) throw std::invalid_argument("CsvWriter: the header has no columns");
  for (const auto& name : header_) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument("CsvWriter: bad column name '" + name + "'");
    }
  }
  // Room for the longest possible row, so a row never needs a second buffer.
  const std::size_t row_max = header_.size() * (static_cast<std::size_t>(kMaxShortestChars) + 1) + 1;
  buffer_.resize(std::max(kCsvBufferBytes, 2 * row_max));

  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) {
    const int err = errno;
    throw IoError("cannot create " + Quoted(path_) + ": " + ErrnoText(err));
  }
  std::setvbuf(file_, nullptr, _IONBF, 0);  // our buffer is the only one; errors show at once
  std::string line;
  for (std::size_t k = 0; k < header_.size(); ++k) {
    if (k > 0) line += ',';
    line += header_[k];
  }
  line += '\n';
  if (line.size() <= buffer_.size()) {  // normally: buffered like the rows
    std::copy(line.begin(), line.end(), buffer_.begin());
    used_ = line.size();
  } else if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) {
    Fail("cannot write");
  }
}

CsvWriter::~CsvWriter() {
  if (file_ == nullptr) return;
  try {
    Close();
  } catch (const IoError&) {
    // Swallowed by contract; Close() reports it to callers who ask.
  }
}

void CsvWriter::WriteRow(std::span<const double> values) {
  if (values.size() != header_.size()) {
    throw std::invalid_argument("CsvWriter::WriteRow: " + std::to_string(values.size()) + " values for " +
                                std::to_string(header_.size()) + " columns");
  }
  if (file_ == nullptr) throw IoError("cannot write " + Quoted(path_) + ": the CSV writer is closed");
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      throw std::invalid_argument("CsvWriter::WriteRow: column '" + header_[k] + "' is not finite (" +
                                  std::string(std::isnan(values[k]) ? "nan" : "inf") + "); no output holds one");
    }
  }
  const std::size_t row_max = header_.size() * (static_cast<std::size_t>(kMaxShortestChars) + 1) + 1;
  if (buffer_.size() - used_ < row_max) Flush();
  char* p = buffer_.data() + used_;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k > 0) *p++ = ',';
    p = FormatShortestTo(p, values[k]);
  }
  *p++ = '\n';
  used_ = static_cast<std::size_t>(p - buffer_.data());
  ++rows_;
}

void CsvWriter::Flush() {
  if (used_ == 0) return;
  const std::size_t written = std::fwrite(buffer_.data(), 1, used_, file_);
  if (written != used_) Fail("cannot write");
  used_ = 0;
}

void CsvWriter::Close() {
  if (file_ == nullptr) return;
  Flush();
  if (std::fflush(file_) != 0) Fail("cannot write");
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) {
    const int err = errno;
    throw IoError("cannot close " + Quoted(path_) + ": " + ErrnoText(err));
  }
}

void CsvWriter::Fail(const char* what) {
  const int err = errno;
  std::FILE* f = std::exchange(file_, nullptr);
  if (f != nullptr) std::fclose(f);
  used_ = 0;
  throw IoError(std::string(what) + " " + Quoted(path_) + ": " + ErrnoText(err));
}

}  // namespace swan
