// The other process of BackpressureTest.AFullReaderDoesNotStopItsProcessFromHearingAcknowledgements:
// floods the test's reader on one topic with small samples while it takes the test's large
// samples on another. Remote delivery is what is tested, so it must be a second process (in one
// process Cyclone delivers locally, on the writing thread).
//
//   transport_flood_peer DOMAIN FLOOD_TOPIC REPLY_TOPIC FLOOD_COUNT REPLY_COUNT
//
// Exits 0 when every flood sample was written and REPLY_COUNT replies arrived within 30 s.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/waitset.hpp"
#include "pls4d/transport/writer.hpp"

using namespace pls4d;
using namespace pls4d::transport;

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s DOMAIN FLOOD_TOPIC REPLY_TOPIC FLOOD_COUNT REPLY_COUNT\n", argv[0]);
    return 2;
  }
  const auto domain = static_cast<std::uint32_t>(std::stoul(argv[1]));
  const int flood_count = std::stoi(argv[4]), reply_count = std::stoi(argv[5]);
  try {
    prepareTransport();
    Participant participant(domain);
    const auto config = loadDefaultTransportConfig();
    QosProfile qos = config.profile("lossless");
    qos.max_blocking_time_ms = 30000;  // the test takes the flood only after its own writes
    Topic<RawScan> flood_topic(participant, argv[2]);
    Topic<RawScan> reply_topic(participant, argv[3]);
    Writer<RawScan> flood(flood_topic, qos);
    Reader<RawScan> replies(reply_topic, qos);
    if (!flood.waitForReaders(1, std::chrono::seconds(10)) || !replies.waitForWriters(1, std::chrono::seconds(10))) {
      std::fprintf(stderr, "flood_peer: the test's reader or writer did not match in 10 s\n");
      return 1;
    }
    bool flood_ok = true;
    std::thread flooder([&] {
      try {
        RawScan m;
        m.header.sensor_id = "flood";
        m.cloud = PointCloud(std::vector<float>(4000, 1.0f));
        for (int i = 0; i < flood_count; ++i) {
          m.header.frame = static_cast<FrameIndex>(i);
          flood.write(m);
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "flood_peer: flood write failed: %s\n", e.what());
        flood_ok = false;
      }
    });
    int got = 0;
    WaitSet ws(participant);
    ws.attach(replies);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (got < reply_count && std::chrono::steady_clock::now() < deadline) {
      ws.wait(std::chrono::milliseconds(100));
      got += static_cast<int>(replies.take().size());
    }
    flooder.join();
    std::printf("flood_peer: %d of %d flood samples written, %d of %d replies\n", flood_ok ? flood_count : -1,
                flood_count, got, reply_count);
    return flood_ok && got == reply_count ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flood_peer: %s\n", e.what());
    return 1;
  }
}
