#pragma once
// Spill files: what a run would otherwise keep per frame until its end (the report's samples,
// the following's lags), written to a file in the run's folder as it arrives and read back from
// the start when the figures are made, so memory stays flat in run length. The file is created
// on the first write and removed when its owner goes; an empty path keeps the bytes in memory
// (tests, tools without a run folder).

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace heed::scoring {

/// Removes the spill file at `path` if it is a regular file; anything else found there (a device
/// such as /dev/full, a folder) is left as it is. Errors are ignored: a spill left behind is
/// harmless, a deleted device node is not.
void RemoveSpillFile(const std::string& path);

/// Bytes appended, then read back from the start any number of times (appending may resume
/// after a read). Failures throw std::runtime_error "PATH: cannot write (WHAT)" or "PATH:
/// cannot read back (WHAT)".
class SpillFile {
 public:
  /// `what` names the content in errors ("the report's samples").
  SpillFile(std::string path, std::string what);
  ~SpillFile();  ///< removes the file (RemoveSpillFile)
  SpillFile(const SpillFile&) = delete;
  SpillFile& operator=(const SpillFile&) = delete;

  void Write(const void* data, std::size_t bytes);
  /// Flushes what was written and positions reading at the first byte.
  void Rewind();
  void Read(void* data, std::size_t bytes);
  const std::string& path() const { return path_; }
  std::uint64_t bytes() const { return bytes_; }
  /// Removes the file now (nothing can be read after).
  void Remove();

 private:
  [[noreturn]] void Fail(const char* verb) const;
  std::iostream& io();
  std::string path_, what_;
  std::fstream file_;
  std::stringstream memory_;
  bool reading_ = false;
  std::uint64_t bytes_ = 0;
};

/// Values whose exact order statistics are wanted without holding them (a lag or a timing per
/// frame): spilled as they arrive; the k-th smallest is selected from the file by radix passes
/// (the value's IEEE bits mapped to a key that orders as the doubles do, then a histogram over
/// the key's top 16 bits, the next 16 within the chosen bucket, ...: four passes, memory
/// constant). With an empty path the values are held in memory and selected there (the same
/// results).
class ValueSpill {
 public:
  ValueSpill();  ///< in memory
  explicit ValueSpill(std::string path, std::string what = "values");
  ~ValueSpill();
  ValueSpill(ValueSpill&&) noexcept;
  ValueSpill& operator=(ValueSpill&&) noexcept;

  /// Throws std::invalid_argument for NaN (it has no place in the order).
  void Add(double value);
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  std::optional<double> Max() const { return max_; }
  /// The k-th smallest (from 0); throws std::out_of_range when k >= size().
  double KthSmallest(std::size_t k) const;
  /// The median: the middle value, the mean of the two middle values for an even count.
  std::optional<double> Median() const;
  /// The value at size() / 2 in sorted order (policy.h's UpperMedian); 0 for none.
  double UpperMedian() const;
  /// Values held in memory (0 when spilled to a file): what a run keeps of them.
  std::size_t retained() const { return memory_.size(); }
  /// The values in the order added, when held in memory (empty when spilled).
  const std::vector<double>& values() const { return memory_; }

 private:
  std::unique_ptr<SpillFile> file_;  ///< null: in memory
  std::vector<double> memory_;
  std::size_t n_ = 0;
  std::optional<double> max_;
};

}  // namespace heed::scoring
