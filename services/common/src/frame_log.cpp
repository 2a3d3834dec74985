#include "pls4d/service/frame_log.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <spdlog/spdlog.h>

#include "pls4d/core/atomic_file.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::service {
namespace {

// Binary layout: magic, count, per frame (sequence length, sequence, frame, stamp), state
// length, state. Little endian as the machine writes it: the file never leaves the host.
constexpr char kMagic[8] = {'P', 'L', 'S', '4', 'D', 'F', 'L', '1'};

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(v));
}

class Cursor {
 public:
  Cursor(const std::string& data, const std::string& where) : data_(data), where_(where) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string bytes(std::uint64_t n) {
    need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool atEnd() const { return pos_ == data_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > data_.size() - pos_) throw Error(ErrorCode::kFormat, where_, "truncated frame log");
  }
  const std::string& data_;
  const std::string& where_;
  std::size_t pos_ = 0;
};

}  // namespace

FrameLog::FrameLog(std::string state_file) : file_(std::move(state_file)) {
  if (file_.empty() || !std::filesystem::exists(file_)) return;
  std::ifstream in(file_, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw Error(ErrorCode::kFormat, file_, "not a pls4d frame log (delete it to start afresh)");
  }
  Cursor c(data, file_);
  c.bytes(sizeof(kMagic));
  const auto n = c.get<std::uint32_t>();
  if (n > kKept) throw Error(ErrorCode::kFormat, file_, std::to_string(n) + " frames, more than a log keeps");
  for (std::uint32_t i = 0; i < n; ++i) {
    LoggedFrame f;
    f.sequence = c.bytes(c.get<std::uint32_t>());
    f.frame = c.get<FrameIndex>();
    f.stamp_ns = c.get<std::int64_t>();
    frames_.push_back(std::move(f));
  }
  state_ = c.bytes(c.get<std::uint64_t>());
  if (!c.atEnd()) throw Error(ErrorCode::kFormat, file_, "bytes after the end of the frame log");
  restored_ = true;
}

std::optional<LoggedFrame> FrameLog::newest() const {
  if (frames_.empty()) return std::nullopt;
  return *std::max_element(frames_.begin(), frames_.end(),
                           [](const LoggedFrame& a, const LoggedFrame& b) { return a.stamp_ns < b.stamp_ns; });
}

bool FrameLog::done(const LoggedFrame& f) const {
  return std::find(frames_.rbegin(), frames_.rend(), f) != frames_.rend();
}

void FrameLog::markDone(const LoggedFrame& f, std::string state) {
  std::deque<LoggedFrame> frames = frames_;
  frames.push_back(f);
  while (frames.size() > kKept) frames.pop_front();
  if (!file_.empty()) {
    std::string out(kMagic, sizeof(kMagic));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(frames.size()));
    for (const auto& e : frames) {
      put<std::uint32_t>(out, static_cast<std::uint32_t>(e.sequence.size()));
      out += e.sequence;
      put<FrameIndex>(out, e.frame);
      put<std::int64_t>(out, e.stamp_ns);
    }
    put<std::uint64_t>(out, state.size());
    out += state;
    writeFileAtomically(file_, out);  // the log changes only once this is on disk
  }
  frames_ = std::move(frames);
  state_ = std::move(state);
}

std::optional<LoggedFrame> FrameLog::last() const {
  if (frames_.empty()) return std::nullopt;
  return frames_.back();
}

void logSkipped(const std::string& topic, const SequenceId& sequence, FrameIndex frame) {
  spdlog::info("{}: sequence {} frame {} was processed before the restart: skipped", topic, sequence, frame);
}

std::string stateFile(const std::string& state_dir, const std::string& service, const std::string& sensor) {
  if (state_dir.empty()) return {};
  return (std::filesystem::path(state_dir) / (service + "-" + sensor + ".state")).string();
}

}  // namespace pls4d::service
