#pragma once
/// Output files of a run: an atomic output directory and a streaming CSV writer.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace swan {

/// A file-system failure while writing outputs (permission, disk full, path in the way). what()
/// names the path and the operating-system reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output directory that appears all at once. Files are written into a temporary sibling
/// `.swan-tmp-XXXXXX` (same parent, so the final rename is atomic; a short name, so any legal DIR
/// name works); Commit() puts it in place of DIR. Without Commit() (error, exception) the
/// destructor removes the temporary directory and every parent directory this object created, so
/// a failed or refused run leaves nothing behind.
///
/// The temporary directory is locked (flock) for the object's lifetime. The kernel drops the lock
/// when the process dies, even by SIGKILL, so the next OutputDir in the same parent removes every
/// `.swan-tmp-*` sibling that holds the marker and whose lock it can take: those are provably
/// abandoned. A live run's temporary directory is never touched.
///
/// An existing DIR is replaced whole when it is an earlier SWAN output (it holds the marker file
/// kMarkerFile) or an empty directory; anything else (a file, a symlink, a directory with other
/// content) is refused with IoError before any work is done. Missing parent directories are
/// created. Directories are created with mode 0777 and files with 0666, both less the umask.
class OutputDir {
 public:
  /// Name of the marker file written into every SWAN output directory.
  static constexpr std::string_view kMarkerFile = ".swan-output";
  /// Name prefix of the temporary siblings.
  static constexpr std::string_view kTempPrefix = ".swan-tmp-";

  /// Checks DIR, removes abandoned temporary siblings and creates the temporary directory.
  /// Throws IoError (after removing whatever it created).
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write `file_name` now (inside the temporary directory until Commit()).
  std::filesystem::path PathOf(std::string_view file_name) const;
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return dir_; }
  bool committed() const { return committed_; }

  /// Moves the temporary directory into place: renamed in when DIR is absent (never over a DIR
  /// that another run put there meanwhile), atomically exchanged with an existing DIR when the
  /// file system supports it (renameat2 RENAME_EXCHANGE), otherwise old DIR renamed aside, new
  /// one renamed in (rolled back on failure), old one removed. Two runs committing into one DIR at
  /// once both succeed, the later one's output wins whole. Throws IoError; after a failure the
  /// previous DIR is still intact.
  void Commit();

 private:
  void Abandon() noexcept;
  void CommitWithoutRenameat2();

  std::filesystem::path dir_;
  std::filesystem::path temp_;
  std::vector<std::filesystem::path> made_parents_;  ///< created here, outermost first
  int lock_fd_{-1};
  bool committed_{false};
};

/// Streams rows of numbers to a CSV file with a fixed header. Numbers are written with
/// std::to_chars (shortest text that reads back to the same double) into a fixed buffer, so
/// writing a row does not allocate. A non-finite value is refused: no output holds nan or inf.
class CsvWriter {
 public:
  /// Creates (truncates) `path` and writes the header line. Column names must be non-empty and
  /// free of ',', '"' and line breaks (std::invalid_argument). Throws IoError when the file cannot
  /// be created.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> header);
  /// Closes the file; errors are swallowed here, so call Close() to see them.
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one row. Preconditions: values.size() == columns() and every value is finite
  /// (std::invalid_argument; nothing of the row is written).
  /// Throws IoError when the operating system refuses the data (disk full, I/O error).
  void WriteRow(std::span<const double> values);
  /// Flushes and closes; throws IoError when the data could not be written. Idempotent.
  void Close();

  std::size_t columns() const { return header_.size(); }
  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  void Flush();
  void Fail(const char* what);

  std::filesystem::path path_;
  std::vector<std::string> header_;
  std::FILE* file_{nullptr};
  std::vector<char> buffer_;  ///< fixed capacity, allocated once
  std::size_t used_{0};
  std::size_t rows_{0};
};

}  // namespace swan
