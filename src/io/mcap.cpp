#include "eaae/io/mcap.hpp"

#include <zlib.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <set>

#include "eaae/core/error.hpp"

#ifdef EAAE_HAVE_ZSTD
#include <zstd.h>
#endif

namespace eaae::io::mcap {
namespace {

// A file that breaks the specification; Read turns it into the InputError naming the file.
struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;

enum Op : std::uint8_t {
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

// A decompressed chunk larger than this is refused rather than allocated (a writer's chunks are
// about a megabyte; a damaged size field must not cost the reader gigabytes).
constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;

// Little-endian fields, as MCAP stores every integer.
void PutU8(std::string* s, std::uint8_t v) { s->push_back(static_cast<char>(v)); }
template <typename T>
void PutLe(std::string* s, T v) {
  for (std::size_t k = 0; k < sizeof(T); ++k) {
    s->push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xffu));
  }
}
void PutString(std::string* s, const std::string& v) {
  PutLe<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
  *s += v;
}
void PutStringMap(std::string* s, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    PutString(&body, k);
    PutString(&body, v);
  }
  PutString(s, body);
}
void PutRecord(std::string* s, std::uint8_t op, const std::string& content) {
  PutU8(s, op);
  PutLe<std::uint64_t>(s, content.size());
  *s += content;
}

std::string Compress(Compression c, const std::string& raw) {
  if (c == Compression::kNone) return raw;
#ifdef EAAE_HAVE_ZSTD
  std::string out(ZSTD_compressBound(raw.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
#else
  throw ParameterError("mcap: zstd compression asked for, but this build has no libzstd");
#endif
}

// Reads fields of one record's content, every read checked against the content's end; failures
// name the record's byte offset in the file (`where`) and the field.
class Cursor {
 public:
  Cursor(const char* data, std::size_t size, std::string where, const char* record)
      : p_(data), n_(size), where_(std::move(where)), record_(record) {}
  std::size_t left() const { return n_ - at_; }
  std::size_t at() const { return at_; }
  const std::string& where() const { return where_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw Malformed(fmt::format("{}: {} record: {}", where_, record_, what));
  }
  void Need(std::uint64_t bytes, const char* field) const {
    if (bytes > left()) {
      Fail(fmt::format("{} needs {} bytes, {} left in the record", field, bytes, left()));
    }
  }
  template <typename T>
  T Le(const char* field) {
    Need(sizeof(T), field);
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < sizeof(T); ++k) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p_[at_ + k])) << (8 * k);
    }
    at_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string Bytes(std::uint64_t size, const char* field) {
    Need(size, field);
    std::string s(p_ + at_, static_cast<std::size_t>(size));
    at_ += static_cast<std::size_t>(size);
    return s;
  }
  std::string String(const char* field) { return Bytes(Le<std::uint32_t>(field), field); }
  std::map<std::string, std::string> StringMap(const char* field) {
    const std::string body = String(field);
    Cursor c(body.data(), body.size(), where_, record_);
    std::map<std::string, std::string> m;
    while (c.left() > 0) {
      std::string k = c.String(field);
      m[std::move(k)] = c.String(field);
    }
    return m;
  }
  std::string Rest() { return Bytes(left(), "data"); }

 private:
  const char* p_;
  std::size_t n_, at_{0};
  std::string where_;
  const char* record_;
};

std::string Where(std::uint64_t offset) { return fmt::format("byte {}", offset); }

struct ChunkSeen {
  std::uint64_t length{0};  // the whole record, opcode and length included
  std::string compression;
  std::uint64_t compressed_size{0}, uncompressed_size{0}, start_ns{0}, end_ns{0};
  std::map<std::uint64_t, std::pair<std::uint16_t, std::uint64_t>> messages;  // offset -> ch, t
  std::map<std::uint16_t, std::uint64_t> index_offsets;  // its message index records
  std::uint64_t index_length{0};
};

// The reader's state over one file.
class Reader {
 public:
  Reader(const std::string& bytes) : b_(bytes) {}

  File Run() {
    if (b_.size() < kMagicSize || std::memcmp(b_.data(), kMagic, kMagicSize) != 0) {
      throw Malformed("byte 0: not an MCAP file (no MCAP magic at the start)");
    }
    std::uint64_t pos = kMagicSize;
    bool footer = false;
    while (!footer) {
      if (b_.size() - pos < 9) {
        throw Malformed(fmt::format("{}: the file ends ({} bytes) without a footer: truncated?",
                                    Where(pos), b_.size()));
      }
      const auto op = static_cast<std::uint8_t>(b_[pos]);
      std::uint64_t len = 0;
      for (int k = 0; k < 8; ++k) {
        len |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[pos + 1 + k])) << (8 * k);
      }
      if (len > b_.size() - pos - 9) {
        throw Malformed(fmt::format(
            "{}: record 0x{:02x} of {} bytes runs past the end of the file ({} bytes): truncated?",
            Where(pos), op, len, b_.size()));
      }
      if (pos == kMagicSize && op != kHeader) {
        throw Malformed(
            fmt::format("{}: the first record is 0x{:02x}, not a header", Where(pos), op));
      }
      const char* content = b_.data() + pos + 9;
      Record(op, content, static_cast<std::size_t>(len), pos);
      footer = op == kFooter;
      pos += 9 + len;
    }
    if (b_.size() - pos != kMagicSize || std::memcmp(b_.data() + pos, kMagic, kMagicSize) != 0) {
      throw Malformed(fmt::format(
          "{}: the footer is not followed by the closing magic and the file's end", Where(pos)));
    }
    CheckSummary();
    std::stable_sort(
        out_.messages.begin(), out_.messages.end(),
        [](const Message& a, const Message& b) { return a.log_time_ns < b.log_time_ns; });
    return std::move(out_);
  }

 private:
  void Record(std::uint8_t op, const char* content, std::size_t len, std::uint64_t pos) {
    const std::string where = Where(pos);
    if (op == kHeader) {
      if (pos != kMagicSize) throw Malformed(where + ": a second header");
      Cursor c(content, len, where, "header");
      out_.profile = c.String("profile");
      out_.library = c.String("library");
      return;
    }
    if (op != kMessageIndex) last_chunk_ = std::nullopt;
    if (in_summary_ && (op == kMessage || op == kChunk || op == kMessageIndex || op == kMetadata ||
                        op == kAttachment || op == kDataEnd)) {
      throw Malformed(fmt::format("{}: record 0x{:02x} after the data section's end", where, op));
    }
    switch (op) {
      case kFooter:
        Footer(Cursor(content, len, where, "footer"), pos);
        return;
      case kSchema:
        Schema_(Cursor(content, len, where, "schema"));
        return;
      case kChannel:
        Channel_(Cursor(content, len, where, "channel"));
        return;
      case kMessage: {
        Message m = Message_(Cursor(content, len, where, "message"));
        out_.messages.push_back(std::move(m));
        return;
      }
      case kChunk:
        Chunk(Cursor(content, len, where, "chunk"), pos, len);
        return;
      case kMessageIndex:
        MessageIndex(Cursor(content, len, where, "message index"), pos, len);
        return;
      case kMetadata: {
        Cursor c(content, len, where, "metadata");
        Metadata m;
        m.name = c.String("name");
        m.entries = c.StringMap("metadata");
        out_.metadata.push_back(std::move(m));
        metadata_offsets_.insert(pos);
        return;
      }
      case kDataEnd: {
        Cursor c(content, len, where, "data end");
        const auto crc = c.Le<std::uint32_t>("data_section_crc");
        if (crc != 0 && crc != Crc32(b_.data(), static_cast<std::size_t>(pos))) {
          c.Fail(fmt::format("the data section's CRC is {:08x}, the record says {:08x}",
                             Crc32(b_.data(), static_cast<std::size_t>(pos)), crc));
        }
        in_summary_ = true;
        summary_start_ = pos + 9 + len;
        return;
      }
      case kChunkIndex:
        ChunkIndex(Cursor(content, len, where, "chunk index"));
        return;
      case kStatistics:
        Statistics(Cursor(content, len, where, "statistics"));
        return;
      case kSummaryOffset:
        if (!first_summary_offset_) first_summary_offset_ = pos;
        return;
      default:
        // Attachments, their and metadata indexes, and opcodes of later versions or of users
        // (0x80 and up): skipped, as the specification tells readers to.
        return;
    }
  }

  void Schema_(Cursor c) {
    Schema s;
    s.id = c.Le<std::uint16_t>("id");
    s.name = c.String("name");
    s.encoding = c.String("encoding");
    s.data = c.String("data");
    if (s.id == 0) c.Fail("schema id 0 is reserved");
    const auto [it, fresh] = out_.schemas.emplace(s.id, s);
    if (!fresh && (it->second.name != s.name || it->second.data != s.data ||
                   it->second.encoding != s.encoding)) {
      c.Fail(fmt::format("schema {} defined twice, differently", s.id));
    }
  }

  void Channel_(Cursor c) {
    Channel ch;
    ch.id = c.Le<std::uint16_t>("id");
    ch.schema_id = c.Le<std::uint16_t>("schema_id");
    ch.topic = c.String("topic");
    ch.message_encoding = c.String("message_encoding");
    ch.metadata = c.StringMap("metadata");
    if (ch.schema_id != 0 && !out_.schemas.count(ch.schema_id)) {
      c.Fail(fmt::format("channel {} names schema {}, which no record before it defines", ch.id,
                         ch.schema_id));
    }
    const auto [it, fresh] = out_.channels.emplace(ch.id, ch);
    if (!fresh && (it->second.topic != ch.topic || it->second.schema_id != ch.schema_id ||
                   it->second.message_encoding != ch.message_encoding)) {
      c.Fail(fmt::format("channel {} defined twice, differently", ch.id));
    }
  }

  Message Message_(Cursor c) {
    Message m;
    m.channel_id = c.Le<std::uint16_t>("channel_id");
    m.sequence = c.Le<std::uint32_t>("sequence");
    m.log_time_ns = c.Le<std::uint64_t>("log_time");
    m.publish_time_ns = c.Le<std::uint64_t>("publish_time");
    m.data = c.Rest();
    if (!out_.channels.count(m.channel_id)) {
      c.Fail(fmt::format("channel {}, which no record before it defines", m.channel_id));
    }
    ++counts_[m.channel_id];
    return m;
  }

  void Chunk(Cursor c, std::uint64_t pos, std::size_t len) {
    ChunkSeen seen;
    seen.length = 9 + len;
    seen.start_ns = c.Le<std::uint64_t>("message_start_time");
    seen.end_ns = c.Le<std::uint64_t>("message_end_time");
    seen.uncompressed_size = c.Le<std::uint64_t>("uncompressed_size");
    const auto crc = c.Le<std::uint32_t>("uncompressed_crc");
    seen.compression = c.String("compression");
    const auto size = c.Le<std::uint64_t>("records length");
    const std::string records = c.Bytes(size, "records");
    seen.compressed_size = size;
    if (c.left() != 0) c.Fail(fmt::format("{} bytes after its records", c.left()));
    if (seen.uncompressed_size > kMaxChunkBytes) {
      c.Fail(fmt::format("uncompressed_size {} is over the reader's limit of {} bytes",
                         seen.uncompressed_size, kMaxChunkBytes));
    }
    std::string raw;
    if (seen.compression.empty()) {
      if (seen.uncompressed_size != size) {
        c.Fail(fmt::format("uncompressed, {} bytes of records, but uncompressed_size {}", size,
                           seen.uncompressed_size));
      }
      raw = records;
    } else if (seen.compression == "zstd") {
#ifdef EAAE_HAVE_ZSTD
      const unsigned long long declared = ZSTD_getFrameContentSize(records.data(), records.size());
      if (declared == ZSTD_CONTENTSIZE_ERROR) c.Fail("its records are not a zstd frame");
      if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != seen.uncompressed_size) {
        c.Fail(fmt::format("the zstd frame holds {} bytes, uncompressed_size says {}", declared,
                           seen.uncompressed_size));
      }
      raw.resize(static_cast<std::size_t>(seen.uncompressed_size));
      const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), records.data(), records.size());
      if (ZSTD_isError(n)) c.Fail(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
      if (n != seen.uncompressed_size) {
        c.Fail(fmt::format("decompressed to {} bytes, uncompressed_size says {}", n,
                           seen.uncompressed_size));
      }
#else
      c.Fail("zstd-compressed, and this build has no libzstd");
#endif
    } else {
      c.Fail(fmt::format("compression '{}' is not one this reader has (zstd or none)",
                         seen.compression.substr(0, 20)));
    }
    if (crc != 0 && Crc32(raw.data(), raw.size()) != crc) {
      c.Fail(fmt::format("its records' CRC is {:08x}, the record says {:08x}",
                         Crc32(raw.data(), raw.size()), crc));
    }
    // The records inside: schemas, channels and messages only.
    std::uint64_t at = 0;
    while (at < raw.size()) {
      const std::string where = fmt::format("byte {}: chunk: offset {} of its records", pos, at);
      if (raw.size() - at < 9) {
        throw Malformed(where + ": a record's opcode and length cut short");
      }
      const auto op = static_cast<std::uint8_t>(raw[at]);
      std::uint64_t rlen = 0;
      for (int k = 0; k < 8; ++k) {
        rlen |= static_cast<std::uint64_t>(static_cast<unsigned char>(raw[at + 1 + k])) << (8 * k);
      }
      if (rlen > raw.size() - at - 9) {
        throw Malformed(fmt::format("{}: record 0x{:02x} of {} bytes runs past the chunk's end",
                                    where, op, rlen));
      }
      const char* content = raw.data() + at + 9;
      if (op == kSchema) {
        Schema_(Cursor(content, rlen, where, "schema"));
      } else if (op == kChannel) {
        Channel_(Cursor(content, rlen, where, "channel"));
      } else if (op == kMessage) {
        Message m = Message_(Cursor(content, rlen, where, "message"));
        if (m.log_time_ns < seen.start_ns || m.log_time_ns > seen.end_ns) {
          throw Malformed(fmt::format("{}: message at {} ns outside the chunk's times [{}, {}]",
                                      where, m.log_time_ns, seen.start_ns, seen.end_ns));
        }
        seen.messages[at] = {m.channel_id, m.log_time_ns};
        out_.messages.push_back(std::move(m));
      } else {
        throw Malformed(fmt::format("{}: record 0x{:02x} cannot be inside a chunk", where, op));
      }
      at += 9 + rlen;
    }
    chunks_[pos] = std::move(seen);
    last_chunk_ = pos;
    ++out_.chunks;
  }

  void MessageIndex(Cursor c, std::uint64_t pos, std::size_t len) {
    if (!last_chunk_) c.Fail("not after a chunk or its other message indexes");
    ChunkSeen& chunk = chunks_[*last_chunk_];
    const auto channel = c.Le<std::uint16_t>("channel_id");
    const std::string entries = c.String("records");
    if (c.left() != 0) c.Fail(fmt::format("{} bytes after its entries", c.left()));
    if (entries.size() % 16 != 0) {
      c.Fail(fmt::format("{} bytes of entries, not a whole number of (time, offset) pairs",
                         entries.size()));
    }
    std::size_t count = 0;
    for (std::size_t k = 0; k < entries.size(); k += 16) {
      Cursor e(entries.data() + k, 16, Where(pos), "message index");
      const auto t = e.Le<std::uint64_t>("timestamp");
      const auto off = e.Le<std::uint64_t>("offset");
      const auto it = chunk.messages.find(off);
      if (it == chunk.messages.end() || it->second.first != channel || it->second.second != t) {
        e.Fail(
            fmt::format("entry {} ({} ns at offset {}) is no message of channel {} in the "
                        "chunk before it",
                        k / 16, t, off, channel));
      }
      ++count;
    }
    std::size_t in_chunk = 0;
    for (const auto& [off, m] : chunk.messages) in_chunk += m.first == channel ? 1 : 0;
    if (count != in_chunk) {
      throw Malformed(
          fmt::format("{}: message index record: {} entries for channel {}, its chunk has {} "
                      "messages on it",
                      Where(pos), count, channel, in_chunk));
    }
    chunk.index_offsets[channel] = pos;
    chunk.index_length += 9 + len;
  }

  void ChunkIndex(Cursor c) {
    const auto start = c.Le<std::uint64_t>("message_start_time");
    const auto end = c.Le<std::uint64_t>("message_end_time");
    const auto offset = c.Le<std::uint64_t>("chunk_start_offset");
    const auto length = c.Le<std::uint64_t>("chunk_length");
    const std::string offsets = c.String("message_index_offsets");
    const auto index_length = c.Le<std::uint64_t>("message_index_length");
    const std::string compression = c.String("compression");
    const auto compressed = c.Le<std::uint64_t>("compressed_size");
    const auto uncompressed = c.Le<std::uint64_t>("uncompressed_size");
    const auto it = chunks_.find(offset);
    if (it == chunks_.end()) {
      c.Fail(fmt::format("chunk_start_offset {} is no chunk's", offset));
    }
    const ChunkSeen& s = it->second;
    if (s.length != length || s.start_ns != start || s.end_ns != end ||
        s.compression != compression || s.compressed_size != compressed ||
        s.uncompressed_size != uncompressed || s.index_length != index_length) {
      c.Fail(fmt::format("its fields disagree with the chunk at byte {}", offset));
    }
    Cursor m(offsets.data(), offsets.size(), "", "chunk index");
    std::map<std::uint16_t, std::uint64_t> listed;
    while (m.left() > 0) {
      if (m.left() < 10) c.Fail("message_index_offsets cut short");
      const auto ch = m.Le<std::uint16_t>("channel");
      listed[ch] = m.Le<std::uint64_t>("offset");
    }
    if (listed != s.index_offsets) {
      c.Fail(
          fmt::format("message_index_offsets disagree with the indexes after the chunk at byte "
                      "{}",
                      offset));
    }
    indexed_chunks_.insert(offset);
  }

  void Statistics(Cursor c) {
    stats_seen_ = true;
    stats_messages_ = c.Le<std::uint64_t>("message_count");
    (void)c.Le<std::uint16_t>("schema_count");
    (void)c.Le<std::uint32_t>("channel_count");
    (void)c.Le<std::uint32_t>("attachment_count");
    (void)c.Le<std::uint32_t>("metadata_count");
    stats_chunks_ = c.Le<std::uint32_t>("chunk_count");
    (void)c.Le<std::uint64_t>("message_start_time");
    (void)c.Le<std::uint64_t>("message_end_time");
    const std::string counts = c.String("channel_message_counts");
    Cursor m(counts.data(), counts.size(), "", "statistics");
    while (m.left() > 0) {
      if (m.left() < 10) c.Fail("channel_message_counts cut short");
      const auto ch = m.Le<std::uint16_t>("channel");
      stats_counts_[ch] = m.Le<std::uint64_t>("count");
    }
    stats_where_ = c.where();
  }

  void Footer(Cursor c, std::uint64_t pos) {
    const auto summary_start = c.Le<std::uint64_t>("summary_start");
    const auto summary_offset_start = c.Le<std::uint64_t>("summary_offset_start");
    const auto crc = c.Le<std::uint32_t>("summary_crc");
    if (summary_start != 0) {
      if (!in_summary_ || summary_start != summary_start_) {
        c.Fail(fmt::format("summary_start {} is not where the data section ends", summary_start));
      }
      out_.has_summary = summary_start < pos;
    }
    if (summary_offset_start != 0 &&
        (!first_summary_offset_ || summary_offset_start != *first_summary_offset_)) {
      c.Fail(fmt::format("summary_offset_start {} is no summary offset record's",
                         summary_offset_start));
    }
    if (crc != 0) {
      const std::uint64_t from = summary_start != 0 ? summary_start : pos;
      const std::uint64_t to = pos + 9 + 16;  // through summary_offset_start
      const std::uint32_t actual = Crc32(b_.data() + from, static_cast<std::size_t>(to - from));
      if (actual != crc) {
        c.Fail(fmt::format("the summary's CRC is {:08x}, the footer says {:08x}", actual, crc));
      }
    }
  }

  void CheckSummary() {
    if (stats_seen_) {
      if (stats_messages_ != out_.messages.size() || stats_chunks_ != out_.chunks) {
        throw Malformed(fmt::format(
            "{}: statistics: {} messages in {} chunks, the file holds {} in {}", stats_where_,
            stats_messages_, stats_chunks_, out_.messages.size(), out_.chunks));
      }
      for (const auto& [ch, n] : counts_) {
        const auto it = stats_counts_.find(ch);
        if (it == stats_counts_.end() || it->second != n) {
          throw Malformed(
              fmt::format("{}: statistics: channel {} has {} messages, the statistics say {}",
                          stats_where_, ch, n, it == stats_counts_.end() ? 0 : it->second));
        }
      }
    }
    if (!indexed_chunks_.empty() && indexed_chunks_.size() != chunks_.size()) {
      throw Malformed(fmt::format("byte {}: the summary indexes {} of the {} chunks",
                                  summary_start_, indexed_chunks_.size(), chunks_.size()));
    }
  }

  const std::string& b_;
  File out_;
  bool in_summary_{false};
  std::uint64_t summary_start_{0};
  std::optional<std::uint64_t> first_summary_offset_, last_chunk_;
  std::map<std::uint64_t, ChunkSeen> chunks_;
  std::set<std::uint64_t> indexed_chunks_, metadata_offsets_;
  std::map<std::uint16_t, std::uint64_t> counts_, stats_counts_;
  bool stats_seen_{false};
  std::uint64_t stats_messages_{0};
  std::uint32_t stats_chunks_{0};
  std::string stats_where_;
};

}  // namespace

std::uint32_t Crc32(const void* data, std::size_t size, std::uint32_t crc) {
  return static_cast<std::uint32_t>(
      crc32_z(crc, static_cast<const Bytef*>(data), static_cast<z_size_t>(size)));
}

bool ZstdAvailable() {
#ifdef EAAE_HAVE_ZSTD
  return true;
#else
  return false;
#endif
}

Compression DefaultCompression() {
  return ZstdAvailable() ? Compression::kZstd : Compression::kNone;
}

const char* CompressionName(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

const Channel* File::FindTopic(const std::string& topic) const {
  for (const auto& [id, ch] : channels) {
    if (ch.topic == topic) return &ch;
  }
  return nullptr;
}

Writer::Writer(WriterOptions options) : options_(std::move(options)) {
  if (options_.compression == Compression::kZstd && !ZstdAvailable()) {
    throw ParameterError("mcap: zstd compression asked for, but this build has no libzstd");
  }
  out_.append(kMagic, kMagicSize);
  std::string header;
  PutString(&header, options_.profile);
  PutString(&header, options_.library);
  PutRecord(&out_, kHeader, header);
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string s;
  PutLe<std::uint16_t>(&s, id);
  PutString(&s, name);
  PutString(&s, encoding);
  PutString(&s, data);
  schema_records_.push_back(std::move(s));
  schema_in_chunk_.push_back(false);
  return id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  std::string s;
  PutLe<std::uint16_t>(&s, id);
  PutLe<std::uint16_t>(&s, schema_id);
  PutString(&s, topic);
  PutString(&s, message_encoding);
  PutStringMap(&s, metadata);
  channel_records_.push_back(std::move(s));
  channel_in_chunk_.push_back(false);
  channel_schema_.push_back(schema_id);
  return id;
}

void Writer::AddMetadata(const Metadata& metadata) {
  std::string s;
  PutString(&s, metadata.name);
  PutStringMap(&s, metadata.entries);
  const std::uint64_t offset = out_.size();
  PutRecord(&out_, kMetadata, s);
  std::string index;
  PutLe<std::uint64_t>(&index, offset);
  PutLe<std::uint64_t>(&index, out_.size() - offset);
  PutString(&index, metadata.name);
  PutRecord(&metadata_index_records_, kMetadataIndex, index);
  ++metadata_count_;
}

void Writer::Write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data) {
  if (channel_id >= channel_records_.size()) {
    throw std::logic_error("mcap::Writer::Write: unknown channel");
  }
  // A channel's schema and its record go into the chunk of its first message, once: a reader
  // that streams the file meets them before the messages that need them.
  const std::uint16_t schema = channel_schema_[channel_id];
  if (schema != 0 && !schema_in_chunk_[schema - 1]) {
    PutRecord(&chunk_, kSchema, schema_records_[schema - 1]);
    schema_in_chunk_[schema - 1] = true;
  }
  if (!channel_in_chunk_[channel_id]) {
    PutRecord(&chunk_, kChannel, channel_records_[channel_id]);
    channel_in_chunk_[channel_id] = true;
  }
  std::string m;
  PutLe<std::uint16_t>(&m, channel_id);
  PutLe<std::uint32_t>(&m, sequences_[channel_id]++);
  PutLe<std::uint64_t>(&m, log_time_ns);
  PutLe<std::uint64_t>(&m, log_time_ns);
  m += data;
  chunk_index_[channel_id].push_back({log_time_ns, chunk_.size()});
  PutRecord(&chunk_, kMessage, m);
  if (!chunk_has_message_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_message_ = true;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++message_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) FlushChunk();
}

void Writer::FlushChunk() {
  if (chunk_.empty()) return;
  const std::string records = Compress(options_.compression, chunk_);
  std::string c;
  PutLe<std::uint64_t>(&c, chunk_start_ns_);
  PutLe<std::uint64_t>(&c, chunk_end_ns_);
  PutLe<std::uint64_t>(&c, chunk_.size());
  PutLe<std::uint32_t>(&c, Crc32(chunk_.data(), chunk_.size()));
  PutString(&c, CompressionName(options_.compression));
  PutLe<std::uint64_t>(&c, records.size());
  c += records;
  const std::uint64_t chunk_offset = out_.size();
  PutRecord(&out_, kChunk, c);
  const std::uint64_t chunk_length = out_.size() - chunk_offset;
  // One message index per channel in the chunk, right after it.
  std::string offsets;
  const std::uint64_t index_start = out_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    PutLe<std::uint16_t>(&offsets, channel);
    PutLe<std::uint64_t>(&offsets, out_.size());
    std::string m, pairs;
    PutLe<std::uint16_t>(&m, channel);
    for (const auto& [t, off] : entries) {
      PutLe<std::uint64_t>(&pairs, t);
      PutLe<std::uint64_t>(&pairs, off);
    }
    PutString(&m, pairs);
    PutRecord(&out_, kMessageIndex, m);
  }
  std::string index;
  PutLe<std::uint64_t>(&index, chunk_start_ns_);
  PutLe<std::uint64_t>(&index, chunk_end_ns_);
  PutLe<std::uint64_t>(&index, chunk_offset);
  PutLe<std::uint64_t>(&index, chunk_length);
  PutString(&index, offsets);
  PutLe<std::uint64_t>(&index, out_.size() - index_start);
  PutString(&index, CompressionName(options_.compression));
  PutLe<std::uint64_t>(&index, records.size());
  PutLe<std::uint64_t>(&index, chunk_.size());
  PutRecord(&chunk_index_records_, kChunkIndex, index);
  ++chunk_count_;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_message_ = false;
  chunk_start_ns_ = chunk_end_ns_ = 0;
}

std::string Writer::Finish() {
  if (finished_) throw std::logic_error("mcap::Writer::Finish twice");
  finished_ = true;
  FlushChunk();
  std::string data_end;
  PutLe<std::uint32_t>(&data_end, Crc32(out_.data(), out_.size()));
  PutRecord(&out_, kDataEnd, data_end);

  const std::uint64_t summary_start = out_.size();
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, out_.size(), records.size()});
    out_ += records;
  };
  std::string schemas, channels;
  for (const std::string& s : schema_records_) PutRecord(&schemas, kSchema, s);
  for (const std::string& s : channel_records_) PutRecord(&channels, kChannel, s);
  group(kSchema, schemas);
  group(kChannel, channels);
  std::string stats;
  PutLe<std::uint64_t>(&stats, message_count_);
  PutLe<std::uint16_t>(&stats, static_cast<std::uint16_t>(schema_records_.size()));
  PutLe<std::uint32_t>(&stats, static_cast<std::uint32_t>(channel_records_.size()));
  PutLe<std::uint32_t>(&stats, 0);  // attachments
  PutLe<std::uint32_t>(&stats, metadata_count_);
  PutLe<std::uint32_t>(&stats, chunk_count_);
  PutLe<std::uint64_t>(&stats, start_ns_);
  PutLe<std::uint64_t>(&stats, end_ns_);
  std::string counts;
  for (const auto& [ch, n] : message_counts_) {
    PutLe<std::uint16_t>(&counts, ch);
    PutLe<std::uint64_t>(&counts, n);
  }
  PutString(&stats, counts);
  std::string stats_record;
  PutRecord(&stats_record, kStatistics, stats);
  group(kStatistics, stats_record);
  group(kMetadataIndex, metadata_index_records_);
  group(kChunkIndex, chunk_index_records_);

  const std::uint64_t summary_offset_start = out_.size();
  for (const Group& g : groups) {
    std::string s;
    PutU8(&s, g.op);
    PutLe<std::uint64_t>(&s, g.start);
    PutLe<std::uint64_t>(&s, g.length);
    PutRecord(&out_, kSummaryOffset, s);
  }
  std::string footer;
  PutLe<std::uint64_t>(&footer, summary_start);
  PutLe<std::uint64_t>(&footer, summary_offset_start);
  PutU8(&out_, kFooter);
  PutLe<std::uint64_t>(&out_, 20);
  out_ += footer;
  // The summary's CRC covers it through the footer's summary_offset_start field.
  PutLe<std::uint32_t>(&out_, Crc32(out_.data() + summary_start, out_.size() - summary_start));
  out_.append(kMagic, kMagicSize);
  return std::move(out_);
}

File Read(const std::string& bytes, const std::string& file_name) {
  try {
    return Reader(bytes).Run();
  } catch (const Malformed& e) {
    throw InputError(file_name, 0, e.what());
  }
}

}  // namespace eaae::io::mcap
