#pragma once
// A small MCAP writer (https://mcap.dev/spec, major version 0), written by hand: no Debian
// package ships one. It writes an indexed file the way the reference writers do:
//
//   Magic Header
//   Chunk (uncompressed: Schema and Channel records before their first Message, Messages)
//   MessageIndex per channel of the chunk ... (more chunks, Attachments, Metadata)
//   DataEnd (CRC-32 of every byte before it, as @mcap/core's writer computes it)
//   Summary: Schema*, Channel*, Statistics, ChunkIndex*, AttachmentIndex*, MetadataIndex*
//   SummaryOffset per group
//   Footer (summary CRC-32) Magic
//
// All integers little-endian; strings and maps uint32-length-prefixed. Every CRC field is
// filled (chunk records, attachments, data section, summary). Offline code: allocates freely.

#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "export/crc32.h"

namespace hilrig::exporter {

/// Where the file's bytes go.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  /// @throws std::runtime_error when the bytes cannot be written.
  virtual void Write(std::span<const std::uint8_t> bytes) = 0;
};

/// A file opened for writing ("wb"). Errors name the path.
class FileSink : public ByteSink {
 public:
  /// @throws std::runtime_error "PATH: cannot open for writing: <strerror>".
  explicit FileSink(std::string path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void Write(std::span<const std::uint8_t> bytes) override;
  /// Flushes and closes; @throws on a write error (a full disk shows here).
  void Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Keeps the bytes (tests).
class MemorySink : public ByteSink {
 public:
  void Write(std::span<const std::uint8_t> bytes) override;
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

namespace mcap {
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
}  // namespace mcap

struct McapWriterOptions {
  std::string profile;             ///< Header.profile ("" = no well-known profile)
  std::string library = "hilrig";  ///< Header.library
  /// A chunk is closed once its records reach this many bytes (the reference writers use
  /// 768 KiB .. 1 MiB; readers load one chunk at a time).
  std::size_t chunk_size = 1024 * 1024;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class McapWriter {
 public:
  /// Writes the magic and the Header to `sink` (which must outlive the writer).
  McapWriter(ByteSink& sink, McapWriterOptions options = {});
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema (written before the first message of a channel that uses it).
  /// @return its id, 1, 2, ...
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Registers a channel; `schema_id` 0 means none. @return its id, 1, 2, ...
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});

  /// Times in nanoseconds.
  void WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, std::span<const std::uint8_t> data);
  void WriteAttachment(const std::string& name, const std::string& media_type,
                       std::uint64_t log_time, std::uint64_t create_time,
                       std::span<const std::uint8_t> data);
  void WriteMetadata(const std::string& name, const std::map<std::string, std::string>& entries);

  /// Writes the last chunk, DataEnd, the summary, the footer and the closing magic.
  /// Nothing may be written after.
  void Finish();

  const McapStatistics& statistics() const { return stats_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, records_size;
  };
  struct AttachmentIndex {
    std::uint64_t offset, length, log_time, create_time, data_size;
    std::string name, media_type;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };

  static std::vector<std::uint8_t> SchemaRecord(const Schema& s);
  static std::vector<std::uint8_t> ChannelRecord(const Channel& c);
  // Writes a record to the file (not the chunk); returns its offset.
  std::uint64_t Emit(const std::vector<std::uint8_t>& record);
  void CloseChunk();
  void CheckOpen() const;

  ByteSink& sink_;
  McapWriterOptions options_;
  std::uint64_t offset_ = 0;
  Crc32 data_crc_;     // every byte before DataEnd
  Crc32 summary_crc_;  // from the summary's start through Footer.summary_offset_start
  bool in_summary_ = false;
  bool finished_ = false;

  std::vector<Schema> schemas_;                         // id - 1
  std::vector<Channel> channels_;                       // id - 1
  std::vector<bool> schema_written_, channel_written_;  // already in the data section

  // The open chunk: its records, message times, and per channel (log_time, offset in records).
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;

  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  McapStatistics stats_;
};

}  // namespace hilrig::exporter
