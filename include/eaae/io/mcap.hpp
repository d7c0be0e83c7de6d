#pragma once
// MCAP files (https://mcap.dev/spec, version 0 of the format: magic "\x89MCAP0\r\n"): a writer
// that lays out header, chunks (zstd-compressed when the build has libzstd) each followed by its
// message indexes, data end, and a summary (schemas, channels, statistics, metadata and chunk
// indexes, summary offsets) before the footer; and a reader that checks every record of a file
// against the specification and against the file's own CRCs and indexes.
//
// Times are as MCAP has them: nanoseconds since an epoch the writer chooses (the caller's).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace eaae::io::mcap {

/// How chunks are compressed. kZstd needs a build with libzstd (ZstdAvailable()).
enum class Compression { kNone, kZstd };
/// Whether this build writes and reads zstd chunks (libzstd found when it was configured).
bool ZstdAvailable();
/// The best compression this build has: zstd when available, else none.
Compression DefaultCompression();
/// "zstd" or "" (MCAP's names; "" is uncompressed).
const char* CompressionName(Compression c);

struct Schema {
  std::uint16_t id{0};
  std::string name, encoding;  ///< e.g. "foxglove.PoseInFrame", "jsonschema"
  std::string data;            ///< the schema text
};
struct Channel {
  std::uint16_t id{0}, schema_id{0};
  std::string topic, message_encoding;  ///< e.g. "/uav/pose", "json"
  std::map<std::string, std::string> metadata;
};
struct Message {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time_ns{0}, publish_time_ns{0};
  std::string data;
};
struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

struct WriterOptions {
  std::string profile;  ///< "" (no ROS profile: JSON messages)
  std::string library{"eaae"};
  Compression compression{Compression::kNone};
  /// A chunk is closed once its records reach this many bytes (before compression).
  std::size_t chunk_bytes{1 << 20};
};

/// Builds a whole MCAP file in memory (runs are megabytes; the caller writes it atomically).
/// Messages must come in non-decreasing log time per channel for readers that stream by
/// chunk; any order is valid MCAP.
class Writer {
 public:
  /// ParameterError for kZstd in a build without libzstd.
  explicit Writer(WriterOptions options);
  /// Schema ids start at 1 (0 means "no schema" in MCAP).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// A Metadata record (written in the data section, indexed in the summary).
  void AddMetadata(const Metadata& metadata);
  /// The message's sequence number is its index on its channel.
  void Write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data);
  /// The file's bytes; the writer is finished after it.
  std::string Finish();

 private:
  void FlushChunk();
  WriterOptions options_;
  std::string out_;    // header, chunks and indexes so far
  std::string chunk_;  // the open chunk's records, uncompressed
  std::vector<std::string> schema_records_, channel_records_;
  std::vector<bool> schema_in_chunk_, channel_in_chunk_;  // written into the open chunk yet
  std::vector<std::uint16_t> channel_schema_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_{0}, chunk_end_ns_{0};
  bool chunk_has_message_{false};
  std::string chunk_index_records_, metadata_index_records_;
  std::map<std::uint16_t, std::uint64_t> message_counts_;
  std::map<std::uint16_t, std::uint32_t> sequences_;
  std::uint64_t message_count_{0}, start_ns_{0}, end_ns_{0};
  std::uint32_t chunk_count_{0}, metadata_count_{0};
  bool finished_{false};
};

/// A whole file as read: its schemas and channels by id, its messages in log-time order (ties in
/// file order), its metadata records.
struct File {
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;
  std::vector<Metadata> metadata;
  std::uint32_t chunks{0};
  bool has_summary{false};  ///< a summary section was there (and matched the data)
  /// The channel of a topic; null when there is none.
  const Channel* FindTopic(const std::string& topic) const;
};

/// Reads and checks a whole MCAP file: magic at both ends, each record's length within the file
/// and its fields within the record, the header first and the footer last, every chunk's CRC
/// and decompressed size, the data section's and the summary's CRCs (where not 0), messages on
/// known channels of known schemas, and the summary's statistics and chunk indexes against the
/// data. InputError naming `file_name` and the byte offset of the failing record ("FILE: byte N:
/// what"), offsets inside a chunk counted from the chunk's records as MCAP does.
File Read(const std::string& bytes, const std::string& file_name);

/// The standard CRC-32 (ISO-HDLC, as zlib's crc32 and MCAP's), continuing from `crc`.
std::uint32_t Crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace eaae::io::mcap
