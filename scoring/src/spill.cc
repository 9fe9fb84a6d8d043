#include "heed/scoring/spill.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace heed::scoring {

SpillFile::SpillFile(std::string path, std::string what)
    : path_(std::move(path)), what_(std::move(what)) {}

SpillFile::~SpillFile() { Remove(); }

void SpillFile::Fail(const char* verb) const {
  throw std::runtime_error(path_ + ": " + verb + " (" + what_ + ")");
}

std::iostream& SpillFile::io() {
  return path_.empty() ? static_cast<std::iostream&>(memory_) : file_;
}

void SpillFile::Write(const void* data, std::size_t bytes) {
  if (bytes == 0) return;
  if (!path_.empty() && !file_.is_open()) {
    file_.open(path_, std::ios::binary | std::ios::in | std::ios::out | std::ios::trunc);
    if (!file_) Fail("cannot write");
  }
  if (reading_) {
    io().clear();
    io().seekp(0, std::ios::end);
    reading_ = false;
  }
  io().write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!io()) Fail("cannot write");
  bytes_ += bytes;
}

void SpillFile::Rewind() {
  if (bytes_ == 0) return;
  io().flush();
  if (!io()) Fail("cannot write");
  io().clear();
  io().seekg(0);
  if (!io()) Fail("cannot read back");
  reading_ = true;
}

void SpillFile::Read(void* data, std::size_t bytes) {
  if (bytes == 0) return;
  if (!reading_) Fail("cannot read back");
  io().read(static_cast<char*>(data), static_cast<std::streamsize>(bytes));
  if (!io()) Fail("cannot read back");
}

void SpillFile::Remove() {
  if (path_.empty() || !file_.is_open()) return;  // never created: nothing of ours to remove
  file_.close();
  RemoveSpillFile(path_);
  bytes_ = 0;
}

void RemoveSpillFile(const std::string& path) {
  // Only a regular file: a spill's path that names a device (/dev/full in a test) or anything
  // else that was there before is written to, never deleted.
  std::error_code ignored;
  if (std::filesystem::is_regular_file(std::filesystem::symlink_status(path, ignored)))
    std::filesystem::remove(path, ignored);
}

namespace {

// A key that orders as the doubles do (NaN excluded): positive doubles order as their bits;
// negative ones in reverse, below every positive one.
std::uint64_t OrderKeyOf(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & (std::uint64_t{1} << 63)) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
}

double ValueOfOrderKey(std::uint64_t key) {
  const std::uint64_t bits =
      (key & (std::uint64_t{1} << 63)) != 0 ? key & ~(std::uint64_t{1} << 63) : ~key;
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

ValueSpill::ValueSpill() = default;

ValueSpill::ValueSpill(std::string path, std::string what) {
  if (!path.empty()) file_ = std::make_unique<SpillFile>(std::move(path), std::move(what));
}

ValueSpill::~ValueSpill() = default;
ValueSpill::ValueSpill(ValueSpill&&) noexcept = default;
ValueSpill& ValueSpill::operator=(ValueSpill&&) noexcept = default;

void ValueSpill::Add(double value) {
  if (std::isnan(value)) throw std::invalid_argument("ValueSpill: NaN");
  if (file_ != nullptr) {
    file_->Write(&value, sizeof value);
  } else {
    memory_.push_back(value);
  }
  ++n_;
  if (!max_ || value > *max_) max_ = value;
}

double ValueSpill::KthSmallest(std::size_t k) const {
  if (k >= n_) throw std::out_of_range("ValueSpill: no value of rank " + std::to_string(k));
  if (file_ == nullptr) {
    std::vector<double> v = memory_;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  // Four passes of 16 bits: each counts the values whose key starts with the prefix chosen so
  // far, by their next 16 bits, and keeps the bucket that holds rank k.
  std::vector<std::uint64_t> count(std::size_t{1} << 16);
  std::uint64_t prefix = 0;
  std::uint64_t rank = k;
  constexpr std::size_t kChunk = 4096;
  std::vector<double> chunk(kChunk);
  for (int pass = 0; pass < 4; ++pass) {
    std::fill(count.begin(), count.end(), 0);
    const int shift = 48 - 16 * pass;
    file_->Rewind();
    for (std::size_t done = 0; done < n_;) {
      const std::size_t m = std::min(kChunk, n_ - done);
      file_->Read(chunk.data(), m * sizeof(double));
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint64_t key = OrderKeyOf(chunk[i]);
        if (pass > 0 && (key >> (shift + 16)) != prefix) continue;
        ++count[(key >> shift) & 0xffff];
      }
      done += m;
    }
    std::size_t bucket = 0;
    while (rank >= count[bucket]) rank -= count[bucket++];
    prefix = (prefix << 16) | bucket;
  }
  return ValueOfOrderKey(prefix);
}

std::optional<double> ValueSpill::Median() const {
  if (n_ == 0) return std::nullopt;
  if (n_ % 2 == 1) return KthSmallest(n_ / 2);
  return 0.5 * (KthSmallest(n_ / 2 - 1) + KthSmallest(n_ / 2));
}

double ValueSpill::UpperMedian() const { return n_ == 0 ? 0.0 : KthSmallest(n_ / 2); }

}  // namespace heed::scoring
