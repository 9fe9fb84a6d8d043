#pragma once
// An MCAP writer (https://mcap.dev/spec, major version 0), written from the public specification:
// the file is
//
//   Magic Header
//   [Chunk (Schema | Channel | Message records, zstd-compressed) MessageIndex...]...
//   [Metadata]... DataEnd
//   Summary: Schema... Channel... ChunkIndex... MetadataIndex... Statistics
//   SummaryOffset (one per group) Footer Magic
//
// so a viewer finds every channel, schema, chunk and message count from the end of the file and
// seeks to any time without reading the data before it. Every message goes into a chunk; a chunk
// is closed when its records pass WriterOptions::chunk_size_bytes. Output is deterministic: the
// same calls give the same bytes (no clock is read; maps are ordered by id).

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace heed::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  std::string profile;           ///< the Header's profile ("" : none of the well-known ones)
  std::string library = "heed";  ///< the Header's library string
  Compression compression = Compression::kZstd;
  int zstd_level = 3;                         ///< 1..19
  std::uint64_t chunk_size_bytes = 4u << 20;  ///< uncompressed records per chunk (about)
};

struct Schema {
  std::uint16_t id = 0;  ///< never 0
  std::string name;      ///< e.g. "foxglove.CompressedImage"
  std::string encoding;  ///< e.g. "jsonschema"
  std::string data;      ///< the schema text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< e.g. "json"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string_view data;
};

/// What a Chunk Index record holds (offsets from the start of the file).
struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// The record encodings, each a whole record: opcode, uint64 content length, content (all
/// little-endian). Public so tests can check them against known bytes.
namespace record {
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
std::string Header(std::string_view profile, std::string_view library);
std::string Footer(std::uint64_t summary_start, std::uint64_t summary_offset_start,
                   std::uint32_t summary_crc);
std::string SchemaRecord(const Schema& schema);
std::string ChannelRecord(const Channel& channel);
std::string MessageRecord(const Message& message);
/// `records` already compressed as `compression` says; `uncompressed_*` of the plain records.
std::string Chunk(std::uint64_t start_ns, std::uint64_t end_ns, std::uint64_t uncompressed_size,
                  std::uint32_t uncompressed_crc, std::string_view compression,
                  std::string_view records);
/// (log_time, offset into the chunk's uncompressed records) per message, in write order.
std::string MessageIndex(std::uint16_t channel_id,
                         const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
std::string ChunkIndexRecord(const ChunkIndex& index);
std::string StatisticsRecord(const Statistics& statistics);
std::string Metadata(std::string_view name, const std::map<std::string, std::string>& metadata);
std::string MetadataIndex(std::uint64_t offset, std::uint64_t length, std::string_view name);
std::string SummaryOffset(std::uint8_t group_opcode, std::uint64_t group_start,
                          std::uint64_t group_length);
std::string DataEnd(std::uint32_t data_section_crc);
}  // namespace record

/// CRC-32 (ISO-HDLC, zlib's) as MCAP uses it, continued from `crc`.
std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc = 0);

/// Writes one MCAP file. Not copyable; Close() (or the destructor) finishes the file.
class Writer final {
 public:
  Writer() = default;
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates `path` and writes the magic and the header. Throws std::runtime_error naming the
  /// file when it cannot be written, std::invalid_argument for bad options.
  void Open(const std::string& path, const WriterOptions& options = {});
  bool is_open() const { return out_.is_open(); }

  /// Registers a schema; returns its id (1, 2, ...).
  std::uint16_t AddSchema(std::string name, std::string encoding, std::string data);
  /// Registers a channel on a schema added before (0: no schema); returns its id (1, 2, ...).
  std::uint16_t AddChannel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                           std::map<std::string, std::string> metadata = {});
  /// A Metadata record (written with the data section's end, indexed in the summary).
  void AddMetadata(std::string name, std::map<std::string, std::string> metadata);

  /// Appends a message; its sequence number is the channel's count so far. Throws
  /// std::invalid_argument for an unknown channel.
  void Write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);

  /// Writes the last chunk, the data end, the summary, the summary offsets and the footer.
  void Close();

  const Statistics& statistics() const { return stats_; }

 private:
  void Emit(std::string_view bytes);  // to the file, counted and CRC'd
  void FlushChunk();
  std::string Compress(const std::string& plain) const;

  std::ofstream out_;
  std::string path_;
  WriterOptions options_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;  // of every byte before the data end
  bool data_ended_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata_;
  // The open chunk.
  std::string chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  Statistics stats_;
};

}  // namespace heed::mcap
