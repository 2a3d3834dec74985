#include "pls4d/model/trainer.hpp"

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <unordered_map>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/clustering/clusterer.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/model/augmentation.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/class_weights.hpp"
#include "pls4d/model/copy_paste.hpp"
#include "pls4d/model/losses.hpp"
#include "pls4d/model/own_predictions.hpp"
#include "pls4d/model/point_pyramid.hpp"
#include "pls4d/model/runtime.hpp"
#include "pls4d/model/scene_mix.hpp"
#include "pls4d/volume/grid_subsample.hpp"
#include "pls4d/volume/objectness_target.hpp"
#include "pls4d/volume/volume_builder.hpp"

namespace pls4d::model {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct LoadedScan {
  alignment::AlignedScan scan;
  std::vector<std::uint32_t> labels;
  volume::ScanPredictions truth;  // ground-truth objectness and classes (drives the sampling)
};

struct LoadedSequence {
  std::string name;
  std::vector<LoadedScan> frames;
};

// `purpose` ("training", "validation") goes into the log line of each sequence loaded.
std::vector<LoadedSequence> loadSources(const std::vector<DataSource>& sources, const LabelConfig& labels,
                                        float sigma, const char* purpose) {
  std::vector<LoadedSequence> out;
  for (const auto& src : sources) {
    const kitti::Dataset ds(src.root);
    const auto present = ds.sequenceIds();
    for (const auto& id : present) {
      const auto listed = [&](const std::vector<std::string>& l) { return std::find(l.begin(), l.end(), id) != l.end(); };
      if ((!src.sequences.empty() && !listed(src.sequences)) || listed(src.exclude)) continue;
      const auto seq = ds.sequence(id);
      const auto where = (fs::path(src.root) / "sequences" / id).string();
      if (!seq.hasLabels()) throw Error(ErrorCode::kMismatch, where, "training needs labels/");
      if (!seq.hasPoses()) throw Error(ErrorCode::kMismatch, where, "training needs poses.txt");
      LoadedSequence ls;
      ls.name = src.root + ":" + id;
      alignment::Aligner aligner;
      for (std::size_t i = 0; i < seq.size(); ++i) {
        auto f = seq.frame(i);
        LoadedScan s;
        s.scan = aligner.align(f.id, f.cloud, f.pose, f.stamp);
        s.labels = std::move(f.labels);
        s.truth = volume::groundTruthPredictions(s.scan.world_points, s.labels, labels, sigma);
        ls.frames.push_back(std::move(s));
      }
      spdlog::info("train: loaded {} ({} frames) for {}", ls.name, ls.frames.size(), purpose);
      out.push_back(std::move(ls));
    }
  }
  return out;
}

// A 4D volume as the network sees it: voxels (level 0) with features and targets.
struct Voxels {
  volume::Volume volume;
  volume::GridResult grid;  // features per voxel (VolumePoints::kFeatures): z_sensor, t, objectness target, remission
  std::vector<std::int64_t> learning;
  std::vector<std::int64_t> instance;
  // Per point of the grid's input: its index in `volume`, or VolumePoints::kPasted (only when
  // the volume was sampled by own predictions; empty otherwise).
  std::vector<std::uint32_t> origin;
};


// Copy-paste for one training volume: the bank to draw from and how many instances to try.
struct Paste {
  const InstanceBank* bank = nullptr;
  CopyPasteOptions options;
  int count = 0;
  std::mt19937_64* rng = nullptr;
  long* pasted = nullptr;  // running total
};

// `sampled_by`: the predictions of the sequence's frames that sample its past scans (nullptr:
// ground truth). The targets are ground truth either way.
Voxels voxelize(const LoadedSequence& seq, std::size_t frame, const volume::VolumeBuilder& builder,
                const LabelConfig& labels, const Paste& paste = {},
                const std::vector<volume::ScanPredictions>* sampled_by = nullptr) {
  std::vector<volume::WindowScan> window;
  VolumeSensors sensors;
  const auto tau = static_cast<std::size_t>(builder.options().tau);
  for (std::size_t o = 0; o < tau && o <= frame; ++o) {
    const auto& s = seq.frames[frame - o];
    window.push_back({&s.scan, sampled_by ? &(*sampled_by)[frame - o] : &s.truth, &s.labels});
    sensors.positions.push_back(s.scan.sensorPosition().cast<float>());
  }
  sensors.current_rotation = seq.frames[frame].scan.pose_in_origin.linear().cast<float>();
  Voxels v;
  v.volume = builder.build(window);
  const auto n = v.volume.size();
  if (paste.bank && paste.count > 0) {
    // The share of each past scan's thing points the volume kept: pasted points are kept alike.
    const auto& lut = labels.learningLut();
    const auto thing = [&](std::uint32_t raw) { return labels.isThing(lut[semanticOf(raw)]); };
    std::vector<std::size_t> kept(window.size(), 0), all(window.size(), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (thing(v.volume.labels[i])) ++kept[static_cast<std::size_t>(v.volume.t[i])];
    sensors.thing_keep_rate.assign(window.size(), 1.0f);
    for (std::size_t o = 1; o < window.size(); ++o) {
      for (std::size_t i = 0; i < window[o].labels->size(); ++i)
        if (window[o].scan->valid(i) && thing((*window[o].labels)[i])) ++all[o];
      if (all[o] > 0) sensors.thing_keep_rate[o] = static_cast<float>(kept[o]) / static_cast<float>(all[o]);
    }
  }
  VolumePoints points;
  points.xyz = v.volume.xyz;
  points.labels = v.volume.labels;
  if (sampled_by) {  // only own-prediction sampling maps the crop's outputs back to the scans
    points.origin.resize(n);
    std::iota(points.origin.begin(), points.origin.end(), 0u);
  }
  constexpr std::size_t kF = VolumePoints::kFeatures;
  points.features.resize(kF * n);
  for (std::size_t i = 0; i < n; ++i) {
    points.features[kF * i] = v.volume.z_sensor[i];
    points.features[kF * i + 1] = v.volume.t[i];
    points.features[kF * i + 2] = seq.frames[v.volume.source_frame[i]].truth.objectness[v.volume.source_index[i]];
    points.features[kF * i + 3] = volume::remissionValue(v.volume.remission[i]);
  }
  if (paste.bank && paste.count > 0)
    *paste.pasted += pasteInstances(points, sensors, *paste.bank, labels, paste.options, paste.count, *paste.rng);
  volume::GridInput in;
  in.xyz = points.xyz.data();
  in.count = points.size();
  in.features = points.features.data();
  in.num_features = kF;
  in.labels = points.labels.data();
  v.grid = volume::gridSubsample(in, builder.options().voxel_size);
  v.origin = std::move(points.origin);
  std::unordered_map<std::uint32_t, std::int64_t> ids;
  for (const auto raw : v.grid.labels) {
    const int c = labels.toLearning(semanticOf(raw));
    const int learning = c == LabelConfig::kUnknown ? 0 : c;
    v.learning.push_back(learning);
    const bool thing = labels.isThing(learning) && instanceOf(raw) > 0;
    v.instance.push_back(thing ? ids.emplace(raw, static_cast<std::int64_t>(ids.size()) + 1).first->second : 0);
  }
  return v;
}

// Scene mixing: `v` (frame `frame` of `seq`) takes `other`'s voxels in a random azimuth sector,
// `other` moved so that its current sensor lies on v's with the same heading. Only the voxel
// rows change: the mixed volume has no map back to points (grid.point_to_voxel and its CSR are
// cleared), which only own-prediction sampling reads, and that never mixes.
void mixScenes(Voxels& v, const LoadedSequence& seq, std::size_t frame, const Voxels& other,
               const LoadedSequence& other_seq, std::size_t other_frame, const TrainConfig& c, std::mt19937_64& rng) {
  constexpr float kDeg = 3.14159265358979323846f / 180.0f;
  const auto& into_scan = seq.frames[frame].scan;
  const auto& from_scan = other_seq.frames[other_frame].scan;
  const Eigen::Matrix3f r_into = into_scan.pose_in_origin.linear().cast<float>();
  const Eigen::Matrix3f r_from = from_scan.pose_in_origin.linear().cast<float>();
  const Eigen::Vector3f s_into = into_scan.sensorPosition().cast<float>();
  const Eigen::Vector3f s_from = from_scan.sensorPosition().cast<float>();
  Eigen::Isometry3f from_to_into = Eigen::Isometry3f::Identity();
  from_to_into.linear() = r_into * r_from.transpose();
  from_to_into.translation() = s_into - from_to_into.linear() * s_from;
  const auto sector = randomSector(static_cast<float>(c.scene_mix_min_width_deg) * kDeg,
                                   static_cast<float>(c.scene_mix_max_width_deg) * kDeg, rng);
  VoxelRows into{std::move(v.grid.points), std::move(v.grid.features), std::move(v.learning), std::move(v.instance),
                 VolumePoints::kFeatures};
  const VoxelRows from{other.grid.points, other.grid.features, other.learning, other.instance, VolumePoints::kFeatures};
  swapSector(into, s_into, from, from_to_into, sector);
  v.grid.points = std::move(into.points);
  v.grid.features = std::move(into.features);
  v.learning = std::move(into.learning);
  v.instance = std::move(into.instance);
  v.grid.labels.clear();
  v.grid.point_to_voxel.clear();
  v.grid.offsets.clear();
  v.grid.members.clear();
}

struct Batch {
  PyramidTensors pyramid;
  torch::Tensor features;
  LossTargets targets;
};

// Voxels `keep` (all when empty), optionally augmented about `centre`, as network tensors.
Batch toBatch(const Voxels& v, const std::vector<std::size_t>& keep, const Architecture& arch, int threads,
              const Eigen::Matrix3f& transform, const Eigen::Vector3f& centre, float noise, std::mt19937_64* rng) {
  const std::size_t m = keep.size();
  std::vector<Eigen::Vector3f> pts(m);
  const auto& inputs = arch.inputs;
  auto features = torch::ones({static_cast<int64_t>(m), static_cast<int64_t>(inputs.size())});
  auto coords = torch::empty({static_cast<int64_t>(m), 4});
  auto objectness = torch::empty({static_cast<int64_t>(m)});
  std::vector<std::int64_t> learning(m), instance(m);
  std::normal_distribution<float> jitter(0.0f, noise);
  auto fa = features.accessor<float, 2>();
  auto ca = coords.accessor<float, 2>();
  auto oa = objectness.accessor<float, 1>();
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = keep[j];
    Eigen::Vector3f p = transform * (Eigen::Map<const Eigen::Vector3f>(&v.grid.points[3 * i]) - centre);
    if (rng && noise > 0) p += Eigen::Vector3f(jitter(*rng), jitter(*rng), jitter(*rng));
    pts[j] = p;
    const auto jj = static_cast<int64_t>(j);
    const float* vf = &v.grid.features[VolumePoints::kFeatures * i];
    for (std::size_t c = 0; c < inputs.size(); ++c) {
      const auto col = static_cast<int64_t>(c);
      switch (inputs[c]) {
        case InputFeature::kOne: break;  // ones already
        case InputFeature::kSensorZ: fa[jj][col] = vf[0] * transform(2, 2); break;  // the scaling moves z too
        case InputFeature::kTime: fa[jj][col] = vf[1]; break;
        case InputFeature::kRemission: fa[jj][col] = vf[3]; break;
      }
    }
    for (int d = 0; d < 3; ++d) ca[jj][d] = p[d];
    ca[jj][3] = vf[1];
    oa[jj] = vf[2];
    learning[j] = v.learning[i];
    instance[j] = v.instance[i];
  }
  Batch b;
  b.pyramid = toTensors(buildPointPyramid(pts, pyramidOptions(arch, false, threads)));
  b.features = features;
  b.targets.coords = coords;
  b.targets.objectness = objectness;
  b.targets.labels = torch::tensor(learning, torch::kLong);
  b.targets.instances = torch::tensor(instance, torch::kLong);
  return b;
}

// Class-balanced crop (as the reference's sampler): a class drawn uniformly among those present,
// a random voxel of it as centre, every voxel within `radius`, capped at max_points.
std::vector<std::size_t> classBalancedCrop(const Voxels& v, double radius, int max_points, std::mt19937_64& rng,
                                           Eigen::Vector3f& centre) {
  std::unordered_map<std::int64_t, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < v.learning.size(); ++i)
    if (v.learning[i] > 0) by_class[v.learning[i]].push_back(i);
  std::vector<std::size_t> keep;
  if (by_class.empty()) return keep;
  std::vector<std::int64_t> classes;
  for (const auto& kv : by_class) classes.push_back(kv.first);
  std::sort(classes.begin(), classes.end());
  const auto& members = by_class[classes[std::uniform_int_distribution<std::size_t>(0, classes.size() - 1)(rng)]];
  const std::size_t c = members[std::uniform_int_distribution<std::size_t>(0, members.size() - 1)(rng)];
  centre = Eigen::Map<const Eigen::Vector3f>(&v.grid.points[3 * c]);
  const float r2 = static_cast<float>(radius * radius);
  for (std::size_t i = 0; i < v.learning.size(); ++i)
    if ((Eigen::Map<const Eigen::Vector3f>(&v.grid.points[3 * i]) - centre).squaredNorm() <= r2) keep.push_back(i);
  if (keep.size() > static_cast<std::size_t>(max_points)) {
    std::shuffle(keep.begin(), keep.end(), rng);
    keep.resize(static_cast<std::size_t>(max_points));
    std::sort(keep.begin(), keep.end());
  }
  return keep;
}

// The crop's voxels in spatial order: level 0 of the pyramid keeps the given order, and KPConv's
// neighbour gathers then hit the cache.
std::vector<std::size_t> spatiallyOrdered(const Voxels& v, const std::vector<std::size_t>& keep, float cell) {
  std::vector<Eigen::Vector3f> pts(keep.size());
  for (std::size_t j = 0; j < keep.size(); ++j) pts[j] = Eigen::Map<const Eigen::Vector3f>(&v.grid.points[3 * keep[j]]);
  std::vector<std::size_t> ordered(keep.size());
  const auto order = spatialOrder(pts, cell);
  for (std::size_t j = 0; j < keep.size(); ++j) ordered[j] = keep[order[j]];
  return ordered;
}

// Labelled points per learning class over the training frames: the class frequencies of the
// cross-entropy weights.
std::vector<std::uint64_t> classCounts(const std::vector<LoadedSequence>& seqs, const LabelConfig& labels) {
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(labels.numClasses()), 0);
  for (const auto& s : seqs)
    for (const auto& f : s.frames)
      for (const auto raw : f.labels) {
        const int c = labels.toLearning(semanticOf(raw));
        if (c > 0 && c < static_cast<int>(counts.size())) ++counts[static_cast<std::size_t>(c)];
      }
  return counts;
}

struct Validation {
  double s_cls = -1.0, iou_things = 0.0, iou_stuff = 0.0, s_assoc = 0.0, lstq = 0.0;
  int volumes = 0;
};

// Instances of one volume from the network's outputs, as the pipeline's tracker stage finds them
// (seeds by objectness, Gaussian membership over [embedding, x, y, z, t]); per voxel, 0 = none.
std::vector<std::uint32_t> clusterVolume(const clustering::Clusterer& clusterer, const NetworkTensors& out,
                                         const torch::Tensor& classes, const Voxels& v) {
  const auto n = v.grid.size();
  std::vector<float> time(n);
  for (std::size_t i = 0; i < n; ++i) time[i] = v.grid.features[VolumePoints::kFeatures * i + 1];
  std::vector<std::uint8_t> semantic(n);
  const auto ca = classes.accessor<int64_t, 1>();
  for (std::size_t i = 0; i < n; ++i) semantic[i] = static_cast<std::uint8_t>(ca[static_cast<int64_t>(i)]);
  const auto embedding = out.embedding.contiguous(), variance = out.variance.contiguous();
  const auto objectness = out.objectness.contiguous();
  clustering::ClusterInput in;
  in.num_points = n;
  in.xyz = v.grid.points.data();
  in.time = time.data();
  in.embedding = embedding.data_ptr<float>();
  in.embedding_dim = static_cast<std::size_t>(embedding.size(1));
  in.variance = variance.data_ptr<float>();
  in.objectness = objectness.data_ptr<float>();
  in.semantic = semantic.data();
  return clusterer.cluster(in).instance;
}

// mIoU and LSTQ of the network on single volumes. Each volume is scored as a sequence of its own
// (no association across volumes here: `pls4d run` measures the whole chain), so S_assoc says
// how well one volume's instances are found.
Validation validate(PanopticNet& net, const std::vector<LoadedSequence>& seqs, const TrainConfig& c,
                    const volume::VolumeBuilder& builder, const LabelConfig& labels,
                    const clustering::Clusterer& clusterer) {
  Validation r;
  std::size_t total = 0;
  for (const auto& s : seqs) total += s.frames.size();
  if (total == 0 || c.validation_volumes == 0) return r;
  metrics::MetricSet set;
  set.panoptic = false;
  set.mots = false;
  metrics::Evaluator eval(labels, {}, set);
  net->eval();
  torch::NoGradGuard no_grad;
  const std::size_t count = std::min<std::size_t>(total, static_cast<std::size_t>(c.validation_volumes));
  for (std::size_t k = 0; k < count; ++k) {
    // Evenly spread over all validation frames, deterministic.
    std::size_t g = k * total / count, si = 0;
    while (g >= seqs[si].frames.size()) g -= seqs[si++].frames.size();
    const auto v = voxelize(seqs[si], g, builder, labels);
    std::vector<std::size_t> all(v.grid.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    const auto b = toBatch(v, all, net->architecture(), c.threads, Eigen::Matrix3f::Identity(), Eigen::Vector3f::Zero(),
                           0.0f, nullptr);
    const auto out = net->forward(b.pyramid, b.features);
    const auto cls = (out.semantic_logits.argmax(1) + 1).contiguous();
    const auto instance = clusterVolume(clusterer, out, cls, v);
    const auto ca = cls.accessor<int64_t, 1>();
    const auto& scan = seqs[si].frames[g];
    std::vector<std::uint32_t> pred(scan.labels.size(), 0);
    for (std::size_t i = 0; i < v.volume.currentSize(); ++i) {
      const auto voxel = v.grid.point_to_voxel[i];
      const int learning = static_cast<int>(ca[voxel]);
      const std::uint32_t id = labels.isThing(learning) ? instance[voxel] : 0u;
      pred[v.volume.source_index[i]] = labels.toRaw(learning) | (id << 16);
    }
    eval.addFrame(seqs[si].name + "/" + std::to_string(g), scan.labels, pred);
    ++r.volumes;
  }
  net->train();
  const auto sum = eval.summary();
  if (sum.lstq) {
    r.s_cls = sum.lstq->s_cls;
    r.iou_things = sum.lstq->iou_things;
    r.iou_stuff = sum.lstq->iou_stuff;
    r.s_assoc = sum.lstq->s_assoc;
    r.lstq = sum.lstq->lstq;
  }
  return r;
}

std::string formatDuration(double seconds) {
  const auto s = static_cast<long long>(seconds);
  return fmt::format("{}h{:02d}m{:02d}s", s / 3600, static_cast<int>(s / 60 % 60), static_cast<int>(s % 60));
}

}  // namespace

TrainSummary train(const TrainConfig& c, const TrainRequest& req) {
  configureRuntime(c.threads);
  std::error_code ec;
  fs::create_directories(req.out_dir, ec);
  if (ec || !fs::is_directory(req.out_dir)) throw Error(ErrorCode::kIo, req.out_dir, "cannot create output folder");
  const auto labels = LabelConfig::loadDefault();
  const auto arch = loadArchitecture(modelConfigPath(c));
  if (arch.num_classes + 1 != labels.numClasses())
    throw Error(ErrorCode::kMismatch, modelConfigPath(c) + ": architecture.num_classes",
                std::to_string(arch.num_classes) + " classes, but the label configuration " + labels.source() + " has " +
                    std::to_string(labels.numClasses() - 1) + " learning classes besides the ignored one");
  volume::VolumeOptions vo;
  vo.mode = volume::Mode::kTraining;
  // Training volumes sample past scans by objectness (the paper's importance sampling), whatever
  // the inference chain's strategy: ground truth's or the network's own (past_scan_sampling).
  vo.strategy = volume::Strategy::kImportance;
  vo.tau = c.tau;
  vo.voxel_size = static_cast<float>(arch.first_grid);
  vo.objectness_sigma = static_cast<float>(c.objectness_sigma);
  vo.seed = c.seed;
  const volume::VolumeBuilder builder(vo);

  const clustering::Clusterer clusterer(clustering::loadDefaultClusteringOptions());
  const auto train_seqs = loadSources(req.train, labels, vo.objectness_sigma, "training");
  const auto val_seqs = loadSources(req.validation, labels, vo.objectness_sigma, "validation");
  std::vector<std::pair<std::size_t, std::size_t>> frames;  // (sequence, frame)
  for (std::size_t s = 0; s < train_seqs.size(); ++s)
    for (std::size_t f = 0; f < train_seqs[s].frames.size(); ++f) frames.emplace_back(s, f);
  if (frames.empty()) throw Error(ErrorCode::kInvalidArgument, "train sequences", "no training frames");
  const bool several_sequences =
      std::any_of(frames.begin(), frames.end(), [&](const auto& f) { return f.first != frames.front().first; });
  // Instances to paste: the training frames' own and those of the paste-only sources.
  InstanceBank bank;
  Paste paste;
  paste.options.max_instances = c.copy_paste_instances;
  if (c.copy_paste_instances > 0) {
    const auto extra = loadSources(req.paste, labels, vo.objectness_sigma, "copy-paste");
    for (const auto* list : {&train_seqs, &extra})
      for (const auto& s : *list)
        for (const auto& f : s.frames)
          bank.addScan(f.scan.world_points.data(), PointCloud::kStride, f.scan.size(), f.labels.data(),
                       f.truth.objectness.data(), f.scan.pose_in_origin.linear().cast<float>(),
                       f.scan.sensorPosition().cast<float>(), labels, paste.options);
    spdlog::info("train: copy-paste of up to {} instance(s) per volume from a bank of {}", c.copy_paste_instances,
                 bank.size());
    paste.bank = &bank;
  }
  TrainSummary summary;
  summary.paste_bank = bank.size();
  paste.pasted = &summary.pasted;
  LossOptions losses = c.losses;
  losses.class_weights = classWeights(classCounts(train_seqs, labels), c.losses.class_weighting, c.losses.max_class_weight);
  if (!losses.class_weights.empty()) {
    std::string list;
    for (std::size_t k = 1; k < losses.class_weights.size(); ++k)
      list += fmt::format("{}{} {:.2f}", k > 1 ? ", " : "", labels.className(static_cast<int>(k)), losses.class_weights[k]);
    spdlog::info("train: cross-entropy weights ({}): {}", toString(c.losses.class_weighting), list);
  }

  torch::manual_seed(c.seed);
  PanopticNet net(arch);
  torch::optim::SGD opt(net->parameters(), torch::optim::SGDOptions(c.learning_rate)
                                               .momentum(c.momentum)
                                               .weight_decay(c.weight_decay));
  const auto model_path = (fs::path(req.out_dir) / "model.pt").string();
  const auto best_path = (fs::path(req.out_dir) / "best.pt").string();
  const auto opt_path = (fs::path(req.out_dir) / "optimizer.pt").string();
  int start = 0;
  double best = -1.0;
  if (req.resume && fs::exists(model_path)) {
    CheckpointInfo info;
    loadCheckpointInto(model_path, net, &info);
    const auto meta = nlohmann::json::parse(info.metadata, nullptr, false);
    if (meta.is_object()) {
      start = meta.value("iteration", 0);
      best = meta.value("best_s_cls", -1.0);
    }
    if (fs::exists(opt_path)) torch::load(opt, opt_path);
    spdlog::info("train: resumed from {} at iteration {}", model_path, start);
  } else if (!req.init_checkpoint.empty()) {
    // Fine-tuning (the curriculum's second stage): the weights of another run, a fresh optimiser
    // and schedule.
    loadCheckpointInto(req.init_checkpoint, net, nullptr, /*fine_tuning=*/true);
    spdlog::info("train: weights initialised from {}", req.init_checkpoint);
  }
  std::ofstream log((fs::path(req.out_dir) / "train_log.jsonl").string(), std::ios::app);
  std::mt19937_64 rng(c.seed + static_cast<std::uint64_t>(start));
  net->train();
  summary.checkpoint = model_path;
  auto save = [&](int it, double loss) {
    const nlohmann::json meta{{"iteration", it}, {"loss", loss}, {"best_s_cls", best}, {"train_config", c.source}};
    saveCheckpoint(model_path, net, meta.dump());
    torch::save(opt, opt_path);
  };
  // Past scans sampled by the network's own predictions: ground truth until a crop predicts them.
  const bool own_sampling = c.past_scan_sampling == PastScanSampling::kOwnPredictions;
  OwnPredictions own;
  if (own_sampling) {
    for (const auto& s : train_seqs) {
      std::vector<volume::ScanPredictions> truth;
      for (const auto& f : s.frames) truth.push_back(f.truth);
      own.addSequence(std::move(truth));
    }
    spdlog::info("train: past scans sampled by the network's own predictions");
  }
  const auto t0 = Clock::now();
  double loss_sum = 0, ce_sum = 0, obj_sum = 0, inst_sum = 0, var_sum = 0, points_sum = 0;
  int window = 0;
  for (int it = start; it < c.iterations; ++it) {
    const auto [si, fi] = frames[std::uniform_int_distribution<std::size_t>(0, frames.size() - 1)(rng)];
    if (paste.bank) {
      paste.count = std::uniform_int_distribution<int>(0, c.copy_paste_instances)(rng);
      paste.rng = &rng;
    }
    auto v = voxelize(train_seqs[si], fi, builder, labels, paste, own_sampling ? &own.frames(si) : nullptr);
    if (c.scene_mix > 0 && std::bernoulli_distribution(c.scene_mix)(rng)) {
      // The other scene from another sequence where there is one.
      std::pair<std::size_t, std::size_t> o;
      do {
        o = frames[std::uniform_int_distribution<std::size_t>(0, frames.size() - 1)(rng)];
      } while (o.first == si && several_sequences);
      const auto other = voxelize(train_seqs[o.first], o.second, builder, labels);
      mixScenes(v, train_seqs[si], fi, other, train_seqs[o.first], o.second, c, rng);
      ++summary.mixed;
    }
    Eigen::Vector3f centre;
    auto keep = classBalancedCrop(v, c.sphere_radius, c.max_points, rng, centre);
    if (keep.size() < 16) continue;  // an unlabelled volume: nothing to learn from
    keep = dropPoints(keep, c.point_dropout, 16, rng);
    keep = spatiallyOrdered(v, keep, static_cast<float>(arch.first_grid));
    const auto b = toBatch(v, keep, arch, c.threads, randomTransform(c, rng), centre,
                           static_cast<float>(c.noise_sigma), &rng);
    for (auto& g : opt.param_groups())
      static_cast<torch::optim::SGDOptions&>(g.options()).lr(c.learning_rate * std::pow(c.lr_decay_per_1000, it / 1000.0));
    opt.zero_grad();
    const auto out = net->forward(b.pyramid, b.features);
    if (own_sampling) {
      const auto objectness = out.objectness.detach().contiguous();
      const auto classes = (out.semantic_logits.detach().argmax(1) + 1).contiguous();
      own.remember(si, fi, v.volume, v.origin, v.grid.point_to_voxel, v.grid.size(),
                   {&keep, objectness.data_ptr<float>(), classes.data_ptr<std::int64_t>()});
    }
    const auto l = computeLosses(out, b.targets, losses, it < c.pretrain_iterations, rng());
    l.total.backward();
    torch::nn::utils::clip_grad_value_(net->parameters(), c.gradient_clip);
    opt.step();
    loss_sum += l.total.item<double>();
    ce_sum += l.cross_entropy.item<double>();
    obj_sum += l.objectness.item<double>();
    inst_sum += l.instance.item<double>();
    var_sum += l.variance.item<double>();
    points_sum += static_cast<double>(keep.size());
    ++window;
    summary.iterations = it + 1;
    summary.last_loss = l.total.item<double>();
    if ((it + 1) % c.log_every == 0) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double ips = (it + 1 - start) / elapsed;
      spdlog::info("train: it {}/{}{} | {:.2f} it/s | loss {:.4f} (ce {:.4f} obj {:.4f} inst {:.4f} var {:.4f}) | "
                   "{:.0f} pts | lr {:.2e} | ETA {}",
                   it + 1, c.iterations, it < c.pretrain_iterations ? " (pre-training)" : "", ips, loss_sum / window,
                   ce_sum / window, obj_sum / window, inst_sum / window, var_sum / window, points_sum / window,
                   c.learning_rate * std::pow(c.lr_decay_per_1000, it / 1000.0),
                   formatDuration((c.iterations - it - 1) / ips));
      log << nlohmann::json{{"iteration", it + 1}, {"loss", loss_sum / window}, {"ce", ce_sum / window},
                            {"objectness", obj_sum / window}, {"instance", inst_sum / window},
                            {"variance", var_sum / window}, {"it_per_s", ips}}
                 .dump()
          << std::endl;
      loss_sum = ce_sum = obj_sum = inst_sum = var_sum = points_sum = 0;
      window = 0;
    }
    const bool last = it + 1 == c.iterations;
    if (!val_seqs.empty() && ((it + 1) % c.validate_every == 0 || last)) {
      const auto r = validate(net, val_seqs, c, builder, labels, clusterer);
      spdlog::info("train: validation at {} on {} volumes: S_cls {:.2f}% (IoU things {:.2f}%, stuff {:.2f}%), "
                   "single-volume LSTQ {:.2f}% (S_assoc {:.2f}%)",
                   it + 1, r.volumes, 100 * r.s_cls, 100 * r.iou_things, 100 * r.iou_stuff, 100 * r.lstq,
                   100 * r.s_assoc);
      log << nlohmann::json{{"iteration", it + 1},         {"val_s_cls", r.s_cls},     {"val_iou_things", r.iou_things},
                            {"val_iou_stuff", r.iou_stuff}, {"val_s_assoc", r.s_assoc}, {"val_lstq", r.lstq}}
                 .dump()
          << std::endl;
      if (r.s_cls > best) {
        best = r.s_cls;
        saveCheckpoint(best_path, net, nlohmann::json{{"iteration", it + 1}, {"val_s_cls", best}}.dump());
      }
    }
    if ((it + 1) % c.checkpoint_every == 0 || last) save(it + 1, summary.last_loss);
  }
  summary.best_s_cls = best;
  if (summary.iterations == 0) summary.iterations = start;
  return summary;
}

}  // namespace pls4d::model
