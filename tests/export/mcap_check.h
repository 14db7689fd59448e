#pragma once
// An independent little MCAP reader for the tests (written from the specification,
// https://mcap.dev/spec, sharing no code with export/src/mcap_writer.cc, not even its CRC):
// ReadMcap() parses a whole file and lists every way it breaks the specification's rules
// (structure, record lengths, CRCs, indexes, statistics, summary offsets) in `problems`.

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hilrig::exporter::testing {

// Bitwise CRC-32 (IEEE, reflected 0xEDB88320): slow and obviously right.
inline std::uint32_t BitwiseCrc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

struct McapFile {
  struct Schema {
    std::uint16_t id = 0;
    std::string name, encoding, data;
    bool operator==(const Schema&) const = default;
  };
  struct Channel {
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    bool operator==(const Channel&) const = default;
  };
  struct Message {
    std::uint16_t channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    std::string data;
  };
  struct Attachment {
    std::string name, media_type, data;
    std::uint64_t log_time = 0, create_time = 0;
  };
  struct Statistics {
    std::uint64_t message_count = 0;
    std::uint16_t schema_count = 0;
    std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
    std::uint64_t message_start_time = 0, message_end_time = 0;
    std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  };

  std::string profile, library;
  std::vector<Schema> schemas;    // data section, in order
  std::vector<Channel> channels;  // data section, in order
  std::vector<Message> messages;  // in file order
  std::vector<Attachment> attachments;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata;
  std::vector<Schema> summary_schemas;
  std::vector<Channel> summary_channels;
  bool has_statistics = false;
  Statistics statistics;
  std::size_t chunks = 0, chunk_indexes = 0, summary_offsets = 0;
  std::uint32_t data_section_crc = 0, summary_crc = 0;
  std::vector<std::string> problems;

  const Channel* FindChannel(std::uint16_t id) const {
    for (const Channel& c : channels) {
      if (c.id == id) return &c;
    }
    return nullptr;
  }
  const Schema* FindSchema(std::uint16_t id) const {
    for (const Schema& s : schemas) {
      if (s.id == id) return &s;
    }
    return nullptr;
  }
  std::map<std::string, std::size_t> MessagesPerTopic() const {
    std::map<std::string, std::size_t> n;
    for (const Message& m : messages) {
      const Channel* c = FindChannel(m.channel_id);
      ++n[c ? c->topic : "?"];
    }
    return n;
  }
};

namespace mcap_check_detail {

struct Cursor {
  const std::uint8_t* p;
  std::size_t n;
  std::size_t i = 0;

  void Need(std::size_t k) const {
    if (k > n - i) throw std::runtime_error("field runs past its record");
  }
  std::uint64_t Le(int bytes) {
    Need(static_cast<std::size_t>(bytes));
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(p[i + k]) << (8 * k);
    i += static_cast<std::size_t>(bytes);
    return v;
  }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Le(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Le(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Le(4)); }
  std::uint64_t U64() { return Le(8); }
  std::string Raw(std::size_t k) {
    Need(k);
    std::string s(reinterpret_cast<const char*>(p + i), k);
    i += k;
    return s;
  }
  std::string Str() { return Raw(U32()); }
  std::map<std::string, std::string> StringMap() {
    const std::uint32_t len = U32();
    Need(len);
    Cursor m{p + i, len};
    i += len;
    std::map<std::string, std::string> out;
    while (m.i < m.n) {
      std::string k = m.Str();
      out[k] = m.Str();
    }
    return out;
  }
  std::map<std::uint16_t, std::uint64_t> IdMap() {
    const std::uint32_t len = U32();
    if (len % 10 != 0) throw std::runtime_error("Map<uint16, uint64> length not a multiple of 10");
    std::map<std::uint16_t, std::uint64_t> out;
    for (std::uint32_t k = 0; k < len / 10; ++k) {
      const std::uint16_t id = U16();
      out[id] = U64();
    }
    return out;
  }
  bool done() const { return i == n; }
};

struct Record {
  std::uint8_t op;
  std::size_t offset;  // of the opcode
  std::size_t length;  // whole record
  Cursor body;
};

// The records in [begin, end); a record running past `end` is a problem and ends the walk.
inline std::vector<Record> Walk(const std::uint8_t* base, std::size_t begin, std::size_t end,
                                const std::string& where, std::vector<std::string>& problems) {
  std::vector<Record> out;
  std::size_t i = begin;
  while (i < end) {
    if (end - i < 9) {
      problems.push_back(where + ": " + std::to_string(end - i) + " stray bytes at " +
                         std::to_string(i));
      break;
    }
    std::uint64_t len = 0;
    for (int k = 0; k < 8; ++k) len |= static_cast<std::uint64_t>(base[i + 1 + k]) << (8 * k);
    if (len > end - i - 9) {
      problems.push_back(where + ": record 0x" + std::to_string(base[i]) + " at " +
                         std::to_string(i) + " claims " + std::to_string(len) +
                         " bytes, past the end");
      break;
    }
    out.push_back({base[i], i, 9 + static_cast<std::size_t>(len),
                   Cursor{base + i + 9, static_cast<std::size_t>(len)}});
    i += 9 + static_cast<std::size_t>(len);
  }
  return out;
}

}  // namespace mcap_check_detail

inline McapFile ReadMcap(const std::vector<std::uint8_t>& b) {
  using mcap_check_detail::Cursor;
  using mcap_check_detail::Record;
  McapFile f;
  auto problem = [&](const std::string& s) { f.problems.push_back(s); };
  static const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  if (b.size() < 16 + 9 + 9) {
    problem("file too short: " + std::to_string(b.size()) + " bytes");
    return f;
  }
  if (!std::equal(kMagic, kMagic + 8, b.begin())) problem("no magic at the start");
  if (!std::equal(kMagic, kMagic + 8, b.end() - 8)) problem("no magic at the end");

  std::vector<Record> records =
      mcap_check_detail::Walk(b.data(), 8, b.size() - 8, "file", f.problems);
  if (records.empty()) return f;
  if (records.front().op != 0x01) problem("the first record is not a Header");
  if (records.back().op != 0x02) problem("the last record is not a Footer");
  if (records.back().offset + records.back().length != b.size() - 8) {
    problem("the Footer does not end at the closing magic");
  }

  // Where the sections are.
  std::size_t data_end = records.size();
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].op == 0x0F) {
      data_end = k;
      break;
    }
  }
  if (data_end == records.size()) {
    problem("no DataEnd record");
    return f;
  }

  std::set<std::uint16_t> schema_ids, channel_ids;
  struct ChunkSeen {
    std::size_t offset, length;
    std::uint64_t start, end, records_size;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> messages;
    std::map<std::uint16_t, std::size_t> index_offsets;  // MessageIndex records after it
    std::size_t index_length = 0;
  };
  std::vector<ChunkSeen> chunks;
  std::vector<std::pair<std::size_t, std::size_t>> attachment_at, metadata_at;  // offset, len

  auto schema = [&](Cursor& c, const std::string& where) {
    McapFile::Schema s;
    s.id = c.U16();
    s.name = c.Str();
    s.encoding = c.Str();
    s.data = c.Str();
    if (s.id == 0) problem(where + ": Schema with id 0");
    return s;
  };
  auto channel = [&](Cursor& c) {
    McapFile::Channel ch;
    ch.id = c.U16();
    ch.schema_id = c.U16();
    ch.topic = c.Str();
    ch.message_encoding = c.Str();
    ch.metadata = c.StringMap();
    return ch;
  };
  auto add_schema = [&](const McapFile::Schema& s) {
    if (schema_ids.insert(s.id).second) {
      f.schemas.push_back(s);
    } else if (!(*f.FindSchema(s.id) == s)) {
      problem("two different Schema records with id " + std::to_string(s.id));
    }
  };
  auto add_channel = [&](const McapFile::Channel& c) {
    if (c.schema_id != 0 && schema_ids.count(c.schema_id) == 0) {
      problem("Channel " + c.topic + " refers to schema " + std::to_string(c.schema_id) +
              " before it is defined");
    }
    if (channel_ids.insert(c.id).second) {
      f.channels.push_back(c);
    } else if (!(*f.FindChannel(c.id) == c)) {
      problem("two different Channel records with id " + std::to_string(c.id));
    }
  };

  try {
    for (std::size_t k = 0; k < data_end; ++k) {
      Record& r = records[k];
      Cursor& c = r.body;
      const std::string where = "record at " + std::to_string(r.offset);
      switch (r.op) {
        case 0x01:
          if (k != 0) problem(where + ": a second Header");
          f.profile = c.Str();
          f.library = c.Str();
          break;
        case 0x03:
          add_schema(schema(c, where));
          break;
        case 0x04:
          add_channel(channel(c));
          break;
        case 0x06: {
          ChunkSeen ch{r.offset, r.length, c.U64(), c.U64(), 0, {}, {}, 0};
          const std::uint64_t uncompressed = c.U64();
          const std::uint32_t crc = c.U32();
          if (c.Str() != "") problem(where + ": compressed chunk");
          ch.records_size = c.U64();
          if (ch.records_size != uncompressed) problem(where + ": sizes differ");
          if (ch.records_size != c.n - c.i) problem(where + ": records size is not the rest");
          const std::uint8_t* recs = c.p + c.i;
          const std::size_t nrecs = c.n - c.i;
          if (crc != 0 && crc != BitwiseCrc32(recs, nrecs)) problem(where + ": chunk CRC wrong");
          if (crc == 0) problem(where + ": chunk CRC not filled");
          std::uint64_t lo = UINT64_MAX, hi = 0;
          for (Record& in :
               mcap_check_detail::Walk(recs, 0, nrecs, where + " (chunk)", f.problems)) {
            Cursor& ic = in.body;
            if (in.op == 0x03) {
              add_schema(schema(ic, where));
            } else if (in.op == 0x04) {
              add_channel(channel(ic));
            } else if (in.op == 0x05) {
              McapFile::Message m;
              m.channel_id = ic.U16();
              m.sequence = ic.U32();
              m.log_time = ic.U64();
              m.publish_time = ic.U64();
              m.data = ic.Raw(ic.n - ic.i);
              if (channel_ids.count(m.channel_id) == 0) {
                problem(where + ": message on channel " + std::to_string(m.channel_id) +
                        " before its Channel record");
              }
              lo = std::min(lo, m.log_time);
              hi = std::max(hi, m.log_time);
              ch.messages[m.channel_id].emplace_back(m.log_time, in.offset);
              f.messages.push_back(std::move(m));
            } else {
              problem(where + ": record 0x" + std::to_string(in.op) + " inside a chunk");
            }
            if (!ic.done()) problem(where + ": a chunk record has unread bytes");
          }
          c.i = c.n;  // the records were read above
          if (!ch.messages.empty() && (ch.start != lo || ch.end != hi)) {
            problem(where + ": chunk message times are not the min/max of its messages");
          }
          chunks.push_back(std::move(ch));
          ++f.chunks;
          break;
        }
        case 0x07: {
          if (chunks.empty() || (records[k - 1].op != 0x06 && records[k - 1].op != 0x07)) {
            problem(where + ": MessageIndex not right after a chunk");
            break;
          }
          ChunkSeen& ch = chunks.back();
          const std::uint16_t id = c.U16();
          const std::uint32_t len = c.U32();
          if (len % 16 != 0) problem(where + ": MessageIndex array length not a multiple of 16");
          std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;
          for (std::uint32_t e = 0; e < len / 16; ++e) {
            const std::uint64_t t = c.U64();
            entries.emplace_back(t, c.U64());
          }
          if (ch.index_offsets.count(id) != 0) problem(where + ": two MessageIndex for a channel");
          ch.index_offsets[id] = r.offset;
          ch.index_length += r.length;
          if (ch.messages[id] != entries) {
            problem(where + ": MessageIndex of channel " + std::to_string(id) +
                    " does not list the chunk's messages (time, offset)");
          }
          break;
        }
        case 0x09: {
          McapFile::Attachment a;
          a.log_time = c.U64();
          a.create_time = c.U64();
          a.name = c.Str();
          a.media_type = c.Str();
          a.data = c.Raw(c.U64());
          const std::size_t covered = c.i;
          const std::uint32_t crc = c.U32();
          if (crc != BitwiseCrc32(c.p, covered)) problem(where + ": attachment CRC wrong");
          f.attachments.push_back(std::move(a));
          attachment_at.emplace_back(r.offset, r.length);
          break;
        }
        case 0x0C: {
          std::string name = c.Str();
          f.metadata.emplace_back(std::move(name), c.StringMap());
          metadata_at.emplace_back(r.offset, r.length);
          break;
        }
        default:
          problem(where + ": record 0x" + std::to_string(r.op) + " in the data section");
      }
      if (!c.done()) problem(where + ": unread bytes at the end of the record");
    }
    for (const ChunkSeen& ch : chunks) {
      for (const auto& [id, entries] : ch.messages) {
        if (ch.index_offsets.count(id) == 0) {
          problem("chunk at " + std::to_string(ch.offset) + ": no MessageIndex for channel " +
                  std::to_string(id));
        }
      }
    }

    // DataEnd.
    const Record& de = records[data_end];
    Cursor dc = de.body;
    f.data_section_crc = dc.U32();
    if (f.data_section_crc == 0) problem("DataEnd CRC not filled");
    if (f.data_section_crc != BitwiseCrc32(b.data(), de.offset)) {
      problem("DataEnd CRC is not the CRC of the bytes before it");
    }

    // Footer.
    const Record& footer = records.back();
    Cursor fc = footer.body;
    const std::uint64_t summary_start = fc.U64();
    const std::uint64_t summary_offset_start = fc.U64();
    f.summary_crc = fc.U32();
    const std::size_t first_summary = data_end + 1;
    if (first_summary < records.size() - 1) {
      if (summary_start != records[first_summary].offset) {
        problem("Footer.summary_start does not point at the record after DataEnd");
      }
    } else if (summary_start != 0) {
      problem("Footer.summary_start set without a summary");
    }
    if (f.summary_crc != 0 &&
        f.summary_crc !=
            BitwiseCrc32(b.data() + summary_start, footer.offset + 1 + 8 + 16 - summary_start)) {
      problem("Footer.summary_crc wrong");
    }
    if (f.summary_crc == 0) problem("Footer.summary_crc not filled");

    // Summary and summary offsets.
    std::map<std::uint8_t, std::pair<std::size_t, std::size_t>> groups;  // op -> [begin, end)
    std::size_t offsets_begin = records.size() - 1;
    for (std::size_t k = first_summary; k + 1 < records.size(); ++k) {
      if (records[k].op == 0x0E) {
        offsets_begin = k;
        break;
      }
    }
    if (offsets_begin < records.size() - 1 &&
        summary_offset_start != records[offsets_begin].offset) {
      problem("Footer.summary_offset_start does not point at the first SummaryOffset");
    }
    std::map<std::size_t, std::size_t> chunk_by_offset;
    for (std::size_t k = 0; k < chunks.size(); ++k) chunk_by_offset[chunks[k].offset] = k;
    std::set<std::uint8_t> seen_ops;
    std::uint8_t last_op = 0;
    for (std::size_t k = first_summary; k < offsets_begin; ++k) {
      Record& r = records[k];
      Cursor& c = r.body;
      const std::string where = "summary record at " + std::to_string(r.offset);
      if (r.op != last_op) {
        if (seen_ops.count(r.op) != 0) problem(where + ": summary records not grouped by opcode");
        seen_ops.insert(r.op);
        groups[r.op].first = r.offset;
        last_op = r.op;
      }
      groups[r.op].second = r.offset + r.length;
      switch (r.op) {
        case 0x03:
          f.summary_schemas.push_back(schema(c, where));
          break;
        case 0x04:
          f.summary_channels.push_back(channel(c));
          break;
        case 0x0B: {
          if (f.has_statistics) problem(where + ": two Statistics records");
          f.has_statistics = true;
          McapFile::Statistics& s = f.statistics;
          s.message_count = c.U64();
          s.schema_count = c.U16();
          s.channel_count = c.U32();
          s.attachment_count = c.U32();
          s.metadata_count = c.U32();
          s.chunk_count = c.U32();
          s.message_start_time = c.U64();
          s.message_end_time = c.U64();
          s.channel_message_counts = c.IdMap();
          break;
        }
        case 0x08: {
          ++f.chunk_indexes;
          const std::uint64_t start = c.U64(), end = c.U64(), offset = c.U64(), length = c.U64();
          const std::map<std::uint16_t, std::uint64_t> mi = c.IdMap();
          const std::uint64_t mi_length = c.U64();
          const std::string compression = c.Str();
          const std::uint64_t compressed = c.U64(), uncompressed = c.U64();
          const auto it = chunk_by_offset.find(offset);
          if (it == chunk_by_offset.end()) {
            problem(where + ": ChunkIndex points at no chunk");
            break;
          }
          const ChunkSeen& ch = chunks[it->second];
          if (ch.length != length || ch.start != start || ch.end != end ||
              ch.records_size != compressed || ch.records_size != uncompressed ||
              compression != "" || ch.index_length != mi_length) {
            problem(where + ": ChunkIndex fields differ from its chunk");
          }
          std::map<std::uint16_t, std::uint64_t> expected;
          for (const auto& [id, off] : ch.index_offsets) expected[id] = off;
          if (mi != expected) problem(where + ": message_index_offsets wrong");
          break;
        }
        case 0x0A: {
          const std::uint64_t offset = c.U64(), length = c.U64();
          c.U64();
          c.U64();
          c.U64();
          c.Str();
          c.Str();
          if (std::find(attachment_at.begin(), attachment_at.end(),
                        std::make_pair(static_cast<std::size_t>(offset),
                                       static_cast<std::size_t>(length))) == attachment_at.end()) {
            problem(where + ": AttachmentIndex points at no attachment");
          }
          break;
        }
        case 0x0D: {
          const std::uint64_t offset = c.U64(), length = c.U64();
          c.Str();
          if (std::find(metadata_at.begin(), metadata_at.end(),
                        std::make_pair(static_cast<std::size_t>(offset),
                                       static_cast<std::size_t>(length))) == metadata_at.end()) {
            problem(where + ": MetadataIndex points at no metadata");
          }
          break;
        }
        default:
          problem(where + ": record 0x" + std::to_string(r.op) + " in the summary");
      }
      if (!c.done()) problem(where + ": unread bytes at the end of the record");
    }
    for (std::size_t k = offsets_begin; k + 1 < records.size(); ++k) {
      Cursor c = records[k].body;
      if (records[k].op != 0x0E) {
        problem("record 0x" + std::to_string(records[k].op) + " among the SummaryOffsets");
        continue;
      }
      ++f.summary_offsets;
      const std::uint8_t op = c.U8();
      const std::uint64_t start = c.U64(), length = c.U64();
      const auto g = groups.find(op);
      if (g == groups.end() || g->second.first != start ||
          g->second.second - g->second.first != length) {
        problem("SummaryOffset for 0x" + std::to_string(op) + " does not cover its group");
      }
    }
    if (f.summary_offsets != groups.size()) problem("not every summary group has a SummaryOffset");

    if (f.summary_schemas != f.schemas) problem("summary Schemas differ from the data section's");
    if (f.summary_channels != f.channels)
      problem("summary Channels differ from the data section's");
    if (f.chunk_indexes != f.chunks) problem("not one ChunkIndex per chunk");
    if (f.has_statistics) {
      const McapFile::Statistics& s = f.statistics;
      std::map<std::uint16_t, std::uint64_t> per_channel;
      std::uint64_t lo = UINT64_MAX, hi = 0;
      for (const McapFile::Message& m : f.messages) {
        ++per_channel[m.channel_id];
        lo = std::min(lo, m.log_time);
        hi = std::max(hi, m.log_time);
      }
      if (f.messages.empty()) lo = hi = 0;
      if (s.message_count != f.messages.size() || s.schema_count != f.schemas.size() ||
          s.channel_count != f.channels.size() || s.attachment_count != f.attachments.size() ||
          s.metadata_count != f.metadata.size() || s.chunk_count != f.chunks ||
          s.message_start_time != lo || s.message_end_time != hi ||
          s.channel_message_counts != per_channel) {
        problem("Statistics do not match the file");
      }
    }
  } catch (const std::exception& e) {
    problem(std::string("parse error: ") + e.what());
  }
  return f;
}

}  // namespace hilrig::exporter::testing
