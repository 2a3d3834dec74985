#pragma once
// Where `pls4d run` sends each labelled scan besides the prediction files: the public DDS topics
// (--publish) and an MCAP recording (--record), both through interop::PublicOutputBuilder, the
// call the public_output service makes, so that both paths publish the same bytes.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/public_output.hpp"
#include "pls4d/interop/public_output_options.hpp"

namespace pls4d::cli {

struct PublicOutputArgs {
  bool publish = false;
  std::uint32_t domain = 0;       // DDS domain of the public topics (ROS_DOMAIN_ID)
  int wait_for_readers = 0;       // subscribers to wait for before the first scan
  double wait_timeout_s = 10.0;
  std::string record;             // MCAP file, empty = none
  bool enabled() const { return publish || !record.empty(); }
};

class PublicOutputSink {
 public:
  PublicOutputSink(const PublicOutputArgs& args, const LabelConfig& labels, const interop::PublicOutputOptions& options);
  ~PublicOutputSink();
  void add(const interop::SensorFrameScan& scan, const std::vector<std::uint32_t>& labels, std::int64_t stamp_ns);
  // Finishes the recording (a file only appears, complete, on close).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pls4d::cli
