// The MCAP records and the writer (writer.h). Field order and types follow the specification's
// record tables; every integer is little-endian.
#include "heed/mcap/writer.h"

#include <zlib.h>
#include <zstd.h>

#include <limits>
#include <stdexcept>

namespace heed::mcap {

namespace {

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

template <typename T>
void Put(std::string* out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out->push_back(static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFF));
  }
}

std::uint32_t Length32(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument(std::string("MCAP: ") + what + " longer than 4 GiB");
  }
  return static_cast<std::uint32_t>(n);
}

// String: uint32 byte length, then the bytes.
void PutString(std::string* out, std::string_view s) {
  Put<std::uint32_t>(out, Length32(s.size(), "string"));
  out->append(s);
}

void PutStringMap(std::string* out, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    PutString(&body, k);
    PutString(&body, v);
  }
  PutString(out, body);  // Map: uint32 byte length, then the entries
}

void PutU16U64Map(std::string* out, const std::map<std::uint16_t, std::uint64_t>& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    Put<std::uint16_t>(&body, k);
    Put<std::uint64_t>(&body, v);
  }
  PutString(out, body);
}

std::string Record(Op op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  r.push_back(static_cast<char>(op));
  Put<std::uint64_t>(&r, content.size());
  r.append(content);
  return r;
}

}  // namespace

std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc) {
  // zlib's crc32 takes uInt lengths: feed it in pieces.
  constexpr std::size_t kPiece = 1u << 30;
  for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
    const std::size_t n = std::min(kPiece, bytes.size() - at);
    crc = static_cast<std::uint32_t>(
        crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n)));
  }
  return crc;
}

namespace record {

std::string Header(std::string_view profile, std::string_view library) {
  std::string c;
  PutString(&c, profile);
  PutString(&c, library);
  return Record(kHeader, c);
}

std::string Footer(std::uint64_t summary_start, std::uint64_t summary_offset_start,
                   std::uint32_t summary_crc) {
  std::string c;
  Put<std::uint64_t>(&c, summary_start);
  Put<std::uint64_t>(&c, summary_offset_start);
  Put<std::uint32_t>(&c, summary_crc);
  return Record(kFooter, c);
}

std::string SchemaRecord(const Schema& s) {
  std::string c;
  Put<std::uint16_t>(&c, s.id);
  PutString(&c, s.name);
  PutString(&c, s.encoding);
  PutString(&c, s.data);  // uint32 length-prefixed bytes
  return Record(kSchema, c);
}

std::string ChannelRecord(const Channel& ch) {
  std::string c;
  Put<std::uint16_t>(&c, ch.id);
  Put<std::uint16_t>(&c, ch.schema_id);
  PutString(&c, ch.topic);
  PutString(&c, ch.message_encoding);
  PutStringMap(&c, ch.metadata);
  return Record(kChannel, c);
}

std::string MessageRecord(const Message& m) {
  std::string c;
  c.reserve(22 + m.data.size());
  Put<std::uint16_t>(&c, m.channel_id);
  Put<std::uint32_t>(&c, m.sequence);
  Put<std::uint64_t>(&c, m.log_time_ns);
  Put<std::uint64_t>(&c, m.publish_time_ns);
  c.append(m.data);  // the rest of the record
  return Record(kMessage, c);
}

std::string Chunk(std::uint64_t start_ns, std::uint64_t end_ns, std::uint64_t uncompressed_size,
                  std::uint32_t uncompressed_crc, std::string_view compression,
                  std::string_view records) {
  std::string c;
  c.reserve(48 + records.size());
  Put<std::uint64_t>(&c, start_ns);
  Put<std::uint64_t>(&c, end_ns);
  Put<std::uint64_t>(&c, uncompressed_size);
  Put<std::uint32_t>(&c, uncompressed_crc);
  PutString(&c, compression);
  Put<std::uint64_t>(&c, records.size());  // uint64 length-prefixed bytes
  c.append(records);
  return Record(kChunk, c);
}

std::string MessageIndex(std::uint16_t channel_id,
                         const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  std::string c;
  Put<std::uint16_t>(&c, channel_id);
  Put<std::uint32_t>(&c, Length32(entries.size() * 16, "message index"));
  for (const auto& [time, offset] : entries) {
    Put<std::uint64_t>(&c, time);
    Put<std::uint64_t>(&c, offset);
  }
  return Record(kMessageIndex, c);
}

std::string ChunkIndexRecord(const ChunkIndex& i) {
  std::string c;
  Put<std::uint64_t>(&c, i.message_start_time_ns);
  Put<std::uint64_t>(&c, i.message_end_time_ns);
  Put<std::uint64_t>(&c, i.chunk_start_offset);
  Put<std::uint64_t>(&c, i.chunk_length);
  PutU16U64Map(&c, i.message_index_offsets);
  Put<std::uint64_t>(&c, i.message_index_length);
  PutString(&c, i.compression);
  Put<std::uint64_t>(&c, i.compressed_size);
  Put<std::uint64_t>(&c, i.uncompressed_size);
  return Record(kChunkIndex, c);
}

std::string StatisticsRecord(const Statistics& s) {
  std::string c;
  Put<std::uint64_t>(&c, s.message_count);
  Put<std::uint16_t>(&c, s.schema_count);
  Put<std::uint32_t>(&c, s.channel_count);
  Put<std::uint32_t>(&c, s.attachment_count);
  Put<std::uint32_t>(&c, s.metadata_count);
  Put<std::uint32_t>(&c, s.chunk_count);
  Put<std::uint64_t>(&c, s.message_start_time_ns);
  Put<std::uint64_t>(&c, s.message_end_time_ns);
  PutU16U64Map(&c, s.channel_message_counts);
  return Record(kStatistics, c);
}

std::string Metadata(std::string_view name, const std::map<std::string, std::string>& metadata) {
  std::string c;
  PutString(&c, name);
  PutStringMap(&c, metadata);
  return Record(kMetadata, c);
}

std::string MetadataIndex(std::uint64_t offset, std::uint64_t length, std::string_view name) {
  std::string c;
  Put<std::uint64_t>(&c, offset);
  Put<std::uint64_t>(&c, length);
  PutString(&c, name);
  return Record(kMetadataIndex, c);
}

std::string SummaryOffset(std::uint8_t group_opcode, std::uint64_t group_start,
                          std::uint64_t group_length) {
  std::string c;
  Put<std::uint8_t>(&c, group_opcode);
  Put<std::uint64_t>(&c, group_start);
  Put<std::uint64_t>(&c, group_length);
  return Record(kSummaryOffset, c);
}

std::string DataEnd(std::uint32_t data_section_crc) {
  std::string c;
  Put<std::uint32_t>(&c, data_section_crc);
  return Record(kDataEnd, c);
}

}  // namespace record

Writer::~Writer() {
  if (!out_.is_open()) return;
  try {
    Close();
  } catch (...) {
    // A destructor must not throw; Close() called explicitly reports the error.
  }
}

void Writer::Open(const std::string& path, const WriterOptions& options) {
  if (out_.is_open()) throw std::logic_error("MCAP writer: Open called twice");
  if (options.zstd_level < 1 || options.zstd_level > 19) {
    throw std::invalid_argument("MCAP writer: zstd_level " + std::to_string(options.zstd_level) +
                                " outside 1..19");
  }
  if (options.chunk_size_bytes == 0) {
    throw std::invalid_argument("MCAP writer: chunk_size_bytes must be > 0");
  }
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot create the MCAP file");
  path_ = path;
  options_ = options;
  Emit(record::kMagic);
  Emit(record::Header(options.profile, options.library));
}

std::uint16_t Writer::AddSchema(std::string name, std::string encoding, std::string data) {
  if (schemas_.size() >= 0xFFFE) throw std::invalid_argument("MCAP writer: too many schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding),
           std::move(data)};
  chunk_records_ += record::SchemaRecord(s);  // in the data section, where channels find it
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, std::string topic,
                                 std::string message_encoding,
                                 std::map<std::string, std::string> metadata) {
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("MCAP writer: channel " + topic + " names unknown schema " +
                                std::to_string(schema_id));
  }
  if (channels_.size() >= 0xFFFF) throw std::invalid_argument("MCAP writer: too many channels");
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::move(topic),
            std::move(message_encoding), std::move(metadata)};
  chunk_records_ += record::ChannelRecord(c);
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void Writer::AddMetadata(std::string name, std::map<std::string, std::string> metadata) {
  metadata_.emplace_back(std::move(name), std::move(metadata));
}

void Writer::Write(std::uint16_t channel_id, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::string_view data) {
  if (!out_.is_open()) throw std::logic_error("MCAP writer: Write before Open");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("MCAP writer: unknown channel " + std::to_string(channel_id));
  }
  const std::uint32_t sequence = sequence_[channel_id]++;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_records_.size());
  chunk_records_ +=
      record::MessageRecord({channel_id, sequence, log_time_ns, publish_time_ns, data});
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  chunk_has_messages_ = true;

  if (stats_.message_count == 0 || log_time_ns < stats_.message_start_time_ns)
    stats_.message_start_time_ns = log_time_ns;
  if (stats_.message_count == 0 || log_time_ns > stats_.message_end_time_ns)
    stats_.message_end_time_ns = log_time_ns;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_records_.size() >= options_.chunk_size_bytes) FlushChunk();
}

std::string Writer::Compress(const std::string& plain) const {
  if (options_.compression == Compression::kNone) return plain;
  std::string packed(ZSTD_compressBound(plain.size()), '\0');
  const std::size_t n =
      ZSTD_compress(packed.data(), packed.size(), plain.data(), plain.size(), options_.zstd_level);
  if (ZSTD_isError(n)) {
    throw std::runtime_error(path_ + ": zstd compression failed: " + ZSTD_getErrorName(n));
  }
  packed.resize(n);
  return packed;
}

void Writer::FlushChunk() {
  if (chunk_records_.empty()) return;
  const std::string packed = Compress(chunk_records_);
  ChunkIndex index;
  index.message_start_time_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  index.message_end_time_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  index.compression = options_.compression == Compression::kZstd ? "zstd" : "";
  index.compressed_size = packed.size();
  index.uncompressed_size = chunk_records_.size();
  const std::string chunk =
      record::Chunk(index.message_start_time_ns, index.message_end_time_ns, chunk_records_.size(),
                    Crc32(chunk_records_), index.compression, packed);
  index.chunk_start_offset = offset_;
  index.chunk_length = chunk.size();
  Emit(chunk);
  // One message index per channel with messages in this chunk, right after it.
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = offset_;
    Emit(record::MessageIndex(channel, entries));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));

  chunk_records_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::Emit(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
  if (!data_ended_) data_crc_ = Crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

void Writer::Close() {
  if (!out_.is_open()) return;
  FlushChunk();
  // Metadata records end the data section.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_at;
  for (const auto& [name, map] : metadata_) {
    const std::string r = record::Metadata(name, map);
    metadata_at.emplace_back(offset_, r.size());
    Emit(r);
  }
  // The data end's CRC covers every byte before it (Emit kept it).
  const std::uint32_t data_crc = data_crc_;
  data_ended_ = true;
  Emit(record::DataEnd(data_crc));

  // Summary, grouped by opcode, each group's place kept for the summary offsets.
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.metadata_count = static_cast<std::uint32_t>(metadata_.size());
  stats_.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
  std::string summary;
  const std::uint64_t summary_start = offset_;
  std::vector<std::string> offsets;
  auto group = [&](std::uint8_t op, const std::string& records) {
    if (records.empty()) return;
    offsets.push_back(record::SummaryOffset(op, summary_start + summary.size(), records.size()));
    summary += records;
  };
  std::string g;
  for (const Schema& s : schemas_) g += record::SchemaRecord(s);
  group(kSchema, g);
  g.clear();
  for (const Channel& c : channels_) g += record::ChannelRecord(c);
  group(kChannel, g);
  g.clear();
  for (const ChunkIndex& i : chunk_indexes_) g += record::ChunkIndexRecord(i);
  group(kChunkIndex, g);
  g.clear();
  for (std::size_t i = 0; i < metadata_.size(); ++i)
    g += record::MetadataIndex(metadata_at[i].first, metadata_at[i].second, metadata_[i].first);
  group(kMetadataIndex, g);
  group(kStatistics, record::StatisticsRecord(stats_));

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const std::string& o : offsets) summary += o;
  // The footer's CRC covers the summary, the offsets and the footer up to its CRC field.
  std::string footer = record::Footer(summary_start, summary_offset_start, 0);
  footer.resize(footer.size() - 4);
  const std::uint32_t summary_crc = Crc32(footer, Crc32(summary));
  Emit(summary);
  Emit(record::Footer(summary_start, summary_offset_start, summary_crc));
  Emit(record::kMagic);
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": cannot close the MCAP file");
}

}  // namespace heed::mcap
