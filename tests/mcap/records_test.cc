// MCAP record encodings against bytes worked out by hand from the specification's tables, and
// the writer's file layout (magic, header, chunks, summary, footer) read back byte by byte.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/mcap/writer.h"

namespace heed::mcap {
namespace records_test {

std::string Bytes(std::initializer_list<int> b) {
  std::string s;
  for (int x : b) s.push_back(static_cast<char>(x));
  return s;
}

std::string Hex(const std::string& s) {
  std::ostringstream o;
  for (unsigned char c : s) {
    char buf[4];
    std::snprintf(buf, sizeof buf, "%02x ", c);
    o << buf;
  }
  return o.str();
}

#define EXPECT_BYTES(actual, expected) EXPECT_EQ(Hex(actual), Hex(expected))

TEST(McapRecords, Magic) {
  EXPECT_BYTES(std::string(record::kMagic), Bytes({0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'}));
}

TEST(McapRecords, Header) {
  // op 0x01, length 11 (u64), profile "" (u32 0), library "abc" (u32 3 + bytes).
  EXPECT_BYTES(record::Header("", "abc"),
               Bytes({0x01, 11, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 'a', 'b', 'c'}));
}

TEST(McapRecords, Schema) {
  Schema s{0x0102, "n", "e", "{}"};
  EXPECT_BYTES(record::SchemaRecord(s),
               Bytes({0x03, 18,   0, 0, 0,   0, 0, 0, 0,  // op, length 2+5+5+6
                      0x02, 0x01,                         // id, little-endian
                      1,    0,    0, 0, 'n', 1, 0, 0, 0, 'e', 2, 0, 0, 0, '{', '}'}));
}

TEST(McapRecords, ChannelWithMetadata) {
  Channel c{3, 1, "/t", "json", {{"k", "v"}}};
  EXPECT_BYTES(record::ChannelRecord(c),
               Bytes({0x04, 32,  0,   0,   0,   0,   0, 0, 0,  // 2+2+6+8+(4+10)
                      3,    0,   1,   0,                       // id, schema id
                      2,    0,   0,   0,   '/', 't', 4, 0, 0, 0,
                      'j',  's', 'o', 'n', 10,  0,   0, 0,  // map byte length
                      1,    0,   0,   0,   'k', 1,   0, 0, 0, 'v'}));
}

TEST(McapRecords, Message) {
  Message m{2, 7, 0x0102030405060708ull, 9, "xy"};
  EXPECT_BYTES(record::MessageRecord(m), Bytes({0x05, 24, 0, 0, 0, 0, 0, 0, 0, 2, 0, 7,
                                                0,    0,  0, 8, 7, 6, 5, 4, 3, 2, 1,  // log time
                                                9,    0,  0, 0, 0, 0, 0, 0,  // publish time
                                                'x',  'y'}));
}

TEST(McapRecords, ChunkAndMessageIndex) {
  EXPECT_BYTES(
      record::Chunk(1, 2, 3, 0xAABBCCDD, "", "abc"),
      Bytes({0x06, 43, 0, 0, 0, 0, 0, 0, 0,  // 8+8+8+4+4+8+3
             1,    0,  0, 0, 0, 0, 0, 0, 2,    0,    0,    0,    0, 0, 0, 0,
             3,    0,  0, 0, 0, 0, 0, 0, 0xDD, 0xCC, 0xBB, 0xAA, 0, 0, 0, 0,  // crc, compression ""
             3,    0,  0, 0, 0, 0, 0, 0, 'a',  'b',  'c'}));
  EXPECT_BYTES(record::MessageIndex(5, {{10, 20}}),
               Bytes({0x07, 22, 0, 0, 0, 0, 0, 0,  0, 5, 0, 16, 0, 0, 0, 10,
                      0,    0,  0, 0, 0, 0, 0, 20, 0, 0, 0, 0,  0, 0, 0}));
}

TEST(McapRecords, ChunkIndex) {
  ChunkIndex i;
  i.message_start_time_ns = 1;
  i.message_end_time_ns = 2;
  i.chunk_start_offset = 3;
  i.chunk_length = 4;
  i.message_index_offsets = {{1, 5}};
  i.message_index_length = 6;
  i.compression = "zstd";
  i.compressed_size = 7;
  i.uncompressed_size = 8;
  std::string want = Bytes({0x08, 78, 0, 0, 0, 0, 0, 0, 0});  // 32 + 4+10 + 8 + 8 + 16
  for (int v : {1, 2, 3, 4}) want += Bytes({v, 0, 0, 0, 0, 0, 0, 0});
  want += Bytes({10, 0, 0, 0, 1, 0, 5, 0, 0, 0, 0, 0, 0, 0});
  want += Bytes({6, 0, 0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 'z', 's', 't', 'd'});
  want += Bytes({7, 0, 0, 0, 0, 0, 0, 0, 8, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_BYTES(record::ChunkIndexRecord(i), want);
}

TEST(McapRecords, StatisticsSummaryOffsetDataEndFooter) {
  Statistics s;
  s.message_count = 1;
  s.schema_count = 2;
  s.channel_count = 3;
  s.metadata_count = 4;
  s.chunk_count = 5;
  s.message_start_time_ns = 6;
  s.message_end_time_ns = 7;
  s.channel_message_counts = {{3, 1}};
  std::string want = Bytes({0x0B, 56, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 2,
                            0,    3,  0, 0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 5, 0, 0, 0});
  want += Bytes({6, 0, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0});
  want += Bytes({10, 0, 0, 0, 3, 0, 1, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_BYTES(record::StatisticsRecord(s), want);
  EXPECT_BYTES(record::SummaryOffset(0x03, 0x10, 0x20),
               Bytes({0x0E, 17, 0, 0, 0, 0,    0, 0, 0, 0x03, 0x10, 0, 0,
                      0,    0,  0, 0, 0, 0x20, 0, 0, 0, 0,    0,    0, 0}));
  EXPECT_BYTES(record::DataEnd(0x01020304), Bytes({0x0F, 4, 0, 0, 0, 0, 0, 0, 0, 4, 3, 2, 1}));
  EXPECT_BYTES(record::Footer(1, 2, 3), Bytes({0x02, 20, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,
                                               0,    0,  2, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0}));
}

TEST(McapRecords, MetadataAndItsIndex) {
  EXPECT_BYTES(record::Metadata("m", {{"a", "b"}}),
               Bytes({0x0C, 19, 0, 0, 0, 0, 0, 0, 0,   1, 0, 0, 0, 'm',
                      10,   0,  0, 0, 1, 0, 0, 0, 'a', 1, 0, 0, 0, 'b'}));
  EXPECT_BYTES(record::MetadataIndex(9, 8, "m"),
               Bytes({0x0D, 21, 0, 0, 0, 0, 0, 0, 0, 9, 0, 0, 0, 0, 0,
                      0,    0,  8, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 'm'}));
}

TEST(McapRecords, Crc32IsZlibs) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(Crc32("6789", Crc32("12345")), 0xCBF43926u);
  EXPECT_EQ(Crc32(""), 0u);
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::uint64_t U64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

std::filesystem::path TempFile(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "heed_mcap_records_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

void WriteSmallFile(const std::filesystem::path& path, Compression compression) {
  WriterOptions o;
  o.compression = compression;
  o.chunk_size_bytes = 64;  // several chunks
  Writer w;
  w.Open(path.string(), o);
  const auto s = w.AddSchema("S", "jsonschema", "{}");
  const auto a = w.AddChannel(s, "/a", "json");
  const auto b = w.AddChannel(s, "/b", "json", {{"k", "v"}});
  for (int i = 0; i < 10; ++i) {
    w.Write(a, 1000u * i, 1000u * i, "{\"i\":" + std::to_string(i) + "}");
    if (i % 3 == 0) w.Write(b, 1000u * i + 1, 1000u * i + 1, "{}");
  }
  w.AddMetadata("heed", {{"source", "test"}});
  w.Close();
  EXPECT_EQ(w.statistics().message_count, 14u);
  EXPECT_GT(w.statistics().chunk_count, 2u);
}

// The layout a reader relies on: both magics, the footer's offsets pointing at a summary whose
// CRC matches, and a data end whose CRC covers everything before it.
TEST(McapWriter, FileLayoutAndCrcs) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const auto path = TempFile(c == Compression::kNone ? "plain.mcap" : "zstd.mcap");
    WriteSmallFile(path, c);
    const std::string f = ReadFile(path);
    ASSERT_GT(f.size(), 8u + 37u);
    EXPECT_EQ(f.substr(0, 8), std::string(record::kMagic));
    EXPECT_EQ(f.substr(f.size() - 8), std::string(record::kMagic));
    const std::size_t footer = f.size() - 8 - 29;
    ASSERT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
    const std::uint64_t summary_start = U64(f, footer + 9);
    const std::uint64_t summary_offset_start = U64(f, footer + 17);
    ASSERT_LT(summary_start, summary_offset_start);
    ASSERT_LT(summary_offset_start, footer);
    std::uint32_t crc = 0;
    for (int i = 0; i < 4; ++i)
      crc |= static_cast<std::uint32_t>(static_cast<unsigned char>(f[footer + 25 + i])) << (8 * i);
    EXPECT_EQ(crc, Crc32(std::string_view(f).substr(summary_start, footer + 25 - summary_start)));
    // The data end is the record right before the summary.
    const std::size_t data_end = summary_start - 13;
    ASSERT_EQ(static_cast<unsigned char>(f[data_end]), 0x0F);
    std::uint32_t data_crc = 0;
    for (int i = 0; i < 4; ++i)
      data_crc |= static_cast<std::uint32_t>(static_cast<unsigned char>(f[data_end + 9 + i]))
                  << (8 * i);
    EXPECT_EQ(data_crc, Crc32(std::string_view(f).substr(0, data_end)));
    // Summary offsets: groups of schemas, channels, chunk indexes, metadata index, statistics.
    std::string groups;
    for (std::size_t at = summary_offset_start; at < footer; at += 9 + 17) {
      ASSERT_EQ(static_cast<unsigned char>(f[at]), 0x0E);
      groups.push_back(f[at + 9]);
      const std::uint64_t start = U64(f, at + 10);
      EXPECT_EQ(f[start], f[at + 9]) << "a group starts with a record of its opcode";
    }
    EXPECT_BYTES(groups, Bytes({0x03, 0x04, 0x08, 0x0D, 0x0B}));
  }
}

TEST(McapWriter, SameCallsSameBytes) {
  const auto a = TempFile("same_a.mcap"), b = TempFile("same_b.mcap");
  WriteSmallFile(a, Compression::kZstd);
  WriteSmallFile(b, Compression::kZstd);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
}

TEST(McapWriter, RejectsUnknownChannelAndUnwritablePath) {
  Writer w;
  EXPECT_THAT([&] { w.Open("/nonexistent_dir/x.mcap"); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("/nonexistent_dir/x.mcap: cannot create")));
  Writer ok;
  ok.Open(TempFile("bad_channel.mcap").string());
  EXPECT_THAT([&] { ok.Write(4, 0, 0, "{}"); }, testing::ThrowsMessage<std::invalid_argument>(
                                                    testing::HasSubstr("unknown channel 4")));
  EXPECT_THAT(
      [&] { ok.AddChannel(2, "/x", "json"); },
      testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("unknown schema 2")));
}

}  // namespace records_test
}  // namespace heed::mcap
