#include "public_output_sink.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <optional>

#include "pls4d/interop/labelled_points_recorder.hpp"
#include "pls4d/interop/public_output.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/topic.hpp"
#include "pls4d/transport/writer.hpp"

namespace pls4d::cli {

// The DDS side: a participant and the two public writers, as qos.yaml configures them.
struct PublicWriters {
  transport::Participant participant;
  transport::TransportConfig config;
  transport::Topic<transport::PointCloud2> points_topic;
  transport::Topic<transport::InstanceArray> instances_topic;
  transport::Writer<transport::PointCloud2> points;
  transport::Writer<transport::InstanceArray> instances;

  explicit PublicWriters(std::uint32_t domain)
      : participant((transport::prepareTransport(), domain)),
        config(transport::loadDefaultTransportConfig()),
        points_topic(participant, config.topic("labelled_points").name),
        instances_topic(participant, config.topic("instances").name),
        points(points_topic, config.topicProfile("labelled_points")),
        instances(instances_topic, config.topicProfile("instances")) {}
};

struct PublicOutputSink::Impl {
  interop::PublicOutputBuilder builder;
  std::optional<PublicWriters> writers;
  std::unique_ptr<interop::LabelledPointsRecorder> recorder;
  Impl(const LabelConfig& labels, const interop::PublicOutputOptions& options) : builder(labels, options) {}
};

PublicOutputSink::PublicOutputSink(const PublicOutputArgs& args, const LabelConfig& labels,
                                   const interop::PublicOutputOptions& options)
    : impl_(std::make_unique<Impl>(labels, options)) {
  if (!args.record.empty()) impl_->recorder = std::make_unique<interop::LabelledPointsRecorder>(args.record);
  if (!args.publish) return;
  impl_->writers.emplace(args.domain);
  spdlog::info("run: publishing {} and {} on DDS domain {}", impl_->writers->points.topicName(),
               impl_->writers->instances.topicName(), args.domain);
  if (args.wait_for_readers > 0 &&
      !impl_->writers->points.waitForReaders(args.wait_for_readers,
                                             std::chrono::milliseconds(static_cast<long>(args.wait_timeout_s * 1000))))
    spdlog::warn("run: fewer than {} subscriber(s) of {} after {} s: publishing anyway", args.wait_for_readers,
                 impl_->writers->points.topicName(), args.wait_timeout_s);
}

PublicOutputSink::~PublicOutputSink() = default;

void PublicOutputSink::add(const interop::SensorFrameScan& scan, const std::vector<std::uint32_t>& labels,
                           std::int64_t stamp_ns) {
  const interop::PublicScan out = impl_->builder.build(scan, labels, stamp_ns);
  if (impl_->writers) {
    impl_->writers->points.write(out.points);
    impl_->writers->instances.write(out.instances);
  }
  if (impl_->recorder) impl_->recorder->record(out.points, out.instances, out.points.header.stamp.toNanoseconds());
}

void PublicOutputSink::close() {
  if (impl_->recorder) impl_->recorder->close();
}

}  // namespace pls4d::cli
