#pragma once
// A small MCAP (https://mcap.dev/spec) writer: uncompressed chunks with message indexes, and a
// summary (schemas, channels, statistics, chunk indexes, summary offsets) so that indexed readers
// (Foxglove, `ros2 bag`, @mcap/core's McapIndexedReader) seek without scanning. Every CRC is
// computed. The file is written as `<path>.partial` and renamed to `<path>` by close(): a
// recording that was interrupted never looks complete.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pls4d::interop {

class McapWriter {
 public:
  struct Options {
    std::string profile = "ros2";
    std::string library = "pls4d";
    // A chunk is closed once its records reach this size (a message is never split).
    std::size_t chunk_size = 4u << 20;
  };

  // Opens `<path>.partial` (creating the folder). Throws pls4d::Error (kIo) naming the file.
  explicit McapWriter(std::filesystem::path path);
  McapWriter(std::filesystem::path path, Options options);
  // Without close() the recording stays `<path>.partial` (logged): it may be incomplete.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1. Throws kInvalidArgument when closed or out of ids.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, std::string_view data);
  // schema_id 0 means "no schema"; any other must come from addSchema (else kInvalidArgument).
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // Throws kInvalidArgument for an unknown channel or a closed writer, kIo when writing fails.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t size);
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::vector<std::uint8_t>& data) {
    write(channel_id, sequence, log_time_ns, publish_time_ns, data.data(), data.size());
  }
  // Flushes the last chunk, writes the summary and footer, syncs and renames `<path>.partial` to
  // `<path>`. Idempotent. On an error (kIo) the `.partial` file is left behind and the writer is
  // closed.
  void close();

  bool isOpen() const { return file_ != nullptr; }
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t messageCount() const { return message_count_; }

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
    std::uint64_t start_time, end_time, offset, length, records_size;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
  };

  void requireOpen(const char* operation) const;
  void flushChunk();
  void writeToFile(const std::string& bytes);
  [[noreturn]] void fail(const std::string& message);

  std::filesystem::path path_;
  std::filesystem::path partial_path_;
  Options options_;
  std::FILE* file_ = nullptr;
  std::uint64_t file_offset_ = 0;  // bytes written so far
  std::uint32_t data_crc_state_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;

  // The open chunk: its records, and per channel the (log_time, offset in records) of messages.
  std::string chunk_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;

  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
};

}  // namespace pls4d::interop
