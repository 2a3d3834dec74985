#include "pls4d/service/stage_messages.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/pipeline/scan_feedback.hpp"
#include "pls4d/volume/sensor_height.hpp"

namespace pls4d::service {
namespace {

// A seeded volume of three scans (offsets 0, 1, 2) of frames 7, 6, 5; the current scan has 150
// raw points, of which every third is valid (in the volume).
volume::Volume randomVolume(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-30.f, 30.f);
  volume::Volume v;
  v.sequence = "04";
  v.frames = {7, 6, 5};
  v.scan_begin = {0};
  for (int o = 0; o < 3; ++o) {
    const int n = 50 + 10 * o;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) v.xyz.push_back(u(rng));
      v.t.push_back(static_cast<float>(o));
      v.source_frame.push_back(7 - o);
      v.source_index.push_back(static_cast<std::uint32_t>(i * 3));
      v.remission.push_back(static_cast<std::uint8_t>(rng() % 256));
    }
    v.scan_begin.push_back(v.t.size());
  }
  v.current_scan_size = 150;
  v.sensor_pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  v.sensor_pose.translation() = Eigen::Vector3d(12.5, -3.0, 1.75);
  v.z_sensor = volume::sensorHeights(v.xyz, v.sensor_pose);  // as the builder measures them
  return v;
}

transport::Header header() {
  transport::Header h;
  h.sensor_id = "lidar";
  h.sequence = "04";
  h.frame = 7;
  return h;
}

TEST(StageMessagesTest, VolumeSurvivesTheVolumeMessageExactly) {
  const auto v = randomVolume(1);
  const auto msg = toVolumeMessage(v, header());
  // Per point only what cannot be derived: no offset t, no index for the current scan's points.
  EXPECT_EQ(msg.xyz.size(), v.size() * 3);
  EXPECT_EQ(msg.scan_points, (std::vector<std::uint32_t>{50, 60, 70}));
  EXPECT_EQ(msg.current_invalid.size(), 100u);
  EXPECT_EQ(msg.past_source_index.size(), 130u);
  const auto back = toVolume(msg);
  EXPECT_EQ(back.sequence, v.sequence);
  EXPECT_TRUE(back.sensor_pose.isApprox(v.sensor_pose, 0.0));
  EXPECT_EQ(back.xyz, v.xyz);
  EXPECT_EQ(back.t, v.t);
  EXPECT_EQ(back.z_sensor, v.z_sensor);
  EXPECT_EQ(back.remission, v.remission);
  EXPECT_EQ(back.source_frame, v.source_frame);
  EXPECT_EQ(back.source_index, v.source_index);
  EXPECT_EQ(back.frames, v.frames);
  EXPECT_EQ(back.scan_begin, v.scan_begin);
  EXPECT_EQ(back.currentSize(), v.currentSize());
  EXPECT_EQ(back.currentScanSize(), 150u);
}

// The index-free layout needs the current scan's points in raw order, as the builder makes them.
TEST(StageMessagesTest, AVolumeWhoseCurrentPointsAreOutOfRawOrderIsRefusedBySending) {
  auto v = randomVolume(1);
  std::swap(v.source_index[3], v.source_index[4]);
  try {
    toVolumeMessage(v, header());
    FAIL() << "sent";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_EQ(e.where(), "Volume.source_index[4]") << e.what();
  }
  v = randomVolume(1);
  v.current_scan_size = 100;  // its last current point is raw point 147
  EXPECT_THROW(toVolumeMessage(v, header()), Error);
}

bool isThing(std::uint8_t c) { return c >= 1 && c <= 8; }

TEST(StageMessagesTest, NetworkOutputCarriesEveryOutputAndTheThingPointsGeometry) {
  const auto v = randomVolume(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  model::NetworkOutput out;
  out.embedding_dim = 3;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.semantic.push_back(static_cast<std::uint8_t>(1 + i % 19));
    out.semantic_probability.push_back(u(rng));
    out.objectness.push_back(u(rng));
    for (int k = 0; k < 3; ++k) out.embedding.push_back(u(rng));
    for (int k = 0; k < 7; ++k) out.variance.push_back(u(rng));
  }
  const auto msg = toOutputMessage(v, out, header());
  EXPECT_EQ(msg.variance_dim, 7u);
  // Positions, embedding and variance rows travel for the thing points (classes 1..8) only,
  // which the clustering reads; the receiver gets the positions back in place (0 elsewhere) and
  // the rows as they came, each thing point naming its own.
  std::size_t things = 0;
  for (const auto c : out.semantic) things += isThing(c);
  ASSERT_GT(things, 0u);
  ASSERT_LT(things, v.size());
  EXPECT_EQ(msg.objectness.size(), things);
  EXPECT_EQ(msg.xyz.size(), things * 3);
  EXPECT_EQ(msg.embedding.size(), things * 3);
  EXPECT_EQ(msg.variance.size(), things * 7);  // by default every thing point is a seed candidate
  EXPECT_EQ(msg.scan_points, (std::vector<std::uint32_t>{50, 60, 70}));

  const auto back = toNetworkOutput(msg);
  EXPECT_EQ(back.semantic, out.semantic);
  ASSERT_EQ(back.objectness.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i)  // the others' objectness is not the tracker's
    EXPECT_EQ(back.objectness[i], isThing(out.semantic[i]) ? out.objectness[i] : 0.f) << i;
  const auto geometry = toVolume(msg);
  EXPECT_EQ(geometry.frames, v.frames);
  EXPECT_EQ(geometry.scan_begin, v.scan_begin);
  EXPECT_EQ(geometry.t, v.t);
  EXPECT_EQ(geometry.source_frame, v.source_frame);
  EXPECT_EQ(geometry.source_index, v.source_index);
  ASSERT_EQ(back.embedding.size(), things * 3);
  ASSERT_EQ(back.variance.size(), things * 7);
  ASSERT_EQ(back.row.size(), v.size());
  std::uint32_t next_row = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool thing = isThing(out.semantic[i]);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(geometry.xyz[i * 3 + k], thing ? v.xyz[i * 3 + k] : 0.f) << i;
    if (!thing) {
      EXPECT_EQ(back.row[i], model::NetworkOutput::kNoRow) << i;
      continue;
    }
    const std::size_t r = back.row[i];
    EXPECT_EQ(r, next_row++) << i;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(back.embedding[r * 3 + k], out.embedding[i * 3 + k]) << i;
    for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(back.variance[r * 7 + k], out.variance[i * 7 + k]) << i;
  }
}

// Three scans of a street: three cars seen in every scan (thing points with an embedding per
// car), road and buildings around them; the network's outputs with some noise.
struct Street {
  volume::Volume volume;
  model::NetworkOutput out;
};

Street street(std::uint32_t frame, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  std::uniform_real_distribution<float> u(-40.f, 40.f);
  Street s;
  auto& v = s.volume;
  v.sequence = "04";
  v.scan_begin = {0};
  s.out.embedding_dim = 2;
  for (std::uint32_t o = 0; o < 3; ++o) {
    v.frames.push_back(frame - o);
    std::uint32_t index = 0;
    auto add = [&](float x, float y, float z, std::uint8_t c, float objectness, float e0, float e1) {
      v.xyz.insert(v.xyz.end(), {x, y, z});
      v.t.push_back(static_cast<float>(o));
      v.z_sensor.push_back(z);
      v.source_frame.push_back(frame - o);
      v.source_index.push_back(index);
      index += o == 0 ? 1 : 1 + rng() % 3;  // past scans: a sample of their points
      s.out.semantic.push_back(c);
      s.out.semantic_probability.push_back(0.5f + 0.5f * std::abs(std::tanh(n(rng))));
      s.out.objectness.push_back(objectness);
      s.out.embedding.insert(s.out.embedding.end(), {e0 + 0.05f * n(rng), e1 + 0.05f * n(rng)});
      s.out.variance.insert(s.out.variance.end(), {0.2f, 0.2f, 1.f, 1.f, 1.f, 4.f});
    };
    for (int i = 0; i < 400; ++i) add(u(rng), u(rng), -1.7f, 9, 0.02f, 0.f, 0.f);            // road
    for (int car = 0; car < 3; ++car) {
      const float cx = -15.f + 15.f * static_cast<float>(car) + 0.4f * static_cast<float>(o);
      for (int i = 0; i < 60; ++i) {
        const float dx = 2.f * n(rng) / 3.f, dy = 0.8f * n(rng) / 3.f;
        // Now and then a past scan's car point is predicted road this time, although an earlier
        // volume gave it a track: the association's overlap counts read such points too.
        const std::uint8_t c = o > 0 && rng() % 5 == 0 ? 9 : 1;
        add(cx + dx, 6.f + dy, -1.f + 0.3f * n(rng), c, std::max(0.f, 0.95f - 0.1f * std::hypot(dx, dy)),
            static_cast<float>(car), -static_cast<float>(car));
      }
    }
    for (int i = 0; i < 200; ++i) add(u(rng), 20.f + 0.2f * n(rng), 3.f * std::abs(n(rng)), 13, 0.05f, 0.f, 0.f);
    v.scan_begin.push_back(v.t.size());
  }
  v.current_scan_size = v.scan_begin[1] + 30;  // 30 invalid current points
  return s;
}

// What makes the lean message safe: the tracker labels the current scan from it exactly as from
// the whole volume (the runner's path), over consecutive volumes so that association runs too,
// with the variance rows of the seed candidates alone, for seeds from every scan or the current.
TEST(StageMessagesTest, TheTrackerLabelsTheLeanMessageAsTheWholeVolume) {
  const LabelConfig labels = LabelConfig::loadDefault();
  for (const bool current_only : {false, true}) {
    clustering::ClusteringOptions clustering;
    clustering.seed_min_objectness = 0.8f;  // some car points seed, the rest only join
    clustering.seeds_from_current_scan = current_only;
    const SeedCandidates seeds = seedCandidatesOf(clustering);
    pipeline::TrackStage whole(clustering, {}, labels);
    pipeline::TrackStage lean(clustering, {}, labels);
    std::size_t instances = 0;
    for (std::uint32_t frame = 7; frame < 10; ++frame) {
      const Street s = street(frame, frame);
      transport::Header h = header();
      h.frame = frame;
      const auto msg = toOutputMessage(s.volume, s.out, h, seeds);
      ASSERT_LT(msg.xyz.size(), s.volume.xyz.size());
      ASSERT_LT(msg.variance.size() / 6, msg.objectness.size());  // fewer variance rows than things
      ASSERT_GT(msg.variance.size(), 0u);
      const auto a = whole.process(s.volume, s.out);
      const auto b = lean.process(toVolume(msg), toNetworkOutput(msg, seeds));
      EXPECT_EQ(a.scan.labels, b.scan.labels) << frame << " current only " << current_only;
      EXPECT_EQ(a.scan.invalid_points, b.scan.invalid_points) << frame;
      EXPECT_EQ(a.feedback.learning_class, b.feedback.learning_class) << frame;
      for (auto l : a.scan.labels) instances += instanceOf(l) != 0;
    }
    EXPECT_GT(instances, 0u);  // the cars were found, so the comparison covers instances
  }
}

// Variance rows come for the seed candidates only, in point order; the other thing rows are NaN
// on arrival, so that a clustering that read one would refuse it instead of using a made-up value.
// A tracker that seeds below the message's threshold, or from every scan when the rows are the
// current scan's, is refused by field before it reads anything; so is a row too few or too many.
TEST(StageMessagesTest, VarianceRowsComeForTheSeedCandidatesOnly) {
  const Street s = street(7, 1);
  const SeedCandidates seeds{0.8f, true};
  const auto msg = toOutputMessage(s.volume, s.out, header(), seeds);
  EXPECT_EQ(msg.seed_min_objectness, 0.8f);
  EXPECT_TRUE(msg.seeds_current_scan_only);
  const std::size_t current = s.volume.currentSize();
  std::size_t candidates = 0;
  for (std::size_t i = 0; i < s.volume.size(); ++i)
    candidates += isThing(s.out.semantic[i]) && s.out.objectness[i] >= 0.8f && i < current;
  ASSERT_GT(candidates, 0u);
  EXPECT_EQ(msg.variance.size(), candidates * 6);
  const auto full = toOutputMessage(s.volume, s.out, header());
  EXPECT_LT(payloadBytes(msg), payloadBytes(full));

  const auto back = toNetworkOutput(msg, seeds);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < s.volume.size(); ++i) {
    if (!isThing(s.out.semantic[i])) continue;
    const bool candidate = s.out.objectness[i] >= 0.8f && i < current;
    seen += candidate;
    for (std::size_t k = 0; k < 6; ++k) {
      const float got = back.variance[back.row[i] * 6 + k];
      if (candidate) {
        EXPECT_EQ(got, s.out.variance[i * 6 + k]) << i;
      } else {
        EXPECT_TRUE(std::isnan(got)) << i;
      }
    }
  }
  EXPECT_EQ(seen, candidates);

  const auto expectRefused = [](const transport::NetworkOutput& m, const SeedCandidates& reader,
                                const std::string& field) {
    try {
      toNetworkOutput(m, reader);
      ADD_FAILURE() << "accepted; expected an error naming " << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kMismatch);
      EXPECT_EQ(e.where(), field) << e.what();
    }
  };
  expectRefused(msg, {0.7f, true}, "NetworkOutput.seed_min_objectness");
  expectRefused(msg, {0.8f, false}, "NetworkOutput.seeds_current_scan_only");
  expectRefused(msg, {}, "NetworkOutput.seed_min_objectness");  // a reader that seeds from anything
  EXPECT_NO_THROW(toNetworkOutput(msg, {0.9f, true}));  // fewer seeds than the rows cover
  auto short_rows = msg;
  short_rows.variance.resize(short_rows.variance.size() - 6);
  expectRefused(short_rows, seeds, "NetworkOutput.variance");
  auto extra_row = msg;
  extra_row.variance.insert(extra_row.variance.end(), 6, 1.f);
  expectRefused(extra_row, seeds, "NetworkOutput.variance");
  // The clustering itself refuses a NaN row, should a seed ever read one: here no point is a
  // candidate (objectness >= 2), and the tracker is then given the rows of a reader that is.
  const SeedCandidates none{2.f, false};
  const auto no_rows = toOutputMessage(s.volume, s.out, header(), none);
  EXPECT_TRUE(no_rows.variance.empty());
  pipeline::TrackStage stage({}, {}, LabelConfig::loadDefault());  // seeds from 0.7, every scan
  try {
    stage.process(toVolume(no_rows), toNetworkOutput(no_rows, none));
    ADD_FAILURE() << "a NaN variance row was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("variance"), std::string::npos) << e.what();
  }
}

// The thing rows are not expanded to a row per point: each thing names its row, and a row named
// outside them (or rows for another number of points) is refused, not read.
TEST(StageMessagesTest, TheTrackerRefusesThingRowsItCannotRead) {
  const LabelConfig labels = LabelConfig::loadDefault();
  const Street s = street(7, 1);
  const auto msg = toOutputMessage(s.volume, s.out, header());
  const auto volume = toVolume(msg);
  const auto lean = toNetworkOutput(msg);
  ASSERT_LT(lean.variance.size(), s.out.variance.size());  // compact: the things' rows only
  const auto expectRefused = [&](const model::NetworkOutput& out, const std::string& what) {
    pipeline::TrackStage stage({}, {}, labels);
    try {
      stage.process(volume, out);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kMismatch) << what;
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto beyond = lean;
  const auto thing = std::find_if(beyond.row.begin(), beyond.row.end(),
                                  [](std::uint32_t r) { return r != model::NetworkOutput::kNoRow; });
  ASSERT_NE(thing, beyond.row.end());
  *thing = static_cast<std::uint32_t>(lean.variance.size() / 6);  // one past the last row (dim 2 + 4)
  expectRefused(beyond, "names row");
  auto short_rows = lean;
  short_rows.row.pop_back();
  expectRefused(short_rows, "rows named for");
  auto lost_row = lean;
  lost_row.embedding.resize(lost_row.embedding.size() - 2);
  expectRefused(lost_row, "embedding of");
}

// The network names one row per level-0 voxel for each point (`row`) instead of spreading the
// rows to every point: the message and the tracker's labels are those of the spread rows, and a
// thing point naming a row beyond them is refused by name.
TEST(StageMessagesTest, RowsNamedPerPointGiveTheMessageAndLabelsOfOneRowPerPoint) {
  const LabelConfig labels = LabelConfig::loadDefault();
  const Street s = street(7, 1);
  ASSERT_TRUE(s.out.row.empty());
  const std::size_t n = s.volume.size(), dim = static_cast<std::size_t>(s.out.embedding_dim);
  // Rows in reverse order behind one unused row: point i names row n - i.
  auto named = s.out;
  named.row.resize(n);
  named.embedding.assign(dim, 7.f);
  named.variance.assign(dim + 4, 7.f);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n - 1 - k;
    named.row[i] = static_cast<std::uint32_t>(k + 1);
    named.embedding.insert(named.embedding.end(), s.out.embedding.begin() + static_cast<std::ptrdiff_t>(i * dim),
                           s.out.embedding.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim));
    named.variance.insert(named.variance.end(), s.out.variance.begin() + static_cast<std::ptrdiff_t>(i * (dim + 4)),
                          s.out.variance.begin() + static_cast<std::ptrdiff_t>((i + 1) * (dim + 4)));
  }
  const auto a = toOutputMessage(s.volume, s.out, header());
  const auto b = toOutputMessage(s.volume, named, header());
  EXPECT_EQ(a.embedding, b.embedding);
  EXPECT_EQ(a.variance, b.variance);
  EXPECT_EQ(a.variance_dim, b.variance_dim);
  pipeline::TrackStage spread({}, {}, labels), rows({}, {}, labels);
  const auto ta = spread.process(s.volume, s.out);
  const auto tb = rows.process(s.volume, named);
  EXPECT_EQ(ta.scan.labels, tb.scan.labels);
  std::size_t instances = 0;
  for (auto l : ta.scan.labels) instances += instanceOf(l) != 0;
  EXPECT_GT(instances, 0u);

  auto beyond = named;
  const auto thing = std::find_if(beyond.semantic.begin(), beyond.semantic.end(), [](std::uint8_t c) { return c == 1; });
  ASSERT_NE(thing, beyond.semantic.end());
  beyond.row[static_cast<std::size_t>(thing - beyond.semantic.begin())] = static_cast<std::uint32_t>(n + 1);
  try {
    toOutputMessage(s.volume, beyond, header());
    ADD_FAILURE() << "a thing point naming a row beyond the rows was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "NetworkOutput.row") << e.what();
  }
}

// The inference worker sends the sampler's feedback itself, before clustering: the network's class
// and objectness of each raw point of the current scan, which is what the tracker makes too.
TEST(StageMessagesTest, TheFeedbackIsTheNetworksPredictionsOfTheCurrentScan) {
  const LabelConfig labels = LabelConfig::loadDefault();
  const Street s = street(7, 1);
  const auto fb = pipeline::currentScanPredictions(s.volume, s.out);
  ASSERT_EQ(fb.objectness.size(), s.volume.currentScanSize());
  ASSERT_GT(s.volume.currentScanSize(), s.volume.currentSize());  // some invalid points
  for (std::size_t i = 0; i < s.volume.currentSize(); ++i) {
    EXPECT_EQ(fb.objectness[s.volume.source_index[i]], s.out.objectness[i]) << i;
    EXPECT_EQ(fb.learning_class[s.volume.source_index[i]], s.out.semantic[i]) << i;
  }
  for (std::size_t raw = s.volume.currentSize(); raw < s.volume.currentScanSize(); ++raw) {
    EXPECT_EQ(fb.objectness[raw], 0.f) << raw;
    EXPECT_EQ(fb.learning_class[raw], 0) << raw;
  }
  pipeline::TrackStage stage({}, {}, labels);
  const auto tracked = stage.process(s.volume, s.out);
  EXPECT_EQ(tracked.feedback.objectness, fb.objectness);
  EXPECT_EQ(tracked.feedback.learning_class, fb.learning_class);

  auto beyond = s.volume;
  beyond.source_index[0] = static_cast<std::uint32_t>(beyond.currentScanSize());
  EXPECT_THROW(pipeline::currentScanPredictions(beyond, s.out), Error);
  auto fewer = s.out;
  fewer.objectness.pop_back();
  EXPECT_THROW(pipeline::currentScanPredictions(s.volume, fewer), Error);
}

TEST(StageMessagesTest, RejectsNetworkOutputsThatBreakTheLeanLayout) {
  const Street s = street(7, 1);
  const auto good = toOutputMessage(s.volume, s.out, header());
  auto expectField = [](transport::NetworkOutput m, const std::string& field) {
    try {
      toVolume(m);
      ADD_FAILURE() << "accepted; expected an error naming " << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kMismatch);
      EXPECT_EQ(e.where(), field) << e.what();
    }
  };
  auto m = good;
  m.xyz.pop_back();  // not 3 values per thing point
  expectField(m, "NetworkOutput.xyz");
  m = good;
  *std::find(m.semantic_class.begin(), m.semantic_class.end(), 1) = 9;  // one thing fewer than positions
  expectField(m, "NetworkOutput.xyz");
  m = good;
  m.scan_points.back() += 1;  // more points than the message has
  expectField(m, "NetworkOutput.scan_points");
  m = good;
  m.scan_points.pop_back();  // a count per scan
  expectField(m, "NetworkOutput.scan_points");
  m = good;
  m.scan_frames[0] = 3;  // not the header's frame
  expectField(m, "NetworkOutput.scan_frames");
  m = good;
  m.scan_frames.assign(9, 7);  // more scans than a volume has
  m.scan_points.assign(9, 0);
  m.scan_points[0] = static_cast<std::uint32_t>(m.semantic_class.size());
  expectField(m, "NetworkOutput.scan_frames");
  m = good;
  m.past_source_index.pop_back();  // one past point without its index
  expectField(m, "NetworkOutput.past_source_index");
  m = good;
  m.current_scan_size += 1;  // disagrees with the current points and the invalid ones
  expectField(m, "NetworkOutput.current_scan_size");
  m = good;
  ASSERT_EQ(m.current_invalid.size(), 30u);
  std::swap(m.current_invalid[0], m.current_invalid[1]);  // not ascending
  expectField(m, "NetworkOutput.current_invalid[1]");
  m = good;
  m.current_invalid.back() = m.current_scan_size;  // beyond the scan
  expectField(m, "NetworkOutput.current_invalid[29]");
}

TEST(StageMessagesTest, LabelledScanGivesBackTheRawLabelsAndTheFeedback) {
  const LabelConfig labels = LabelConfig::loadDefault();
  pipeline::TrackOutput out;
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const int c = static_cast<int>(rng() % 20);
    const std::uint32_t inst = labels.isThing(c) ? rng() % 5 : 0;
    out.scan.labels.push_back(encodeLabel(labels.toRaw(c), inst));
    out.scan.objectness.push_back(static_cast<float>(rng() % 100) / 100.f);
    out.feedback.learning_class.push_back(static_cast<std::uint8_t>(c));
    out.feedback.objectness.push_back(out.scan.objectness.back());
  }
  const auto msg = toLabelledMessage(out, header());
  EXPECT_EQ(toRawLabels(msg, labels), out.scan.labels);
  const auto fb = toPredictions(toFeedbackMessage(out.feedback, header()));
  EXPECT_EQ(fb.learning_class, out.feedback.learning_class);
  EXPECT_EQ(fb.objectness, out.feedback.objectness);
}

// The current scan's raw size (invalid points included) crosses both volume messages, and the
// count of invalid points the labelled scan; a size below the current points is refused.
TEST(StageMessagesTest, TheCurrentScanSizeAndInvalidCountSurviveTheMessages) {
  auto v = randomVolume(5);
  v.current_scan_size = 200;  // 150 of its points were invalid
  EXPECT_EQ(toVolume(toVolumeMessage(v, header())).currentScanSize(), 200u);
  model::NetworkOutput out;
  out.embedding_dim = 1;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.semantic.push_back(1);
    out.semantic_probability.push_back(1.f);
    out.objectness.push_back(0.5f);
    out.embedding.push_back(0.f);
    out.variance.push_back(1.f);
  }
  EXPECT_EQ(toVolume(toOutputMessage(v, out, header())).currentScanSize(), 200u);
  auto bad = toVolumeMessage(v, header());
  bad.current_scan_size = 10;  // fewer than the 50 current points
  try {
    toVolume(bad);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), "Volume4D.current_scan_size");
  }
  pipeline::TrackOutput labelled;
  labelled.scan.labels.assign(4, 0);
  labelled.scan.objectness.assign(4, 0.f);
  labelled.feedback.learning_class.assign(4, 0);
  labelled.feedback.objectness.assign(4, 0.f);
  labelled.scan.invalid_points = 3;
  EXPECT_EQ(toLabelledMessage(labelled, header()).invalid_points, 3u);
}

TEST(StageMessagesTest, RejectsVolumeMessagesWithMismatchedArrays) {
  auto msg = toVolumeMessage(randomVolume(5), header());
  msg.past_source_index.pop_back();
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.xyz.pop_back();  // not 3 values per point
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.current_invalid[5] = msg.current_invalid[4];  // twice the same invalid point
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.sensor_pose.linear() *= 2.0;  // no rigid motion: the features would be wrong
  try {
    toVolume(msg);
    ADD_FAILURE() << "a scaled pose accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "Volume4D.sensor_pose") << e.what();
  }
  msg = toVolumeMessage(randomVolume(5), header());
  msg.sensor_pose.translation().x() = std::nan("");
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.num_scans = 2;  // disagrees with the three frames of scan_frames
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.num_scans = 2;
  msg.scan_frames.pop_back();  // points at offset 2 beyond the window
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.remission.pop_back();  // one point without its remission
  try {
    toVolume(msg);
    ADD_FAILURE() << "a short remission array accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "Volume4D.remission") << e.what();
  }
}

// The payload count (bench_pipeline's bytes per scan) is every array the message carries.
TEST(StageMessagesTest, ThePayloadCountsEveryArrayOfTheVolumeMessage) {
  const auto msg = toVolumeMessage(randomVolume(7), header());
  const std::size_t expected = 4 * (msg.scan_frames.size() + msg.scan_points.size() + msg.xyz.size() +
                                    msg.current_invalid.size() + msg.past_source_index.size()) +
                               msg.remission.size() + 12 * 8;
  EXPECT_EQ(payloadBytes(msg), expected);
  EXPECT_EQ(msg.remission.size(), 180u);  // one byte per point
}

// A sensor without remission sends none; the volume then has none, and only a model that reads
// it refuses the volume (InferenceTest.AModelThatReadsRemissionRefusesAVolumeWithout).
TEST(StageMessagesTest, AVolumeWithoutRemissionStaysWithout) {
  auto v = randomVolume(6);
  v.remission.clear();
  const auto back = toVolume(toVolumeMessage(v, header()));
  EXPECT_TRUE(back.remission.empty());
  EXPECT_EQ(back.xyz, v.xyz);
}

TEST(StageMessagesTest, RejectsOutputAndLabelMessagesWithMismatchedArrays) {
  const auto v = randomVolume(6);
  model::NetworkOutput out;
  out.semantic.assign(v.size(), 1);
  out.semantic_probability.assign(v.size(), 1.f);
  out.objectness.assign(v.size(), 0.5f);
  auto msg = toOutputMessage(v, out, header());
  msg.objectness.pop_back();
  EXPECT_THROW(toNetworkOutput(msg), Error);
  out.objectness.pop_back();
  EXPECT_THROW(toOutputMessage(v, out, header()), Error);
  // Embedding rows for every point where only the thing points' may come: refused, named.
  out.objectness.push_back(0.5f);
  out.semantic[0] = 9;  // road: no row
  out.embedding_dim = 2;
  out.embedding.assign(v.size() * 2, 0.1f);
  auto dense = toOutputMessage(v, out, header());
  ASSERT_EQ(dense.embedding.size(), (v.size() - 1) * 2);
  dense.embedding.assign(v.size() * 2, 0.1f);
  try {
    toNetworkOutput(dense);
    ADD_FAILURE() << "a row for every point accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NetworkOutput.embedding"), std::string::npos) << e.what();
  }
  transport::LabelledScan scan;
  scan.semantic_class = {1, 2};
  scan.instance_id = {0};
  EXPECT_THROW(toRawLabels(scan, LabelConfig::loadDefault()), Error);
  transport::ScanFeedback fb;
  fb.semantic_class = {1, 2};
  fb.objectness = {0.f};
  try {
    toPredictions(fb);
    ADD_FAILURE() << "feedback with fewer scores than classes accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "ScanFeedback.objectness");
  }
}

namespace {

// A raw scan of three points (one too close to the sensor) and its pose, of the same frame.
std::pair<transport::RawScan, transport::ScanPose> scanAndPose() {
  transport::RawScan scan;
  scan.header = header();
  scan.cloud = PointCloud(std::vector<float>{10.f, 0.f, 0.f, 0.25f, 0.1f, 0.1f, 0.1f, 0.5f, 0.f, -50.f, 2.f, 0.75f});
  transport::ScanPose pose;
  pose.header = header();
  pose.header.trace.push_back({"ego_align", 1, 2});
  pose.pose = Pose(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  pose.pose.translation() = Eigen::Vector3d(1000.5, -20.25, 3.0);
  pose.origin = Eigen::Vector3d(990.0, -10.0, 1.0);
  pose.min_range = 0.9;
  pose.max_range = 120.0;
  return {scan, pose};
}

}  // namespace

// The sampler's and public_output's scan is the Aligner's: the same points, positions, pose in
// the origin and dropped points, from a raw scan and its pose.
TEST(StageMessagesTest, ARawScanMovedByItsPoseIsWhatTheAlignerMakes) {
  const auto [scan, pose] = scanAndPose();
  alignment::AlignmentOptions options;
  options.min_range = pose.min_range;
  options.max_range = pose.max_range;
  alignment::Aligner aligner(options);
  aligner.restoreOrigin(scan.header.sequence, pose.origin);
  const auto want = aligner.align({scan.header.sequence, scan.header.frame}, scan.cloud, pose.pose,
                                  static_cast<double>(scan.header.sensor_stamp_ns) * 1e-9);
  const auto got = toAlignedScan(scan, pose);
  EXPECT_EQ(got.sensorPosition(), Eigen::Vector3d(10.5, -10.25, 2.0));
  EXPECT_EQ(got.id.frame, 7u);
  EXPECT_EQ(got.invalid_points, 1u);
  EXPECT_FALSE(got.valid(1));
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(got.pose_in_origin.matrix(), want.pose_in_origin.matrix());
  EXPECT_EQ(got.stamp, want.stamp);
  for (std::size_t i : {0u, 2u}) EXPECT_EQ(got.world_points.xyz(i), want.world_points.xyz(i)) << "point " << i;
  EXPECT_EQ(got.world_points.raw()[7], 0.5f);  // a dropped point keeps its remission
}

// The range is the message's, not the reader's configuration: every reader drops the same points.
TEST(StageMessagesTest, TheValidityRangeComesWithThePose) {
  auto [scan, pose] = scanAndPose();
  pose.max_range = 20.0;
  const auto got = toAlignedScan(scan, pose);
  EXPECT_EQ(got.invalid_points, 2u);
  EXPECT_FALSE(got.valid(2));
}

TEST(StageMessagesTest, AScanAndAPoseThatDoNotMatchOrMakeNoSenseAreNamed) {
  const auto expectWhere = [](const transport::RawScan& scan, const transport::ScanPose& pose,
                              const std::string& where) {
    try {
      toAlignedScan(scan, pose);
      ADD_FAILURE() << "accepted: " << where;
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), where) << e.what();
    }
  };
  const auto [scan, pose] = scanAndPose();
  auto other_frame = pose;
  other_frame.header.frame = 8;
  expectWhere(scan, other_frame, "ScanPose.header");
  auto other_sensor = pose;
  other_sensor.header.sensor_id = "rear";
  expectWhere(scan, other_sensor, "ScanPose.header");
  auto sheared = pose;
  sheared.pose.matrix()(0, 1) += 0.1;
  expectWhere(scan, sheared, "ScanPose.pose");
  auto lost = pose;
  lost.origin.x() = std::nan("");
  expectWhere(scan, lost, "ScanPose.origin");
  for (const auto& [lo, hi] : {std::pair{-1.0, 10.0}, {5.0, 1.0}, {0.0, std::nan("")}, {0.0, HUGE_VAL}}) {
    auto range = pose;
    range.min_range = lo;
    range.max_range = hi;
    expectWhere(scan, range, "ScanPose.min_range/max_range");
  }
}

// A skipped scan goes down the chain marked: an empty volume, an empty network output, and a
// labelled scan of every raw point at label 0 that the sampler does not take as predictions.
TEST(StageMessagesTest, ASkippedScanStaysMarkedAndKeepsItsSizeDownTheChain) {
  transport::Header h;
  h.sequence = "07";
  h.frame = 5;
  const auto v = skippedVolumeMessage(h, 7);
  EXPECT_TRUE(v.skipped);
  EXPECT_EQ(v.num_scans, 0u);
  EXPECT_TRUE(v.xyz.empty());
  EXPECT_EQ(v.current_scan_size, 7u);
  const auto o = skippedOutputMessage(v);
  EXPECT_TRUE(o.skipped);
  EXPECT_TRUE(o.past_source_index.empty());
  EXPECT_TRUE(o.current_invalid.empty());
  EXPECT_EQ(o.header.frame, 5u);
  EXPECT_EQ(o.current_scan_size, 7u);
  const auto l = skippedLabelledMessage(o);
  EXPECT_TRUE(l.skipped);
  EXPECT_EQ(l.header.frame, 5u);
  EXPECT_EQ(l.semantic_class, std::vector<std::uint8_t>(7, 0));
  EXPECT_EQ(l.instance_id, std::vector<std::uint32_t>(7, 0));
  EXPECT_EQ(toRawLabels(l, LabelConfig::loadDefault()), std::vector<std::uint32_t>(7, 0));
  const auto fb = skippedFeedbackMessage(v);
  EXPECT_TRUE(fb.skipped);
  EXPECT_EQ(fb.header.frame, 5u);
}

}  // namespace
}  // namespace pls4d::service
