#include "pls4d/interop/mcap_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include <spdlog/spdlog.h>

#include "crc32.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::interop {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// MCAP fields are little-endian, like every host this builds for, so values are copied as is.
template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void putString(std::string& out, std::string_view s) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s.data(), s.size());
}
void putStringMap(std::string& out, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) putString(body, k), putString(body, v);
  putString(out, body);  // a map is its byte length, then the entries
}
void putCountMap(std::string& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) put(out, k), put(out, v);
}
// <opcode><uint64 content length><content>
void putRecord(std::string& out, Opcode op, const std::string& content) {
  put<std::uint8_t>(out, op);
  put<std::uint64_t>(out, content.size());
  out += content;
}

std::string schemaContent(std::uint16_t id, const std::string& name, const std::string& encoding,
                          const std::string& data) {
  std::string c;
  put(c, id);
  putString(c, name);
  putString(c, encoding);
  putString(c, data);  // uint32 length-prefixed bytes
  return c;
}

std::string channelContent(std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                           const std::string& encoding, const std::map<std::string, std::string>& metadata) {
  std::string c;
  put(c, id);
  put(c, schema_id);
  putString(c, topic);
  putString(c, encoding);
  putStringMap(c, metadata);
  return c;
}

}  // namespace

McapWriter::McapWriter(std::filesystem::path path) : McapWriter(std::move(path), Options{}) {}

McapWriter::McapWriter(std::filesystem::path path, Options options)
    : path_(std::move(path)), partial_path_(path_.string() + ".partial"), options_(std::move(options)) {
  const auto folder = path_.parent_path();
  if (!folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec)
      throw Error(ErrorCode::kIo, path_.string(), "cannot create its folder " + folder.string() + ": " + ec.message());
  }
  file_ = std::fopen(partial_path_.c_str(), "wb");
  if (file_ == nullptr)
    throw Error(ErrorCode::kIo, path_.string(),
                "cannot create " + partial_path_.string() + ": " + std::strerror(errno));
  std::string head(kMagic, sizeof kMagic);
  std::string header;
  putString(header, options_.profile);
  putString(header, options_.library);
  putRecord(head, kHeader, header);
  writeToFile(head);
}

McapWriter::~McapWriter() {
  // Only close() completes a recording: a writer destroyed without it (an exception unwinding
  // the run) leaves `<path>.partial`, never a truncated file under the final name.
  if (file_ == nullptr) return;
  std::fclose(file_);
  file_ = nullptr;
  spdlog::warn("MCAP recording {} not closed: left as {}", path_.string(), partial_path_.string());
}

void McapWriter::requireOpen(const char* operation) const {
  if (file_ == nullptr)
    throw Error(ErrorCode::kInvalidArgument, path_.string(),
                std::string(operation) + " after the recording was closed");
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, std::string_view data) {
  requireOpen("addSchema");
  if (schemas_.size() >= 0xFFFF) throw Error(ErrorCode::kInvalidArgument, path_.string(), "more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, std::string(data)});
  // Into the open chunk, so that a reader going front to back meets it before its channels.
  putRecord(chunk_, kSchema, schemaContent(id, name, encoding, schemas_.back().data));
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  requireOpen("addChannel");
  if (schema_id > schemas_.size())
    throw Error(ErrorCode::kInvalidArgument, path_.string(),
                "channel " + topic + " names schema " + std::to_string(schema_id) + ", which was never added");
  if (channels_.size() >= 0xFFFF) throw Error(ErrorCode::kInvalidArgument, path_.string(), "more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  channel_message_counts_[id] = 0;
  putRecord(chunk_, kChannel, channelContent(id, schema_id, topic, message_encoding, metadata));
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  requireOpen("write");
  if (channel_id == 0 || channel_id > channels_.size())
    throw Error(ErrorCode::kInvalidArgument, path_.string(),
                "message on channel " + std::to_string(channel_id) + ", which was never added");
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  // The Message record is built in place: a point cloud is megabytes, copied once.
  put<std::uint8_t>(chunk_, kMessage);
  put<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + size);
  put(chunk_, channel_id);
  put(chunk_, sequence);
  put(chunk_, log_time_ns);
  put(chunk_, publish_time_ns);
  chunk_.append(reinterpret_cast<const char*>(data), size);

  if (!chunk_has_messages_) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (message_count_ == 0) start_time_ = end_time_ = log_time_ns;
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_message_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{};
  index.start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  index.end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  index.offset = file_offset_;
  index.records_size = chunk_.size();

  std::string head;  // the chunk record up to its records, which are written from chunk_ as they are
  put<std::uint8_t>(head, kChunk);
  const std::uint64_t content_size = 8 + 8 + 8 + 4 + 4 + 8 + chunk_.size();  // no compression name
  put<std::uint64_t>(head, content_size);
  put(head, index.start_time);
  put(head, index.end_time);
  put<std::uint64_t>(head, chunk_.size());
  put<std::uint32_t>(head, crc32Update(0, chunk_.data(), chunk_.size()));
  putString(head, "");  // uncompressed
  put<std::uint64_t>(head, chunk_.size());
  writeToFile(head);
  writeToFile(chunk_);
  index.length = 1 + 8 + content_size;

  std::string indexes;
  for (const auto& [channel, entries] : chunk_message_index_) {
    index.message_index_offsets[channel] = file_offset_ + indexes.size();
    std::string c;
    put(c, channel);
    put<std::uint32_t>(c, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) put(c, time), put(c, offset);
    putRecord(indexes, kMessageIndex, c);
  }
  index.message_index_length = indexes.size();
  writeToFile(indexes);
  chunk_indexes_.push_back(std::move(index));

  chunk_.clear();
  chunk_message_index_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flushChunk();

  std::string data_end;
  put<std::uint32_t>(data_end, data_crc_state_);  // the CRC of everything before this record
  std::string tail;
  putRecord(tail, kDataEnd, data_end);

  // Summary records grouped by opcode; each group gets a Summary Offset record.
  const std::uint64_t summary_start = file_offset_ + tail.size();
  std::vector<std::pair<Opcode, std::pair<std::uint64_t, std::uint64_t>>> groups;  // opcode, (start, length)
  const auto group = [&](Opcode op, auto&& add_records) {
    const std::uint64_t start = file_offset_ + tail.size();
    add_records();
    const std::uint64_t length = file_offset_ + tail.size() - start;
    if (length > 0) groups.push_back({op, {start, length}});
  };
  group(kSchema, [&] {
    for (const Schema& s : schemas_) putRecord(tail, kSchema, schemaContent(s.id, s.name, s.encoding, s.data));
  });
  group(kChannel, [&] {
    for (const Channel& c : channels_)
      putRecord(tail, kChannel, channelContent(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata));
  });
  group(kStatistics, [&] {
    std::string c;
    put<std::uint64_t>(c, message_count_);
    put<std::uint16_t>(c, static_cast<std::uint16_t>(schemas_.size()));
    put<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size()));
    put<std::uint32_t>(c, 0);  // attachments
    put<std::uint32_t>(c, 0);  // metadata
    put<std::uint32_t>(c, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put<std::uint64_t>(c, start_time_);
    put<std::uint64_t>(c, end_time_);
    putCountMap(c, channel_message_counts_);
    putRecord(tail, kStatistics, c);
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      std::string c;
      put(c, ci.start_time);
      put(c, ci.end_time);
      put(c, ci.offset);
      put(c, ci.length);
      putCountMap(c, ci.message_index_offsets);
      put(c, ci.message_index_length);
      putString(c, "");
      put(c, ci.records_size);  // compressed_size
      put(c, ci.records_size);  // uncompressed_size
      putRecord(tail, kChunkIndex, c);
    }
  });
  const std::uint64_t summary_offset_start = file_offset_ + tail.size();
  for (const auto& [op, range] : groups) {
    std::string c;
    put<std::uint8_t>(c, op);
    put(c, range.first);
    put(c, range.second);
    putRecord(tail, kSummaryOffset, c);
  }

  // Footer; its CRC covers the summary through the footer's summary_offset_start field.
  put<std::uint8_t>(tail, kFooter);
  put<std::uint64_t>(tail, 8 + 8 + 4);
  put(tail, summary_start);
  put(tail, summary_offset_start);
  const std::size_t summary_in_tail = summary_start - file_offset_;
  put<std::uint32_t>(tail, crc32Update(0, tail.data() + summary_in_tail, tail.size() - summary_in_tail));
  tail.append(kMagic, sizeof kMagic);
  writeToFile(tail);

  // Data on disk before the rename, so that a crash cannot leave a complete name on empty data.
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int flush_errno = errno;
  const bool closed = std::fclose(file_) == 0;
  const int close_errno = errno;
  file_ = nullptr;
  if (!flushed || !closed)
    throw Error(ErrorCode::kIo, path_.string(),
                "cannot write " + partial_path_.string() + ": " + std::strerror(!flushed ? flush_errno : close_errno));
  std::error_code ec;
  std::filesystem::rename(partial_path_, path_, ec);
  if (ec)
    throw Error(ErrorCode::kIo, path_.string(), "cannot rename " + partial_path_.string() + " to it: " + ec.message());
}

void McapWriter::writeToFile(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail("cannot write " + partial_path_.string() + ": " + std::strerror(errno));
  data_crc_state_ = crc32Update(data_crc_state_, bytes.data(), bytes.size());
  file_offset_ += bytes.size();
}

void McapWriter::fail(const std::string& message) {
  // The recording stops here; the .partial file stays for inspection and never gets the name.
  std::fclose(file_);
  file_ = nullptr;
  throw Error(ErrorCode::kIo, path_.string(), message);
}

}  // namespace pls4d::interop
