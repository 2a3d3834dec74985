// pls4d/network_output sample -> transport::NetworkOutput -> volume::Volume and
// model::NetworkOutput (toVolume, toNetworkOutput: the tracker's input).
#include "idl_samples.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_NetworkOutput s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  s.embedding_dim = dimension(in);
  s.variance_dim = dimension(in);
  const auto dim = [](std::uint32_t d) -> std::size_t { return d < 8 ? d : 1; };
  storage.set(s.scan_frames, scanFrames(in, s.header.frame, in.lengthNear(4)));
  storage.set(s.scan_points, scanCounts(in, n, s.scan_frames._length));
  const std::uint32_t current = s.scan_points._length > 0 ? s.scan_points._buffer[0] : 0;
  const std::size_t invalid = in.u8() % 8;
  s.current_scan_size = in.flag() ? in.u32() : static_cast<std::uint32_t>(in.lengthNear(current + invalid));
  storage.set(s.current_invalid, ascendingIndices(in, in.lengthNear(invalid), s.current_scan_size));
  storage.fill<std::uint32_t>(s.past_source_index, in, in.lengthNear(n - (current < n ? current : n)));
  storage.fill<std::uint8_t>(s.semantic_class, in, in.lengthNear(n));
  // Objectness, positions and embedding rows come for the thing points only (classes 1..8),
  // variance rows for the seed candidates among them.
  std::size_t things = 0;
  for (std::uint32_t i = 0; i < s.semantic_class._length; ++i)
    things += s.semantic_class._buffer[i] >= 1 && s.semantic_class._buffer[i] <= 8;
  storage.fill<float>(s.objectness, in, in.lengthNear(things));
  storage.fill<float>(s.xyz, in, in.lengthNear(things * 3));
  storage.fill<float>(s.embedding, in, in.lengthNear(things * dim(s.embedding_dim)));
  storage.fill<float>(s.variance, in, in.lengthNear((things - in.u8() % (things + 1)) * dim(s.variance_dim)));
  s.seed_min_objectness = in.flag() ? static_cast<float>(in.u8()) / 255.0f : in.take<float>();
  s.seeds_current_scan_only = in.flag();
  pls4d::service::SeedCandidates reader;
  reader.min_objectness = in.flag() ? s.seed_min_objectness : in.take<float>();
  reader.current_scan_only = in.flag();
  s.skipped = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::NetworkOutput>(s, "pls4d/network_output");
    expectOnlyPls4dErrors([&] {
      const auto v = pls4d::service::toVolume(m);
      PLS4D_FUZZ_CHECK(v.xyz.size() == 3 * v.size() && v.source_index.size() == v.size());
      PLS4D_FUZZ_CHECK(v.source_frame.size() == v.size());
      PLS4D_FUZZ_CHECK(v.scan_begin.size() == v.frames.size() + 1 && v.scan_begin.back() == v.size());
    });
    expectOnlyPls4dErrors([&] {
      const auto out = pls4d::service::toNetworkOutput(m, reader);
      PLS4D_FUZZ_CHECK(out.semantic.size() == out.objectness.size() && out.embedding_dim >= 0);
      // What the tracker's clustering reads: a row of embedding_dim and one of embedding_dim + 4
      // for each thing point, which names a row inside them.
      PLS4D_FUZZ_CHECK(out.row.size() == out.objectness.size());
      const std::size_t rows = out.variance.size() / (static_cast<std::size_t>(out.embedding_dim) + 4);
      PLS4D_FUZZ_CHECK(out.variance.size() == rows * (static_cast<std::size_t>(out.embedding_dim) + 4));
      PLS4D_FUZZ_CHECK(out.embedding.size() == rows * static_cast<std::size_t>(out.embedding_dim));
      for (std::size_t i = 0; i < out.row.size(); ++i)
        PLS4D_FUZZ_CHECK(out.row[i] == pls4d::model::NetworkOutput::kNoRow ? !(out.semantic[i] >= 1 && out.semantic[i] <= 8)
                                                                            : out.row[i] < rows);
    });
  });
  return 0;
}
