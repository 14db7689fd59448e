#include "export/mcap_writer.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <tuple>

namespace hilrig::exporter {
namespace {

// One record: opcode, uint64 content length (filled in by Finish), content.
class RecordBuilder {
 public:
  explicit RecordBuilder(std::uint8_t opcode) : bytes_(9, 0) { bytes_[0] = opcode; }

  RecordBuilder& U8(std::uint8_t v) {
    bytes_.push_back(v);
    return *this;
  }
  RecordBuilder& U16(std::uint16_t v) { return Le(v, 2); }
  RecordBuilder& U32(std::uint32_t v) { return Le(v, 4); }
  RecordBuilder& U64(std::uint64_t v) { return Le(v, 8); }
  RecordBuilder& Raw(std::span<const std::uint8_t> b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }
  RecordBuilder& Str(std::string_view s) {
    U32(Length32(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    return *this;
  }
  RecordBuilder& Bytes32(std::span<const std::uint8_t> b) {
    U32(Length32(b.size()));
    return Raw(b);
  }
  RecordBuilder& Bytes64(std::span<const std::uint8_t> b) {
    U64(b.size());
    return Raw(b);
  }
  RecordBuilder& StringMap(const std::map<std::string, std::string>& m) {
    std::size_t length = 0;
    for (const auto& [k, v] : m) length += 8 + k.size() + v.size();
    U32(Length32(length));
    for (const auto& [k, v] : m) Str(k).Str(v);
    return *this;
  }
  RecordBuilder& IdMap(const std::map<std::uint16_t, std::uint64_t>& m) {
    U32(Length32(m.size() * 10));
    for (const auto& [k, v] : m) U16(k).U64(v);
    return *this;
  }

  // The bytes of the content written so far (after the 9-byte prefix).
  std::span<const std::uint8_t> content() const {
    return std::span<const std::uint8_t>(bytes_).subspan(9);
  }

  std::vector<std::uint8_t> Finish() {
    const std::uint64_t length = bytes_.size() - 9;
    for (int i = 0; i < 8; ++i) bytes_[1 + i] = static_cast<std::uint8_t>(length >> (8 * i));
    return std::move(bytes_);
  }

 private:
  static std::uint32_t Length32(std::size_t n) {
    if (n > 0xFFFFFFFFu) throw std::length_error("MCAP: a string or map exceeds 4 GiB");
    return static_cast<std::uint32_t>(n);
  }
  RecordBuilder& Le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }

  std::vector<std::uint8_t> bytes_;
};

std::span<const std::uint8_t> AsBytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

// ---------------------------------------------------------------------------------------------

FileSink::FileSink(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error(path_ + ": cannot open for writing: " + std::strerror(errno));
  }
}

FileSink::~FileSink() {
  if (file_ != nullptr) std::fclose(file_);
}

void FileSink::Write(std::span<const std::uint8_t> bytes) {
  if (file_ == nullptr) throw std::logic_error(path_ + ": write after close");
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  }
}

void FileSink::Close() {
  if (file_ == nullptr) return;
  std::FILE* f = file_;
  file_ = nullptr;
  const bool flushed = std::fflush(f) == 0;
  const int flush_errno = errno;
  if (std::fclose(f) != 0 || !flushed) {
    throw std::runtime_error(path_ +
                             ": write failed: " + std::strerror(flushed ? errno : flush_errno));
  }
}

void MemorySink::Write(std::span<const std::uint8_t> bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
}

// ---------------------------------------------------------------------------------------------

McapWriter::McapWriter(ByteSink& sink, McapWriterOptions options)
    : sink_(sink), options_(std::move(options)) {
  Emit(std::vector<std::uint8_t>(std::begin(mcap::kMagic), std::end(mcap::kMagic)));
  Emit(RecordBuilder(mcap::kHeader).Str(options_.profile).Str(options_.library).Finish());
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  CheckOpen();
  if (schemas_.size() >= 0xFFFF) throw std::length_error("MCAP: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, data});
  schema_written_.push_back(false);
  ++stats_.schema_count;
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  CheckOpen();
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("MCAP: channel " + topic + ": unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() >= 0xFFFF) throw std::length_error("MCAP: more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  channel_written_.push_back(false);
  ++stats_.channel_count;
  return id;
}

std::vector<std::uint8_t> McapWriter::SchemaRecord(const Schema& s) {
  return RecordBuilder(mcap::kSchema)
      .U16(s.id)
      .Str(s.name)
      .Str(s.encoding)
      .Bytes32(AsBytes(s.data))
      .Finish();
}

std::vector<std::uint8_t> McapWriter::ChannelRecord(const Channel& c) {
  return RecordBuilder(mcap::kChannel)
      .U16(c.id)
      .U16(c.schema_id)
      .Str(c.topic)
      .Str(c.message_encoding)
      .StringMap(c.metadata)
      .Finish();
}

void McapWriter::WriteMessage(std::uint16_t channel_id, std::uint32_t sequence,
                              std::uint64_t log_time, std::uint64_t publish_time,
                              std::span<const std::uint8_t> data) {
  CheckOpen();
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("MCAP: message on unknown channel id " +
                                std::to_string(channel_id));
  }
  const Channel& c = channels_[channel_id - 1];
  // Schema and Channel go into the chunk before the channel's first message, so a reader that
  // streams the file (or one chunk) can decode it.
  if (!channel_written_[channel_id - 1]) {
    if (c.schema_id != 0 && !schema_written_[c.schema_id - 1]) {
      const std::vector<std::uint8_t> r = SchemaRecord(schemas_[c.schema_id - 1]);
      chunk_.insert(chunk_.end(), r.begin(), r.end());
      schema_written_[c.schema_id - 1] = true;
    }
    const std::vector<std::uint8_t> r = ChannelRecord(c);
    chunk_.insert(chunk_.end(), r.begin(), r.end());
    channel_written_[channel_id - 1] = true;
  }
  const std::uint64_t offset = chunk_.size();
  const std::vector<std::uint8_t> r = RecordBuilder(mcap::kMessage)
                                          .U16(channel_id)
                                          .U32(sequence)
                                          .U64(log_time)
                                          .U64(publish_time)
                                          .Raw(data)
                                          .Finish();
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  chunk_messages_[channel_id].emplace_back(log_time, offset);
  if (!chunk_has_messages_ || log_time < chunk_start_time_) chunk_start_time_ = log_time;
  if (!chunk_has_messages_ || log_time > chunk_end_time_) chunk_end_time_ = log_time;
  chunk_has_messages_ = true;

  if (stats_.message_count == 0 || log_time < stats_.message_start_time) {
    stats_.message_start_time = log_time;
  }
  if (stats_.message_count == 0 || log_time > stats_.message_end_time) {
    stats_.message_end_time = log_time;
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_.size() >= options_.chunk_size) CloseChunk();
}

void McapWriter::CloseChunk() {
  if (chunk_.empty()) return;
  const std::uint64_t start = chunk_has_messages_ ? chunk_start_time_ : 0;
  const std::uint64_t end = chunk_has_messages_ ? chunk_end_time_ : 0;
  const std::vector<std::uint8_t> chunk = RecordBuilder(mcap::kChunk)
                                              .U64(start)
                                              .U64(end)
                                              .U64(chunk_.size())
                                              .U32(ComputeCrc32(chunk_))
                                              .Str("")  // uncompressed
                                              .Bytes64(chunk_)
                                              .Finish();
  ChunkIndex index{start, end, Emit(chunk), chunk.size(), {}, 0, chunk_.size()};
  for (const auto& [channel_id, entries] : chunk_messages_) {
    RecordBuilder r(mcap::kMessageIndex);
    r.U16(channel_id).U32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [log_time, offset] : entries) r.U64(log_time).U64(offset);
    const std::vector<std::uint8_t> record = r.Finish();
    index.message_index_offsets[channel_id] = Emit(record);
    index.message_index_length += record.size();
  }
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_messages_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::WriteAttachment(const std::string& name, const std::string& media_type,
                                 std::uint64_t log_time, std::uint64_t create_time,
                                 std::span<const std::uint8_t> data) {
  CheckOpen();
  RecordBuilder r(mcap::kAttachment);
  r.U64(log_time).U64(create_time).Str(name).Str(media_type).Bytes64(data);
  r.U32(ComputeCrc32(r.content()));  // of the fields before it
  const std::vector<std::uint8_t> record = r.Finish();
  const std::uint64_t offset = Emit(record);
  attachment_indexes_.push_back(
      {offset, record.size(), log_time, create_time, data.size(), name, media_type});
  ++stats_.attachment_count;
}

void McapWriter::WriteMetadata(const std::string& name,
                               const std::map<std::string, std::string>& entries) {
  CheckOpen();
  const std::vector<std::uint8_t> record =
      RecordBuilder(mcap::kMetadata).Str(name).StringMap(entries).Finish();
  const std::uint64_t offset = Emit(record);
  metadata_indexes_.push_back({offset, record.size(), name});
  ++stats_.metadata_count;
}

void McapWriter::Finish() {
  CheckOpen();
  CloseChunk();
  Emit(RecordBuilder(mcap::kDataEnd).U32(data_crc_.value()).Finish());

  in_summary_ = true;
  const std::uint64_t summary_start = offset_;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t opcode, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.emplace_back(opcode, start, offset_ - start);
  };
  group(mcap::kSchema, [&] {
    for (const Schema& s : schemas_) Emit(SchemaRecord(s));
  });
  group(mcap::kChannel, [&] {
    for (const Channel& c : channels_) Emit(ChannelRecord(c));
  });
  group(mcap::kStatistics, [&] {
    Emit(RecordBuilder(mcap::kStatistics)
             .U64(stats_.message_count)
             .U16(stats_.schema_count)
             .U32(stats_.channel_count)
             .U32(stats_.attachment_count)
             .U32(stats_.metadata_count)
             .U32(stats_.chunk_count)
             .U64(stats_.message_start_time)
             .U64(stats_.message_end_time)
             .IdMap(stats_.channel_message_counts)
             .Finish());
  });
  group(mcap::kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) {
      Emit(RecordBuilder(mcap::kChunkIndex)
               .U64(c.start_time)
               .U64(c.end_time)
               .U64(c.offset)
               .U64(c.length)
               .IdMap(c.message_index_offsets)
               .U64(c.message_index_length)
               .Str("")
               .U64(c.records_size)  // compressed_size: no compression
               .U64(c.records_size)
               .Finish());
    }
  });
  group(mcap::kAttachmentIndex, [&] {
    for (const AttachmentIndex& a : attachment_indexes_) {
      Emit(RecordBuilder(mcap::kAttachmentIndex)
               .U64(a.offset)
               .U64(a.length)
               .U64(a.log_time)
               .U64(a.create_time)
               .U64(a.data_size)
               .Str(a.name)
               .Str(a.media_type)
               .Finish());
    }
  });
  group(mcap::kMetadataIndex, [&] {
    for (const MetadataIndex& m : metadata_indexes_) {
      Emit(RecordBuilder(mcap::kMetadataIndex).U64(m.offset).U64(m.length).Str(m.name).Finish());
    }
  });

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [opcode, start, length] : groups) {
    Emit(RecordBuilder(mcap::kSummaryOffset).U8(opcode).U64(start).U64(length).Finish());
  }

  // The footer's CRC covers the summary and the footer up to summary_offset_start.
  RecordBuilder footer(mcap::kFooter);
  footer.U64(summary_start).U64(summary_offset_start).U32(0);
  std::vector<std::uint8_t> record = footer.Finish();
  summary_crc_.Update(std::span<const std::uint8_t>(record).first(record.size() - 4));
  const std::uint32_t crc = summary_crc_.value();
  for (int i = 0; i < 4; ++i) {
    record[record.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  sink_.Write(record);
  offset_ += record.size();
  sink_.Write(std::span<const std::uint8_t>(mcap::kMagic));
  offset_ += sizeof mcap::kMagic;
  finished_ = true;
}

std::uint64_t McapWriter::Emit(const std::vector<std::uint8_t>& record) {
  sink_.Write(record);
  (in_summary_ ? summary_crc_ : data_crc_).Update(record);
  const std::uint64_t at = offset_;
  offset_ += record.size();
  return at;
}

void McapWriter::CheckOpen() const {
  if (finished_) throw std::logic_error("MCAP: the writer has finished");
}

}  // namespace hilrig::exporter
