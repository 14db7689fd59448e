// The MCAP writer's bytes, read back by the independent reader in mcap_check.h: magic at both
// ends, record lengths, CRCs (chunks, attachments, data section, summary), indexes, statistics
// and summary offsets; and a few fields checked at their byte offsets.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "export/crc32.h"
#include "export/mcap_writer.h"
#include "mcap_check.h"

namespace hilrig::exporter {
namespace {

using ::testing::IsEmpty;
using testing::McapFile;
using testing::ReadMcap;

std::span<const std::uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::uint64_t Le64(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}

TEST(Crc32, MatchesTheCheckValue) {
  EXPECT_EQ(ComputeCrc32(Bytes("123456789")), 0xCBF43926u);
  EXPECT_EQ(ComputeCrc32(Bytes("")), 0u);
  Crc32 split;
  split.Update(Bytes("1234"));
  split.Update(Bytes("56789"));
  EXPECT_EQ(split.value(), 0xCBF43926u);
  EXPECT_EQ(testing::BitwiseCrc32(reinterpret_cast<const std::uint8_t*>("123456789"), 9),
            0xCBF43926u);
}

TEST(McapWriter, AnEmptyFileIsValid) {
  MemorySink sink;
  McapWriter dut(sink);
  dut.Finish();
  const McapFile f = ReadMcap(sink.bytes());
  EXPECT_THAT(f.problems, IsEmpty());
  EXPECT_EQ(f.profile, "");
  EXPECT_EQ(f.library, "hilrig");
  EXPECT_TRUE(f.has_statistics);
  EXPECT_EQ(f.statistics.message_count, 0u);
  EXPECT_EQ(f.chunks, 0u);
  EXPECT_EQ(dut.bytes_written(), sink.bytes().size());
}

TEST(McapWriter, HeaderBytesAreAsSpecified) {
  MemorySink sink;
  McapWriter dut(sink, {.profile = "", .library = "hilrig", .chunk_size = 1024});
  dut.Finish();
  const std::vector<std::uint8_t>& b = sink.bytes();
  const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(b.size(), 8u + 9u + 4u + 4u + 6u);
  EXPECT_EQ(std::memcmp(b.data(), magic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, magic, 8), 0);
  EXPECT_EQ(b[8], 0x01);                     // Header opcode
  EXPECT_EQ(Le64(b, 9), 4u + 0u + 4u + 6u);  // content: "" and "hilrig", uint32-prefixed
  EXPECT_EQ(std::string(b.begin() + 25, b.begin() + 31), "hilrig");
  // The footer: opcode 0x02, length 20, then summary_start, summary_offset_start, crc.
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  EXPECT_EQ(Le64(b, footer + 1), 20u);
  EXPECT_GT(Le64(b, footer + 9), 0u);
  EXPECT_GT(Le64(b, footer + 17), Le64(b, footer + 9));
}

McapFile WriteSample(std::size_t chunk_size, std::vector<std::uint8_t>* bytes = nullptr) {
  MemorySink sink;
  McapWriter dut(sink, {.profile = "", .library = "hilrig", .chunk_size = chunk_size});
  const std::uint16_t s1 = dut.AddSchema("hilrig.a_t", "jsonschema", R"({"type":"object"})");
  const std::uint16_t s2 = dut.AddSchema("hilrig.b_t", "jsonschema", R"({"type":"object"})");
  const std::uint16_t c1 = dut.AddChannel(s1, "A", "json", {{"lcm_type", "hilrig.a_t"}});
  const std::uint16_t c2 = dut.AddChannel(s2, "B", "json");
  const std::uint16_t c3 = dut.AddChannel(s1, "A2", "json");
  EXPECT_EQ(s1, 1);
  EXPECT_EQ(c1, 1);
  dut.WriteAttachment("rig.toml", "application/toml", 5, 0, Bytes("[rig]\nname = \"x\"\n"));
  dut.WriteMetadata("hilrig.log_meta", {{"host", "h"}, {"mode", "fast"}});
  for (int i = 0; i < 100; ++i) {
    const std::string data = "{\"i\":" + std::to_string(i) + "}";
    const std::uint16_t ch = i % 3 == 0 ? c1 : i % 3 == 1 ? c2 : c3;
    // Times not quite in order, as a log of several publishers can be.
    const std::uint64_t t = 1000000000ull + static_cast<std::uint64_t>(i) * 1000 - (i % 4) * 1500;
    dut.WriteMessage(ch, static_cast<std::uint32_t>(i), t, t, Bytes(data));
  }
  dut.WriteAttachment("empty.txt", "text/plain", 6, 7, {});
  dut.Finish();
  if (bytes != nullptr) *bytes = sink.bytes();
  return ReadMcap(sink.bytes());
}

TEST(McapWriter, ASmallFileInOneChunkIsValid) {
  const McapFile f = WriteSample(1 << 20);
  EXPECT_THAT(f.problems, IsEmpty());
  EXPECT_EQ(f.chunks, 1u);
  EXPECT_EQ(f.messages.size(), 100u);
  ASSERT_EQ(f.schemas.size(), 2u);
  EXPECT_EQ(f.schemas[0].name, "hilrig.a_t");
  EXPECT_EQ(f.schemas[0].encoding, "jsonschema");
  EXPECT_EQ(f.schemas[0].data, R"({"type":"object"})");
  ASSERT_EQ(f.channels.size(), 3u);
  EXPECT_EQ(f.channels[0].topic, "A");
  EXPECT_EQ(f.channels[0].message_encoding, "json");
  EXPECT_EQ(f.channels[0].metadata.at("lcm_type"), "hilrig.a_t");
  EXPECT_EQ(f.messages[5].data, "{\"i\":5}");
  EXPECT_EQ(f.messages[5].sequence, 5u);
  EXPECT_EQ(f.messages[5].log_time, f.messages[5].publish_time);
  ASSERT_EQ(f.attachments.size(), 2u);
  EXPECT_EQ(f.attachments[0].name, "rig.toml");
  EXPECT_EQ(f.attachments[0].media_type, "application/toml");
  EXPECT_EQ(f.attachments[0].data, "[rig]\nname = \"x\"\n");
  EXPECT_EQ(f.attachments[1].create_time, 7u);
  ASSERT_EQ(f.metadata.size(), 1u);
  EXPECT_EQ(f.metadata[0].first, "hilrig.log_meta");
  EXPECT_EQ(f.metadata[0].second.at("mode"), "fast");
  EXPECT_EQ(f.statistics.message_count, 100u);
  EXPECT_EQ(f.statistics.channel_message_counts.at(1), 34u);
  EXPECT_EQ(f.summary_offsets, 6u);  // Schema, Channel, Statistics, ChunkIndex, both indexes
}

TEST(McapWriter, ManySmallChunksAreValid) {
  const McapFile f = WriteSample(256);
  EXPECT_THAT(f.problems, IsEmpty());
  EXPECT_GT(f.chunks, 5u);
  EXPECT_EQ(f.messages.size(), 100u);
  EXPECT_EQ(f.statistics.chunk_count, f.chunks);
  const auto per_topic = f.MessagesPerTopic();
  EXPECT_EQ(per_topic.at("A"), 34u);
  EXPECT_EQ(per_topic.at("B"), 33u);
  EXPECT_EQ(per_topic.at("A2"), 33u);
}

TEST(McapWriter, TheReaderNoticesACorruptByte) {
  std::vector<std::uint8_t> bytes;
  ASSERT_THAT(WriteSample(256, &bytes).problems, IsEmpty());
  // A message byte inside the first chunk: the chunk CRC and the data section CRC break.
  const std::string needle = "{\"i\":0}";
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  *(it + 5) = '9';
  const McapFile f = ReadMcap(bytes);
  EXPECT_THAT(f.problems, ::testing::Contains(::testing::HasSubstr("chunk CRC wrong")));
  EXPECT_THAT(f.problems, ::testing::Contains(::testing::HasSubstr("DataEnd CRC")));
}

TEST(McapWriter, RefusesUnknownIds) {
  MemorySink sink;
  McapWriter dut(sink);
  EXPECT_THROW(dut.AddChannel(3, "x", "json"), std::invalid_argument);
  EXPECT_THROW(dut.WriteMessage(1, 0, 0, 0, {}), std::invalid_argument);
  dut.Finish();
  EXPECT_THROW(dut.Finish(), std::logic_error);
}

TEST(FileSink, NamesTheFileItCannotOpen) {
  try {
    FileSink dut("/nonexistent-dir/out.mcap");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("/nonexistent-dir/out.mcap: cannot open for "
                                                "writing: No such file or directory"));
  }
}

}  // namespace
}  // namespace hilrig::exporter
