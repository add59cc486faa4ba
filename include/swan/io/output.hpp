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
/// `DIR.tmp-XXXXXX` (same parent, so the final rename is atomic); Commit() puts it in place of
/// DIR. Without Commit() (error, exception) the destructor removes the temporary directory, so a
/// failed or refused run leaves nothing behind.
///
/// An existing DIR is replaced whole when it is an earlier SWAN output (it holds the marker file
/// kMarkerFile) or an empty directory; anything else (a file, a symlink, a directory with other
/// content) is refused with IoError before any work is done. Missing parent directories are
/// created.
class OutputDir {
 public:
  /// Name of the marker file written into every SWAN output directory.
  static constexpr std::string_view kMarkerFile = ".swan-output";

  /// Checks DIR and creates the temporary directory. Throws IoError.
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write `file_name` now (inside the temporary directory until Commit()).
  std::filesystem::path PathOf(std::string_view file_name) const;
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return dir_; }
  bool committed() const { return committed_; }

  /// Moves the temporary directory into place: atomically exchanged with an existing DIR when the
  /// file system supports it (renameat2 RENAME_EXCHANGE), otherwise old DIR renamed aside, new one
  /// renamed in (rolled back on failure), old one removed. Throws IoError; after a failure the
  /// previous DIR is still intact.
  void Commit();

 private:
  std::filesystem::path dir_;
  std::filesystem::path temp_;
  bool committed_{false};
};

/// Streams rows of numbers to a CSV file with a fixed header. Numbers are written with
/// std::to_chars (shortest text that reads back to the same double; "nan", "inf" for non-finite
/// values) into a fixed buffer, so writing a row does not allocate.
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

  /// Appends one row. Precondition: values.size() == columns() (std::invalid_argument).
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
